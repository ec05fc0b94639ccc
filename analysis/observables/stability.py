"""The marginal-stability criteria of Table 1 and the strain where they start to hold.

Extended modes: theta > 1/gamma_g - 2.  Buckling (local) modes: theta_b > 1 - 2 gamma_g.
``strain_windows`` splits one density's frames, in strain order, into windows of equal
frame count (each labelled with its strain and Z range, as the paper's Fig. 4(e)); the
marginal strain is the lower end of the first window from which the extended-mode
criterion holds in every later window.  ``z_windows`` groups frames by their Z instead,
as the paper's own windows ([3, 4], [4, 4.3], [4.3, 5], [5, SS] at phi = 0.61, SI S5);
``window_statistics`` gives one window's force and gap exponents.
"""

from dataclasses import dataclass

import numpy as np

from analysis.observables.force_distribution import force_distribution
from analysis.observables.pair_correlation import gap_statistics


@dataclass(frozen=True)
class StabilityRow:
    label: str
    gamma_g: float
    gamma_g_error: float
    theta: float
    theta_error: float
    theta_b: float
    theta_b_error: float

    @property
    def theta_bound(self):
        """1/gamma_g - 2: theta must exceed it (extended modes)."""
        return 1.0 / self.gamma_g - 2.0

    @property
    def theta_b_bound(self):
        """1 - 2 gamma_g: theta_b must exceed it (buckling modes)."""
        return 1.0 - 2.0 * self.gamma_g

    @property
    def stable(self):
        """Extended-mode criterion; NaN (unknown) when either exponent is missing."""
        if not (np.isfinite(self.theta) and np.isfinite(self.gamma_g)):
            return float("nan")
        return float(self.theta > self.theta_bound)

    @property
    def stable_b(self):
        if not (np.isfinite(self.theta_b) and np.isfinite(self.gamma_g)):
            return float("nan")
        return float(self.theta_b > self.theta_b_bound)


TABLE_HEADER = ("label", "gamma_g", "gamma_g_error", "1/gamma_g-2", "theta", "theta_error",
                "stable", "1-2gamma_g", "theta_b", "theta_b_error", "stable_b")


def table_row(row):
    return (row.label, row.gamma_g, row.gamma_g_error, row.theta_bound, row.theta,
            row.theta_error, row.stable, row.theta_b_bound, row.theta_b, row.theta_b_error,
            row.stable_b)


def strain_windows(strain, n_windows):
    """Index arrays of ``n_windows`` consecutive groups of frames of equal count, by strain."""
    order = np.argsort(np.asarray(strain, float), kind="stable")
    n_windows = max(1, min(int(n_windows), order.size))
    return [w for w in np.array_split(order, n_windows) if w.size]


def marginal_strain(window_start, stable):
    """Lower strain of the first window after which every window is stable (NaN: never;
    windows of unknown stability, NaN, break the run)."""
    start = np.asarray(window_start, float)
    ok = np.asarray(stable, float) == 1.0
    for k in range(start.size):
        if ok[k:].all():
            return float(start[k])
    return float("nan")


def z_windows(z, edges):
    """Index arrays of the frames with edges[k] <= Z < edges[k + 1], and last of those with
    Z >= edges[-1] (the paper's steady-state window "SS")."""
    z = np.asarray(z, float)
    bounds = list(edges) + [np.inf]
    return [np.flatnonzero((z >= lo) & (z < hi)) for lo, hi in zip(bounds[:-1], bounds[1:])]


def window_statistics(label, magnitudes, frames, ranges):
    """(ForceDistribution of the solutions' force magnitudes, GapStatistics of the network
    frames, their StabilityRow) of one window; ``ranges``: theta, theta_b, gap fit ranges."""
    fd = force_distribution(magnitudes, ranges["theta"], ranges["theta_b"])
    gs = gap_statistics(frames, ranges["gap"])
    return fd, gs, StabilityRow(label, gs.gamma_g, gs.gamma_g_error, fd.theta.exponent, fd.theta.error,
                                fd.theta_b.exponent, fd.theta_b.error)
