"""On inputs with known answers: force distributions and their small-force exponents (analysis.observables.force_distribution)."""

import numpy as np
import pytest

from analysis.observables.force_distribution import force_distribution
from tests.observables.samples import sample_power_law

# --- force distributions ---------------------------------------------------------------

def test_force_distribution_exponents_zeros_and_normalisation():
    rng = np.random.default_rng(11)
    theta = 0.6
    solutions = []
    for s in range(4):
        f = sample_power_law(theta, 1e-6, 1.0, 20000, rng) * 10.0 ** s  # arbitrary scale
        solutions.append(np.concatenate([f, np.zeros(500)]))
    fd = force_distribution(solutions)
    assert fd.n_solutions == 4 and fd.n_zero == 2000
    assert fd.zero_fraction == pytest.approx(2000 / 82000)
    # each solution divided by its own mean: the pooled mean is 1 up to the zeros' share
    assert fd.forces.mean() == pytest.approx(82000 / 80000, rel=0.01)
    for fit in (fd.theta, fd.theta_b):
        assert abs(fit.exponent - theta) < 4 * fit.error
    x, p = fd.histogram(bins=50)
    assert np.sum(p * np.diff(np.linspace(0, fd.forces.max(), 51))) == pytest.approx(1.0)
    # an unjammed frame (F = 0) contributes no distribution
    assert force_distribution([np.zeros(10)]).n_solutions == 0
