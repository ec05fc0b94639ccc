"""On inputs with known answers: maximum-likelihood power-law fits (analysis.observables.power_law)."""

import numpy as np
import pytest

from analysis.observables.power_law import fit_power_law
from tests.observables.samples import sample_power_law

# --- power laws -----------------------------------------------------------------------

@pytest.mark.parametrize("a", [0.4, 1.7, -0.45, -1.0, 3.0])
def test_power_law_fit_recovers_exponent(a):
    rng = np.random.default_rng(7)
    x = sample_power_law(a, 1e-4, 1.0, 5000, rng)
    fit = fit_power_law(x, 1e-4, 1.0)
    assert fit.n_samples == 5000
    assert abs(fit.exponent - a) < 4 * fit.error
    assert 0 < fit.error < 0.1


def test_power_law_error_scales_as_inverse_sqrt_n_and_ignores_out_of_range():
    rng = np.random.default_rng(3)
    small = fit_power_law(sample_power_law(0.5, 0.01, 1, 1000, rng), 0.01, 1)
    big = fit_power_law(sample_power_law(0.5, 0.01, 1, 16000, rng), 0.01, 1)
    assert big.error / small.error == pytest.approx(0.25, rel=0.1)
    # samples outside the range (here a different law) do not bias the fit
    mixed = np.concatenate([sample_power_law(0.5, 0.01, 1, 8000, rng),
                            sample_power_law(-2.0, 1.0, 10.0, 8000, rng)])
    fit = fit_power_law(mixed, 0.01, 0.99)
    assert fit.n_total == 16000 and abs(fit.exponent - 0.5) < 4 * fit.error


def test_power_law_too_few_samples_and_bad_range():
    assert not fit_power_law([0.1, 0.2], 0.01, 1).ok
    with pytest.raises(ValueError, match="0 < lo < hi"):
        fit_power_law([0.1], 0.0, 1.0)
