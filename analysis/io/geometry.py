"""Periodic (Lees-Edwards) box geometry.

The box is LAMMPS's triclinic box with a single tilt: shear flow along x with the
gradient along y (2D, tilt ``xy``) or z (3D, tilt ``xz``).  Its edge vectors are the
columns of the lower-triangular-like matrix ``H``:

    2D:  a = (lx, 0),        b = (xy, ly)
    3D:  a = (lx, 0, 0),     b = (0, ly, 0),     c = (xz, 0, lz)

A periodic image of a point x is x + H n for an integer vector n; for a sheared
box this is exactly the Lees-Edwards image (crossing the gradient boundary shifts x
by the tilt).
"""

import numpy as np


def box_matrix(box_lengths, box_tilt):
    """Edge vectors of the periodic box as the columns of a (dim, dim) matrix."""
    lengths = np.asarray(box_lengths, dtype=float)
    dim = lengths.size
    if dim not in (2, 3):
        raise ValueError(f"box_lengths must have 2 or 3 entries, got {dim}")
    H = np.diag(lengths)
    H[0, dim - 1] = float(box_tilt)  # 2D: H[0, 1] = xy; 3D: H[0, 2] = xz
    return H


def minimum_image(delta, box_lengths, box_tilt):
    """Shortest periodic image of separation vectors ``delta`` (shape (..., dim)).

    Reduces the fractional coordinates to [-1/2, 1/2) and then checks the
    neighbouring images, which is exact also for strongly tilted boxes.
    """
    H = box_matrix(box_lengths, box_tilt)
    delta = np.asarray(delta, dtype=float)
    frac = np.linalg.solve(H, delta.reshape(-1, H.shape[0]).T).T
    frac -= np.round(frac)
    best = frac @ H.T
    best_norm = np.einsum("ij,ij->i", best, best)
    dim = H.shape[0]
    for shift in np.array(np.meshgrid(*[[-1, 0, 1]] * dim)).reshape(dim, -1).T:
        if not shift.any():
            continue
        cand = (frac + shift) @ H.T
        norm = np.einsum("ij,ij->i", cand, cand)
        better = norm < best_norm
        best[better] = cand[better]
        best_norm[better] = norm[better]
    return best.reshape(delta.shape)


def image_shift(branch, separation, box_lengths, box_tilt):
    """Integer image vector n with branch = separation + H n (as floats, unrounded)."""
    H = box_matrix(box_lengths, box_tilt)
    diff = np.asarray(branch, float) - np.asarray(separation, float)
    return np.linalg.solve(H, diff.T).T


def wrap_positions(position, box_lengths, box_tilt):
    """Positions moved into the cell {H s : 0 <= s < 1} by lattice vectors (any periodic
    image is the same particle).  Rows already inside are returned unchanged, bit for bit;
    a wrapped row may land on s = 1 by round-off."""
    position = np.asarray(position, dtype=float)
    if position.size == 0:
        return position
    H = box_matrix(box_lengths, box_tilt)
    frac = np.linalg.solve(H, position.T).T
    outside = np.any((frac < 0) | (frac >= 1), axis=1)
    if not outside.any():
        return position
    out = position.copy()
    inside = frac[outside] - np.floor(frac[outside])
    out[outside] = inside @ H.T
    return out


def cell_width(box_lengths, box_tilt):
    """The smallest distance between opposite faces of the cell, its tilt first reduced to
    [-lx/2, lx/2] (the same lattice of images).  No periodic image vector is shorter (one
    with a nonzero k-th component crosses face pair k at least once), so a pair closer
    than half of it has a single nearest image."""
    lx = float(np.asarray(box_lengths, float)[0])
    tilt = float(box_tilt) - lx * np.round(float(box_tilt) / lx)
    inverse = np.linalg.inv(box_matrix(box_lengths, tilt))
    return float(1.0 / np.linalg.norm(inverse, axis=1).max())
