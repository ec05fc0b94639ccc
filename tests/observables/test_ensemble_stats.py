"""On inputs with known answers: ensemble baselines and the null-space zero (analysis.observables.ensemble_stats)."""

import numpy as np
import pytest

from analysis.observables.ensemble_stats import null_space_zero, random_angle_baseline

# --- ensembles -----------------------------------------------------------------------------

def test_random_angle_baselines():
    rng = np.random.default_rng(0)
    # uniform components: cos = E[x]^2 / E[x^2] = 3/4 (the paper's 41.4 deg)
    a = random_angle_baseline(rng.random(100000), 4000, n_vectors=24, rng=rng)
    assert a == pytest.approx(np.degrees(np.arccos(0.75)), abs=0.3)
    # exponential components: cos = 1/2
    a = random_angle_baseline(rng.exponential(size=100000), 4000, n_vectors=24, rng=rng)
    assert a == pytest.approx(60.0, abs=0.5)


def test_null_space_zero_of_a_noisy_line():
    rng = np.random.default_rng(4)
    x = np.linspace(0.57, 0.64, 8)
    y = 2.0 * (x - 0.55) + rng.normal(0, 0.002, x.size)
    fit = null_space_zero(x, y)
    assert abs(fit.zero - 0.55) < 4 * fit.zero_error and fit.zero_error < 0.01
    assert np.isnan(null_space_zero([0.6], [0.1]).zero)


def test_the_ensemble_table_has_one_row_per_density_in_its_declared_columns():
    """Mean, standard deviation and count over the finite values of each list (a frame
    with no solution, NaN, is not a frame of the mean; an unjammed one, 0, is), the
    baseline as given, the line's zero in every row; in ascending density."""
    from analysis.observables.ensemble_stats import ENSEMBLE_COLUMNS, LinearZero, ensemble_rows

    by_phi = {0.62: {"alpha": [10.0, 20.0, float("nan")], "alpha_normal": [0.0, 4.0], "baseline": 41.0,
                     "d_ns_scaled": []},
              0.58: {"alpha": [0.0], "alpha_normal": [], "baseline": float("nan"), "d_ns_scaled": [0.1, 0.3]}}
    rows = ensemble_rows(by_phi, LinearZero(1.0, -0.5, 0.5, 0.01, 2))
    assert all(len(r) == len(ENSEMBLE_COLUMNS) for r in rows)
    table = [dict(zip(ENSEMBLE_COLUMNS, r)) for r in rows]
    assert [t["phi"] for t in table] == [0.58, 0.62]
    assert (table[1]["alpha_mean"], table[1]["alpha_std"], table[1]["n_frames"]) == (15.0, 5.0, 2)
    assert (table[1]["alpha_normal_mean"], table[1]["n_frames_normal"]) == (2.0, 2)
    assert np.isnan(table[0]["alpha_normal_mean"]) and table[0]["n_frames_normal"] == 0
    assert table[0]["d_ns_scaled_mean"] == pytest.approx(0.2) and table[0]["n_null_space"] == 2
    assert [(t["d_ns_zero_phi"], t["d_ns_zero_phi_error"]) for t in table] == [(0.5, 0.01)] * 2
    assert np.isnan(ensemble_rows(by_phi, None)[0][-1])
