"""Statistics over densities of force-solution ensembles (Fig. 3(a), SI Fig. S3).

``random_angle_baseline``: the mean angle between random vectors whose components are
drawn from a given force distribution (for uniform components it is arccos(3/4) = 41.4
deg, the paper's line); drawing them from the measured P(f) is the fairer baseline.
``null_space_zero``: a straight-line fit of D_ns / (D(D+1)/2 N) against phi and where it
reaches zero, the density below which the balance conditions have a unique solution.
``ensembles_by_density``: both, with alpha_mean, from the runs' ensemble files;
``ensemble_rows``: its table (``ENSEMBLE_COLUMNS``), one row per density.
"""

from dataclasses import dataclass

import numpy as np

from analysis.forces.ensemble import mean_pairwise_angle
from analysis.io.force_file import read_forces
from analysis.observables.grouping import group_by_density
from analysis.io.statuses import SOLVED, UNJAMMED

# The ensemble figure's table (analysis.figures.forces.ensemble_figure writes it, the
# claims table reads it): one row per density.
ENSEMBLE_COLUMNS = ("phi", "alpha_mean", "alpha_std", "n_frames", "alpha_normal_mean", "alpha_normal_std",
                    "n_frames_normal", "alpha_random_baseline", "d_ns_scaled_mean", "d_ns_scaled_std",
                    "n_null_space", "d_ns_zero_phi", "d_ns_zero_phi_error")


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


def ensembles_by_density(phis, paths, dim, N, rng_seed=0):
    """Per density, from the runs' ensemble files: alpha_mean of every frame (0 where only
    F = 0 balances, NaN where no solution), the same angle of the normal forces alone,
    the random-angle baseline drawn from the normalised f_n, and D_ns / (D(D+1)/2 N) of
    the frames that computed it; then the straight-line zero of the mean D_ns / (D(D+1)/2 N)
    over the densities where it is positive (None with fewer than two).
    Returns ({phi: dict(alpha, alpha_normal, baseline, d_ns_scaled)}, LinearZero | None)."""
    rows_per_particle = dim * (dim + 1) / 2
    by_phi = {}
    for phi, files in group_by_density(phis, paths).items():
        alpha, alpha_n, d_ns, normals, n_contacts, n_sol = [], [], [], [], [], []
        for path in files:
            for f in read_forces(path).frames:
                attrs = f.attrs
                if attrs["null_space_dim"] >= 0:
                    d_ns.append(attrs["null_space_dim"] / (rows_per_particle * N))
                if attrs["status"] != SOLVED:
                    alpha.append(0.0 if attrs["status"] == UNJAMMED else np.nan)
                    alpha_n.append(alpha[-1])
                    continue
                alpha.append(attrs["alpha_mean"])
                alpha_n.append(mean_pairwise_angle(f.normal))
                normals.append((f.normal / f.normal.mean(axis=1, keepdims=True)).ravel())
                n_contacts.append(len(f.contacts))
                n_sol.append(len(f.normal))
        base = (random_angle_baseline(np.concatenate(normals), int(np.mean(n_contacts)), max(n_sol),
                                      np.random.default_rng(rng_seed)) if normals else np.nan)
        by_phi[phi] = dict(alpha=alpha, alpha_normal=alpha_n, baseline=base, d_ns_scaled=d_ns)
    means = {phi: np.nanmean(v["d_ns_scaled"]) if len(v["d_ns_scaled"]) else np.nan for phi, v in by_phi.items()}
    fit_points = [(phi, m) for phi, m in means.items() if np.isfinite(m) and m > 0]
    return by_phi, (null_space_zero(*zip(*fit_points)) if len(fit_points) >= 2 else None)


def _mean_std_n(values):
    """(mean, standard deviation, count) of the finite values; (NaN, NaN, 0) without any."""
    v = np.asarray(values, float)
    v = v[np.isfinite(v)]
    return (v.mean(), v.std(), v.size) if v.size else (np.nan, np.nan, 0)


def ensemble_rows(by_phi, null_fit):
    """The ensemble table (``ENSEMBLE_COLUMNS``), one row per density in ascending order,
    from ``ensembles_by_density``: alpha_mean, the normal forces' angle and D_ns /
    (D(D+1)/2 N), each as mean, standard deviation over frames and number of frames, the
    random baseline, and the straight-line zero of D_ns with its error (NaN without a fit)."""
    zero = [null_fit.zero, null_fit.zero_error] if null_fit is not None else [np.nan, np.nan]
    return [[phi, *_mean_std_n(by_phi[phi]["alpha"]), *_mean_std_n(by_phi[phi]["alpha_normal"]),
             by_phi[phi]["baseline"], *_mean_std_n(by_phi[phi]["d_ns_scaled"]), *zero]
            for phi in sorted(by_phi)]
