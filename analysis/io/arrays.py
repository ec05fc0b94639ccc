"""Networks from arrays: the Python entry point for contact networks made elsewhere
(another simulation code, an experiment's tracked discs).

    frame = network_frame(position, radius, box_lengths, box_tilt, contacts=pairs)
    write_network("mine.h5", make_network([frame], source="my code"))

``contacts`` may list a pair in either order; the format's i < j is made here (a
swapped pair's branch and tangential force change sign: n -> -n, and the force on
j from i is -F_ij).  Branches not given are the minimum image of x_j - x_i, which is
the contact's image whenever particles are smaller than half the box.  Contacts not
given are found by the gap rule (:func:`analysis.io.neighbours.gap_contacts`).
Every frame is validated as a file's would be, so a bad array raises
:class:`~analysis.io.network.NetworkFormatError` naming the field.
"""

import numpy as np

from analysis.io import checks
from analysis.io.geometry import cell_width, minimum_image, wrap_positions
from analysis.io.neighbours import MAX_EXTENT, gap_contacts
from analysis.io.network import (
    Frame,
    Network,
    NetworkFormatError,
    check_not_empty,
    precision_of,
    validate_frame,
    validate_network,
)


def _pairs(contacts, n, where):
    try:
        pairs = np.asarray(contacts)
    except (TypeError, ValueError):          # ragged rows
        raise NetworkFormatError(f"{where}: 'contacts' is not a (C, 2) array of integer particle "
                                 f"indices in [0, {n})") from None
    if pairs.size == 0:
        return np.zeros((0, 2), np.int64)
    if pairs.ndim != 2 or pairs.shape[1] != 2 or pairs.dtype.kind not in "iu":
        raise NetworkFormatError(f"{where}: 'contacts' has shape {pairs.shape} and dtype {pairs.dtype}, "
                                 f"expected (C, 2) integer particle indices in [0, {n})")
    return pairs.astype(np.int64)


def _floats(value, name, where):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise NetworkFormatError(f"{where}: '{name}' must be numbers; got {type(value).__name__} "
                                 f"{str(value)[:40]!r}") from None
    return arr


def check_search_input(position, radius, box_lengths, box_tilt, gap, where):
    """The gap rule's contact search assumes a finite cell and finite particles, and a
    cell its float32 candidates resolve: what a damaged file gives (an inf coordinate, a
    NaN radius, a box 1e38 across) is named here, not met there."""
    if not (np.all(np.isfinite(box_lengths)) and np.all(box_lengths > 0) and np.isfinite(box_tilt)):
        raise NetworkFormatError(f"{where}: the box {box_lengths.tolist()}, tilt {box_tilt!r}: expected "
                                 f"finite lengths > 0 and a finite tilt")
    bad = np.flatnonzero(~np.all(np.isfinite(position), axis=1) | ~np.isfinite(radius) | ~(radius > 0))
    if bad.size:
        k = int(bad[0])
        raise NetworkFormatError(f"{where}: particle {k}: position {position[k].tolist()}, radius "
                                 f"{float(radius[k])!r}: expected finite numbers and a radius > 0")
    extent = float(np.max(box_lengths)) + abs(float(box_tilt))
    diameter = 2 * float(np.max(radius))
    width = cell_width(box_lengths, box_tilt)
    if diameter * (1 + gap) >= width / 2:
        raise NetworkFormatError(f"{where}: the contact distance of the largest particles ({diameter:.6g} "
                                 f"x (1 + gap)) is not below half the cell's width {width:.6g}: a pair "
                                 f"could touch through two periodic images")
    if extent > MAX_EXTENT * diameter:
        raise NetworkFormatError(f"{where}: the box is {extent:.3g} across, {extent / diameter:.3g} particle "
                                 f"diameters: the contact search resolves cells up to {MAX_EXTENT:.0e} "
                                 f"diameters (float32 candidates)")


def _number(value, name, where):
    arr = _floats(value, name, where)
    if arr.shape != ():
        raise NetworkFormatError(f"{where}: '{name}' has shape {arr.shape}, expected one number")
    return float(arr)


