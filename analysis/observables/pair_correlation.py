"""Pair correlation g(r) and the near-contact gaps of a frame.

Pairs come from the neighbour search of ``analysis.io.neighbours`` (MDAnalysis grid,
distances in float64: a near-contact gap of 1e-6 d is below float32's resolution at
box coordinates of order 10).

Near contact, g(r) ~ h^(-gamma_g) with the gap h = r / (R_i + R_j) - 1.  For the 50:50
disc mixture the gap in units of each pair's contact distance puts all three pair
types on one axis.  gamma_g is fitted by maximum likelihood to the gap samples.
"""

from dataclasses import dataclass

import numpy as np

from analysis.io.neighbours import pairs_within
from analysis.observables.power_law import PowerLawFit, fit_power_law

GAP_RANGE = (1e-4, 5e-2)       # fit range of h for gamma_g


@dataclass(frozen=True)
class RadialDistribution:
    r: np.ndarray        # bin centres
    g: np.ndarray
    density: float       # number density N / V


def radial_distribution(position, box_lengths, box_tilt, r_max, bins=100):
    """g(r) of all pairs: counts / (N rho V_shell / 2), D-dimensional shells."""
    pos = np.asarray(position, float)
    n, dim = pos.shape
    volume = float(np.prod(box_lengths))
    _, r = pairs_within(pos, box_lengths, box_tilt, r_max)
    edges = np.linspace(0.0, r_max, bins + 1)
    counts, _ = np.histogram(r, edges)
    unit_ball = np.pi if dim == 2 else 4.0 * np.pi / 3.0
    shell = unit_ball * (edges[1:] ** dim - edges[:-1] ** dim)
    rho = n / volume
    g = 2.0 * counts / (n * rho * shell)
    return RadialDistribution(0.5 * (edges[1:] + edges[:-1]), g, rho)


def gaps(frame, h_max):
    """Gaps h = r / (R_i + R_j) - 1 of every pair with h <= h_max (contacts have h <= 0)."""
    R = np.asarray(frame.radius, float)
    pairs, r = pairs_within(frame.position, frame.box_lengths, frame.box_tilt,
                            2.0 * R.max() * (1.0 + h_max))
    h = r / (R[pairs[:, 0]] + R[pairs[:, 1]]) - 1.0
    return h[h <= h_max]


@dataclass(frozen=True)
class GapStatistics:
    gaps: np.ndarray          # positive gaps up to h_max, pooled over frames
    n_particles: int          # summed over frames (for densities per particle)
    fit: PowerLawFit          # gap density ~ h^exponent, exponent = -gamma_g

    @property
    def gamma_g(self):
        return -self.fit.exponent

    @property
    def gamma_g_error(self):
        return self.fit.error

    def density(self, bins=30, h_min=1e-7):
        """(h, pairs per particle per unit h) on logarithmic bins: proportional to g near contact."""
        edges = np.geomspace(h_min, self.fit.hi * 2, bins + 1)
        counts, _ = np.histogram(self.gaps, edges)
        return np.sqrt(edges[1:] * edges[:-1]), counts / (self.n_particles * np.diff(edges))


def gap_statistics(frames, gap_range=GAP_RANGE, h_max=None):
    """Positive gaps of the frames and the fitted near-contact exponent gamma_g."""
    h_max = h_max or 2.0 * gap_range[1]
    pooled, n = [], 0
    for f in frames:
        h = gaps(f, h_max)
        pooled.append(h[h > 0])
        n += f.n_particles
    h = np.concatenate(pooled) if pooled else np.empty(0)
    return GapStatistics(h, n, fit_power_law(h, *gap_range))
