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
