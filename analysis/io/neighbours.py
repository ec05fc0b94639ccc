"""Neighbour search in the periodic Lees-Edwards box: every pair closer than a cutoff.

MDAnalysis finds the candidate pairs (its grid search handles the tilted box as a
triclinic cell); it works in float32, so the candidates are searched with a small
margin on the radius and the separations are recomputed in float64 by our exact
minimum image: a near-contact gap of 1e-7 d is below float32's resolution at box
coordinates of order 10.  The margin grows with the box: float32 rounds a coordinate x
by up to 6e-8 |x|, so at the 10^6-disc box (x ~ 1200) a separation can be off by
~2e-4, more than the relative margin alone, and a contact would be missed.
"""

import numpy as np
from MDAnalysis.lib.distances import self_capped_distance

from analysis.io import checks
from analysis.io.geometry import box_matrix, minimum_image

PAD = 1e-4                     # relative margin on the float32 search radius
F32_EPS = float(np.finfo(np.float32).eps)
# the largest cell searched, in particle diameters: there the float32 rounding margin
# (search_radius) is 0.1 diameter, ~20 % more candidates in 2D (10^6 discs: ~850 across)
MAX_EXTENT = 2e5


def search_radius(cutoff, extent):
    """The float32 search radius that misses no pair closer than ``cutoff`` (float64)
    among coordinates of magnitude up to ``extent``: each of a pair's D coordinates
    rounds by up to eps/2 |x|, so the separation moves by at most sqrt(D) eps extent
    (< 2 eps extent); twice that, plus the relative margin for MDAnalysis's own float32
    arithmetic."""
    return cutoff * (1 + PAD) + 4 * F32_EPS * extent


def _mda_box(box_lengths, box_tilt, cutoff):
    """[lx, ly, lz, alpha, beta, gamma] of our box; 2D gets a slab in z thick enough
    that no z image comes within the cutoff."""
    L = np.asarray(box_lengths, float)
    if L.size == 2:
        b = np.hypot(box_tilt, L[1])
        gamma = np.degrees(np.arccos(box_tilt / b))
        return np.array([L[0], b, 4.0 * cutoff, 90.0, 90.0, gamma])
    c = np.hypot(box_tilt, L[2])
    beta = np.degrees(np.arccos(box_tilt / c))
    return np.array([L[0], L[1], c, 90.0, beta, 90.0])


def _wrap(pos3, box_lengths, box_tilt, dim):
    """Positions folded into the primary cell (MDAnalysis's grid expects them there)."""
    H = box_matrix(box_lengths, box_tilt)
    frac = np.linalg.solve(H, pos3[:, :dim].T).T
    frac -= np.floor(frac)
    out = pos3.copy()
    out[:, :dim] = frac @ H.T
    return out


def pair_vectors(position, box_lengths, box_tilt, cutoff):
    """(pairs (P, 2) with i < j, separations x_j - x_i at the minimum image (P, dim))
    of every pair closer than ``cutoff``, in float64."""
    pos = np.asarray(position, float)
    n, dim = pos.shape
    if n < 2:
        return np.zeros((0, 2), np.int64), np.zeros((0, dim))
    pos3 = pos if dim == 3 else np.column_stack([pos, np.zeros(n)])
    wrapped = _wrap(pos3, box_lengths, box_tilt, dim)
    extent = float(np.abs(wrapped).max()) + float(np.max(box_lengths)) + abs(float(box_tilt))
    pairs = self_capped_distance(wrapped.astype(np.float32), search_radius(cutoff, extent),
                                 box=_mda_box(box_lengths, box_tilt, cutoff),
                                 return_distances=False)
    pairs = np.sort(np.asarray(pairs, np.int64).reshape(-1, 2), axis=1)
    delta = minimum_image(pos[pairs[:, 1]] - pos[pairs[:, 0]], box_lengths, box_tilt)
    keep = np.einsum("ij,ij->i", delta, delta) <= cutoff * cutoff
    return pairs[keep], delta[keep]


def pairs_within(position, box_lengths, box_tilt, cutoff):
    """(pairs (P, 2) with i < j, exact float64 distances (P,)) of all pairs closer than cutoff."""
    pairs, delta = pair_vectors(position, box_lengths, box_tilt, cutoff)
    return pairs, np.linalg.norm(delta, axis=1)


def gap_contacts(position, radius, box_lengths, box_tilt, gap):
    """The gap contact rule: every pair with |r_ij| < (R_i + R_j)(1 + gap), found from
    the positions over every periodic (Lees-Edwards) image.

    Returns (contacts (C, 2) int64 with i < j, sorted; branch (C, dim): x_j - x_i at the
    minimum image).  ``gap = 0`` keeps the overlapping pairs only.  Below jamming a
    minimised packing has zero energy and its overlaps (~1e-14) are set by where the
    minimiser stopped; the gap rule counts a pair 1e-9 apart like one 1e-9 inside.
    """
    gap = checks.gap(gap, "gap")
    radius = np.asarray(radius, float)
    if radius.size == 0:
        return np.zeros((0, 2), np.int64), np.zeros((0, np.shape(position)[1]))
    cutoff = 2.0 * radius.max() * (1.0 + gap)
    pairs, delta = pair_vectors(position, box_lengths, box_tilt, cutoff)
    reach = (radius[pairs[:, 0]] + radius[pairs[:, 1]]) * (1.0 + gap)
    keep = np.einsum("ij,ij->i", delta, delta) < reach * reach
    pairs, delta = pairs[keep], delta[keep]
    order = np.lexsort((pairs[:, 1], pairs[:, 0]))
    return pairs[order], delta[order]
