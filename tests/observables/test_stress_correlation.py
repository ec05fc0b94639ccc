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
