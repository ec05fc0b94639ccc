"""The split of a force curve's spread into between solutions and between configurations
(analysis/observables/solution_spread.py): the estimates against a random-effects model
with known variances, the standard error against brute-force repeated experiments, and
the alignment of real force files."""

import numpy as np
import pytest

from analysis.io.force_file import read_forces
from analysis.observables.solution_spread import frame_values, pooled, spread_components
from tests.conftest import run_cli


def _experiment(rng, n, S, between, within, mean=3.0):
    """values (n, S): a configuration effect of variance ``between`` plus independent
    solution noise of variance ``within``."""
    return (mean + rng.normal(0, np.sqrt(between), (n, 1)) + rng.normal(0, np.sqrt(within), (n, S)))


@pytest.mark.parametrize("between, within", [(1.0, 4.0), (0.0, 2.0), (3.0, 0.1)])
def test_the_estimates_recover_the_two_variances(between, within):
    rng = np.random.default_rng(7)
    n, S = 4000, 10
    c = spread_components(_experiment(rng, n, S, between, within))
    # sampling errors of the two unbiased estimators (normal data)
    err_w = within * np.sqrt(2 / (n * (S - 1)))
    err_b = (between + within / S) * np.sqrt(2 / (n - 1))
    assert abs(c.within - within) < 5 * err_w
    assert abs(c.between - between) < 5 * err_b
    assert c.n_configs == n and c.n_solutions == S


def test_the_standard_error_is_that_of_repeated_experiments():
    """Many experiments of n configurations x S solutions: the variance of their grand
    means is (b + w / S) / n, which is what the force curve's error bar is."""
    rng = np.random.default_rng(11)
    b, w, n, S = 0.5, 3.0, 5, 2
    means = np.array([_experiment(rng, n, S, b, w).mean() for _ in range(20000)])
    c = spread_components(_experiment(rng, 20000, 10, b, w))
    assert c.standard_error(n, S) == pytest.approx(means.std(ddof=1), rel=0.03)
    # the ratio does not depend on the configuration count, and is 1 at the reference
    assert c.error_ratio(S, 10) == pytest.approx(c.standard_error(7, S) / c.standard_error(7, 10))
    assert c.error_ratio(10, 10) == 1.0
    # no configuration spread: the error falls as 1 / sqrt(S)
    c0 = spread_components(_experiment(rng, 20000, 10, 0.0, w))
    assert c0.error_ratio(1, 10) == pytest.approx(np.sqrt(10), rel=0.05)


def test_pooling_averages_the_frames_and_bad_shapes_are_refused():
    rng = np.random.default_rng(3)
    frames = [spread_components(_experiment(rng, 6, 4, 1.0, 1.0)) for _ in range(5)]
    p = pooled(frames)
    assert p.within == pytest.approx(np.mean([f.within for f in frames])) and p.n_frames == 5
    with pytest.raises(ValueError, match="configurations >= 2"):
        spread_components(np.ones((1, 5)))
    with pytest.raises(ValueError, match="finite"):
        spread_components(np.array([[1.0, np.nan], [1.0, 2.0]]))
    with pytest.raises(ValueError, match="no frames"):
        pooled([])


def test_frame_values_align_the_solved_frames_of_real_force_files(lammps_runs, tmp_path):
    """Two configurations' force files (N = 80 at phi 0.63, Z > 4 in every frame), 3
    solutions per frame: the values at each common solved strain are the files' own, and
    the solutions of one frame differ."""
    files = []
    for seed in (1, 2):
        folder = lammps_runs[(3, seed)]
        net = tmp_path / f"net{seed}.h5"
        assert run_cli("import-lammps", folder / "atoms.dump", folder / "contacts.dump", "-o", net).returncode == 0
        out = tmp_path / f"forces{seed}.h5"
        r = run_cli("forces", net, "-o", out, "--solutions", "3", "--frames", "every:3", "--seed", seed)
        assert r.returncode == 0, r.stderr
        files.append(out)
    values = frame_values(files, "mean_force")
    solved = [{round(float(f.strain), 9): f for f in read_forces(p).frames if f.status == "solved"} for p in files]
    assert set(values) == set(solved[0]) & set(solved[1]) and values
    for strain, v in values.items():
        assert v.shape == (2, 3)
        for k in range(2):
            np.testing.assert_array_equal(v[k], solved[k][strain].mean_force)
        # at mu = inf a 3D contact has 3 unknowns against 6 equations per particle, so
        # above Z = 4 the balanced forces form a family: distinct guesses, distinct answers
        assert spread_components(v).within > 0