def network_frame(position, radius, box_lengths, box_tilt=0.0, contacts=None, branch=None, *,
                  gap=0.0, strain=0.0, energy=float("nan"), force_normal=None, force_tangential=None,
                  attrs=None, precision=None, where="network_frame"):
    """One validated :class:`~analysis.io.network.Frame` from arrays.

    position (N, D), radius (N,) or one number, box_lengths (D,), box_tilt (xy in 2D,
    xz in 3D; 0 for an unsheared box); contacts (C, 2) indices or None (gap rule with
    ``gap``: every pair with |r_ij| < (R_i + R_j)(1 + gap)); branch (C, D) or None;
    optional contact forces (force on i from j is -f_n n + f_t, f_t in the lab frame).
    ``precision``: the inputs' relative precision (default: float32 arrays among them give
    float32's); the consistency checks allow the round-off of that precision.
    """
    if precision is None:
        precision = precision_of(position, radius, branch, box_lengths)
    position = _floats(position, "position", where)
    if position.ndim != 2 or position.shape[1] not in (2, 3):
        raise NetworkFormatError(f"{where}: 'position' has shape {position.shape}, expected (N, 2) or (N, 3)")
    n, dim = position.shape
    check_not_empty(n, where)
    gap = checks.gap(gap, "gap")
    radius = _floats(radius, "radius", where)
    if radius.ndim == 0:
        radius = np.full(n, float(radius))
    if radius.shape != (n,):
        raise NetworkFormatError(f"{where}: 'radius' has shape {radius.shape}, expected ({n},) "
                                 f"(one per particle) or one number")
    box_lengths = _floats(box_lengths, "box_lengths", where).reshape(-1)
    if box_lengths.shape != (dim,):
        raise NetworkFormatError(f"{where}: 'box_lengths' has {box_lengths.size} entries, expected {dim}")
    box_tilt, strain, energy = (_number(v, name, where) for v, name in
                                ((box_tilt, "box_tilt"), (strain, "strain"), (energy, "energy")))
    normal = None if force_normal is None else _floats(force_normal, "force_normal", where)
    tangential = None if force_tangential is None else _floats(force_tangential, "force_tangential", where)
    if contacts is None:
        if branch is not None or normal is not None or tangential is not None:
            raise NetworkFormatError(f"{where}: 'branch' or forces given without 'contacts'")
        check_search_input(position, radius, box_lengths, box_tilt, gap, where)
        pairs, branch = gap_contacts(position, radius, box_lengths, box_tilt, gap)
    else:
        pairs = _pairs(contacts, n, where)
        if branch is None:
            inside = (pairs >= 0) & (pairs < n)
            if not inside.all():
                k = int(np.flatnonzero(~inside.all(axis=1))[0])
                raise NetworkFormatError(f"{where}: contact {k} = ({int(pairs[k, 0])}, {int(pairs[k, 1])}): "
                                         f"index out of range [0, {n})")
            branch = minimum_image(position[pairs[:, 1]] - position[pairs[:, 0]], box_lengths, box_tilt)
        branch = _floats(branch, "branch", where).copy()
        if branch.shape != (len(pairs), dim):
            raise NetworkFormatError(f"{where}: 'branch' has shape {branch.shape}, expected "
                                     f"({len(pairs)}, {dim}): one vector per contact")
        swap = pairs[:, 0] > pairs[:, 1]
        pairs[swap] = pairs[swap][:, ::-1]
        branch[swap] *= -1
        if tangential is not None and tangential.shape == branch.shape:
            tangential = tangential.copy()
            tangential[swap] *= -1
    if n and np.all(np.isfinite(position)) and np.all(np.isfinite(box_lengths)) and np.all(box_lengths > 0):
        position = wrap_positions(position, box_lengths, box_tilt)     # any image: into the cell
    frame = Frame(strain=strain, box_lengths=box_lengths, box_tilt=box_tilt,
                  position=position, radius=radius, contacts=pairs, branch=branch, energy=energy,
                  force_normal=normal, force_tangential=tangential, attrs=dict(attrs or {}),
                  precision=precision)
    validate_frame(frame, dim, where, gap)
    return frame


def make_network(frames, gap=0.0, **attrs):
    """A validated :class:`~analysis.io.network.Network` of ``frames`` (in strain order).

    ``gap``: the h_c the frames' contacts were found with (recorded as the root
    attributes ``contact_rule = "gap"``, ``contact_gap``); further keyword arguments
    become root attributes (``source=...``, ``seed=...``).
    """
    frames = list(frames)
    if not frames:
        raise NetworkFormatError("make_network: no frames")
    meta = {"source": "python"}
    if gap:
        meta.update(contact_rule="gap", contact_gap=float(gap))
    meta.update(attrs)
    net = Network(dim=frames[0].dim, frames=frames, attrs=meta)
    validate_network(net, "make_network")
    return net
