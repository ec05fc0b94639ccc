"""On inputs with known answers: stress correlations (analysis.observables.stress_correlation)."""

import numpy as np
import pytest

from analysis.observables.claims import stress_correlation_claims
from analysis.observables.verdicts import AGREES
from analysis.observables.stress_correlation import (
    FAR_FIELD_COLUMNS,
    StressCorrelation,
    far_field_rows,
    pooled,
    pooled_over_runs,
    stress_correlation,
)

# --- stress correlation -----------------------------------------------------------------------

def test_stress_correlation_uncorrelated_and_plane_wave():
    rng = np.random.default_rng(9)
    L = np.array([10.0, 10.0, 10.0])
    x = rng.random((3000, 3)) * L
    noise = stress_correlation(x, rng.normal(size=3000), L, 3.0, r_max=4.0, bins=8)
    assert np.all(np.abs(noise.correlation) < 5 / np.sqrt(noise.n_pairs))
    # s = cos(k y) is periodic in the tilted box; averaged over directions C = sin(kr)/(kr)
    k = 2 * np.pi / L[1]
    wave = stress_correlation(x, np.cos(k * x[:, 1]), L, 3.0, r_max=4.0, bins=8)
    kr = k * wave.distance
    np.testing.assert_allclose(wave.correlation, np.sin(kr) / kr, atol=0.05)


def test_the_papers_correlation_keeps_the_mean_and_the_connected_one_does_not():
    """The SI's C = <sum_k s0 sk delta(...)> takes no mean off: a field of mean m and
    independent noise of variance v has C = m^2 / (m^2 + v) at every X > 0 (the finite
    far field of a sheared packing's bonds), and the connected correlation 0."""
    rng = np.random.default_rng(3)
    L = np.array([10.0, 10.0, 10.0])
    x = rng.random((3000, 3)) * L
    s = 2.0 + rng.normal(size=3000)                      # m = 2, v = 1: C = 0.8
    c = stress_correlation(x, s, L, 0.0, r_max=4.0, bins=8)
    # a bin's mean of n products s s' (std ~3, over <s^2> = 5): 3 of its standard errors
    tol = 3 * (3.0 / 5.0) / np.sqrt(c.n_pairs)
    assert np.all(np.abs(c.correlation - s.mean() ** 2 / np.mean(s * s)) < tol)
    assert np.all(np.abs(c.connected) < 5 / np.sqrt(c.n_pairs))


def _corr(values, n_pairs):
    d = np.arange(1.0, len(values) + 1)
    return StressCorrelation(d, np.asarray(values, float), np.asarray(n_pairs), np.asarray(values, float) / 2)


def test_pooling_run_by_run_is_pooling_every_solution_at_once():
    parts = [_corr([1.0, 0.5, 0.2], [10, 20, 30]), _corr([0.8, 0.4, np.nan], [5, 5, 0]),
             _corr([0.9, 0.3, 0.1], [7, 9, 11])]
    by_run = {0.61: [{"xz": pooled(parts[:2])}, {"xz": pooled(parts[2:])}]}
    once = pooled(parts)
    twice = pooled_over_runs(by_run)[0.61]["xz"]
    np.testing.assert_allclose(twice.correlation, once.correlation)
    np.testing.assert_allclose(twice.connected, once.connected)
    assert list(twice.n_pairs) == list(once.n_pairs)


def test_the_s8_rows_count_configurations_not_distance_bins():
    """Each run's far field is one sample: 4 runs give n = 4 whatever the bins."""
    run = {"xz": _corr([1.0, 0.5, 0.3, 0.3, 0.3, 0.3], [9] * 6), "xy": _corr([1.0, 0.1, 0.0, 0.01, -0.01, 0.0], [9] * 6)}
    rows = far_field_rows({0.61: [run] * 4})
    assert [r[:3] for r in rows[:2]] == [[0.61, 0, "xz"], [0.61, 0, "xy"]]
    assert rows[0][3] == pytest.approx(0.3)          # the outer third: X >= 4 of 1..6
    table = [dict(zip(FAR_FIELD_COLUMNS, map(str, r))) for r in rows]
    xy, xz = stress_correlation_claims(table)          # sorted by plane
    assert "xz > 0" in xz.statement and "xy = 0" in xy.statement
    assert (xz.n, xy.n) == (4, 4)
    assert xz.verdict == AGREES and xy.value == pytest.approx(0.0)
