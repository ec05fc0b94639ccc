"""Statistics over densities of force-solution ensembles (Fig. 3(a), SI Fig. S3).

``random_angle_baseline``: the mean angle between random vectors whose components are
drawn from a given force distribution (for uniform components it is arccos(3/4) = 41.4
deg, the paper's line); drawing them from the measured P(f) is the fairer baseline.
``null_space_zero``: a straight-line fit of D_ns / (D(D+1)/2 N) against phi and where it
reaches zero, the density below which the balance conditions have a unique solution.
"""

from dataclasses import dataclass

import numpy as np

from analysis.forces.ensemble import mean_pairwise_angle


def random_angle_baseline(component_samples, n_components, n_vectors=32, rng=None):
    """Mean pairwise angle (deg) of ``n_vectors`` vectors of ``n_components`` components,
    each drawn with replacement from ``component_samples``."""
    rng = rng or np.random.default_rng(0)
    x = np.asarray(component_samples, float)
    if x.size == 0 or n_components < 1:
        return float("nan")
    return mean_pairwise_angle(rng.choice(x, size=(n_vectors, int(n_components))))


@dataclass(frozen=True)
class LinearZero:
    slope: float
    intercept: float
    zero: float          # x where the line crosses 0
    zero_error: float    # from the fit covariance (NaN for 2 points)
    n_points: int


def null_space_zero(x, y):
    """Least-squares line through (x, y) and its zero crossing with a propagated error."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    ok = np.isfinite(x) & np.isfinite(y)
    x, y = x[ok], y[ok]
    if x.size < 2 or np.ptp(x) == 0:
        return LinearZero(*(float("nan"),) * 4, int(x.size))
    if x.size > 2:
        (a, b), cov = np.polyfit(x, y, 1, cov=True)
    else:
        (a, b), cov = np.polyfit(x, y, 1), None
    zero = -b / a
    err = float("nan")
    if cov is not None and np.all(np.isfinite(cov)):
        grad = np.array([b / a ** 2, -1.0 / a])          # d zero / d (a, b)
        err = float(np.sqrt(max(grad @ cov @ grad, 0.0)))
    return LinearZero(float(a), float(b), float(zero), err, int(x.size))
