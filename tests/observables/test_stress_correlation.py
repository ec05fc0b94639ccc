"""On inputs with known answers: stress correlations (analysis.observables.stress_correlation)."""

import numpy as np

from analysis.observables.stress_correlation import stress_correlation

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
