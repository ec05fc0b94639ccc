"""Samples with known distributions for the observables' tests."""


def sample_power_law(a, lo, hi, n, rng):
    """n samples of p(x) ~ x^a on [lo, hi] by inverting the CDF (inverse transform sampling)."""
    u = rng.random(n)
    b = a + 1.0
    if abs(b) < 1e-12:
        return lo * (hi / lo) ** u
    return (lo ** b + u * (hi ** b - lo ** b)) ** (1.0 / b)
