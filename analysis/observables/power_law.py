"""Maximum-likelihood exponent of a power law p(x) ~ x^a on a fixed range [lo, hi].

Used for the small-force exponents (theta, theta_b: P(f) ~ f^theta) and for the
near-contact exponent of g(r) (gap density ~ h^(-gamma_g)).  The likelihood of the
samples inside the range is maximised exactly (no histogram, so no binning bias); the
error is the Fisher-information standard deviation 1 / sqrt(n Var_a[ln x]).
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar


@dataclass(frozen=True)
class PowerLawFit:
    exponent: float        # a in p(x) ~ x^a (NaN when fewer than MIN_SAMPLES in range)
    error: float           # one standard deviation
    lo: float
    hi: float
    n_samples: int         # samples inside [lo, hi]
    n_total: int           # all finite samples offered

    @property
    def ok(self):
        return np.isfinite(self.exponent)


MIN_SAMPLES = 20
A_BOUNDS = (-20.0, 20.0)


def _log_norm(a, lo, hi):
    """ln of the integral of x^a over [lo, hi], stable near a = -1 and for wide ranges."""
    b = a + 1.0
    t = np.log(hi / lo)
    bt = b * t
    if abs(bt) < 1e-10:
        return np.log(lo) * b + np.log(t)
    # integral = lo^b (exp(b t) - 1) / b, written so that neither factor overflows
    if bt > 0:
        return b * np.log(hi) + np.log(-np.expm1(-bt) / b)
    return b * np.log(lo) + np.log(np.expm1(bt) / b)


def fit_power_law(samples, lo, hi):
    """Exponent a of p(x) ~ x^a from the samples in [lo, hi] (0 < lo < hi)."""
    if not (0 < lo < hi):
        raise ValueError(f"power-law range [{lo}, {hi}]: expected 0 < lo < hi")
    x = np.asarray(samples, float)
    x = x[np.isfinite(x)]
    inside = x[(x >= lo) & (x <= hi)]
    n = inside.size
    if n < MIN_SAMPLES:
        return PowerLawFit(float("nan"), float("nan"), lo, hi, int(n), int(x.size))
    mean_log = float(np.log(inside).mean())

    def neg_ll(a):
        return -(a * mean_log - _log_norm(a, lo, hi))

    res = minimize_scalar(neg_ll, bounds=A_BOUNDS, method="bounded",
                          options={"xatol": 1e-10})
    a = float(res.x)
    # Var_a[ln x] = d^2 ln Z / da^2 by a central difference
    h = 1e-4
    var = (_log_norm(a + h, lo, hi) - 2 * _log_norm(a, lo, hi) + _log_norm(a - h, lo, hi)) / h ** 2
    err = 1.0 / np.sqrt(n * var) if var > 0 else float("nan")
    return PowerLawFit(a, float(err), float(lo), float(hi), int(n), int(x.size))
