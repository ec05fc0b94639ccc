"""Spatial correlation of the contact stress (SI Fig. S8).

Each contact c carries the bond stress s_c = b_a F_b (component ab of b (x) F_c, b the
branch vector, F_c the force on the first particle) at the contact point.  The
correlation at separation X is

    C_ab(X) = < (s_c - <s>) (s_c' - <s>) >_{pairs |x_c - x_c'| in bin X} / Var(s),

so C = 1 at X = 0 and C = 0 for an uncorrelated field.  ab = xz (3D) / xy (2D) is the
shear plane; the other planes are the references of Fig. S8(b).
"""

from dataclasses import dataclass

import numpy as np

from analysis.io.neighbours import pairs_within

PLANES = {"xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}


@dataclass(frozen=True)
class StressCorrelation:
    distance: np.ndarray    # bin centres
    correlation: np.ndarray
    n_pairs: np.ndarray     # pairs per bin


def bond_stress(branch, force_on_i, plane):
    a, b = PLANES[plane]
    return -np.asarray(branch)[:, a] * np.asarray(force_on_i)[:, b]


def contact_points(position, contacts, branch, radius):
    """Contact points x_i + R_i / (R_i + R_j) b (b = x_j - x_i, minimum image)."""
    i, j = np.asarray(contacts).T
    R = np.asarray(radius, float)
    w = (R[i] / (R[i] + R[j]))[:, None]
    return np.asarray(position, float)[i] + w * np.asarray(branch, float)


def stress_correlation(points, values, box_lengths, box_tilt, r_max, bins=20):
    """C(X) of ``values`` sitting at ``points`` in the periodic box, X up to r_max."""
    s = np.asarray(values, float)
    s = s - s.mean()
    var = s.var()
    edges = np.linspace(0.0, r_max, bins + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    if not var > 0:
        return StressCorrelation(centres, np.full(bins, np.nan), np.zeros(bins, np.int64))
    pairs, r = pairs_within(points, box_lengths, box_tilt, r_max)
    prod = s[pairs[:, 0]] * s[pairs[:, 1]]
    k = np.clip(np.digitize(r, edges) - 1, 0, bins - 1)
    n = np.bincount(k, minlength=bins)
    total = np.bincount(k, weights=prod, minlength=bins)
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(n > 0, total / n / var, np.nan)
    return StressCorrelation(centres, c, n)
