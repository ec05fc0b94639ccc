"""Percolation of a set of discs through the periodic (Lees-Edwards) box.

A set of sites and the contacts among them percolates along a direction by one of
three definitions (all in the box's lattice frame, fractional coordinates s = H^-1 x,
where Lees-Edwards images are the integer lattice):

* ``box``: a connected component made of contacts that do not cross the box boundary
  spans the box edge to edge: its extent in s_x (or s_y), plus one disc diameter,
  reaches 1.  Along a diagonal (s_x + s_y or s_x - s_y, extent 2 corner to corner,
  where a packing has few discs) it must reach 2 x 3/4: within a quarter of each corner.
* ``extended``: the paper's definition: the box surrounded by its 8 periodic copies
  (Lees-Edwards shifted), contacts across copies included, and a component spanning
  that 3 x 3 area the same way (extent 3 - one diameter along x, y; 6 x 3/4 along the
  diagonals).
* ``wrapping``: a component whose unwrapped copy reaches its own image (a cycle of
  contacts with a non-zero lattice shift n): the infinite-system limit.  Along a
  direction when the lattice of its cycle shifts holds a vector along it: x (k, 0),
  y (0, k), dilative (k, k), compressive (k, -k); every direction when the cycle
  shifts span the plane.

Directions: x (flow), y (gradient), dilative and compressive (the principal axes of
the shear: with the tilt growing, (1, 1) stretches and (1, -1) compresses).  "one":
x or y or compressive; "all": (x and y) or (compressive and dilative), as in the SI.
The same in 3D (for the load-bearing backbone): x (flow), y (vorticity), z (gradient),
the shear plane's diagonals (1, 0, +-1), the 3 x 3 x 3 extended system; "one": x, y, z
or compressive; "all": (x, y and z) or (compressive, dilative and y).

``set_percolation(frame, particles, contacts)``: those flags for any set of discs and
contacts of a frame (a rigid cluster, the over-constrained region, the 2D or 3D
load-bearing backbone); ``flat_flags``: as the result files' attribute names.
"""

import itertools

import numpy as np
import scipy.sparse as sp
from numba import njit
from scipy.sparse.csgraph import connected_components

from analysis.io.geometry import box_matrix, image_shift

DIAGONAL_SLACK = 0.25   # diagonals: reach within a quarter of the span of each corner
# directions in the box's lattice coordinates; the diagonals lie in the shear plane (flow x
# and gradient: y in 2D, z in 3D)
DIRECTION_VECTORS = {
    2: {"x": (1, 0), "y": (0, 1), "dilative": (1, 1), "compressive": (1, -1)},
    3: {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1), "dilative": (1, 0, 1), "compressive": (1, 0, -1)},
}


def _spanning(n_nodes, edges, s, tol, scale):
    """Per direction: does a component of this (non-periodic) graph span ``scale`` boxes?"""
    dirs = DIRECTION_VECTORS[s.shape[1]]
    if n_nodes == 0:
        return {d: False for d in dirs}
    g = sp.coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n_nodes, n_nodes))
    _, label = connected_components(g, directed=False)
    out = {}
    for d, v in dirs.items():
        xi = s @ np.asarray(v, float)
        hi = np.full(label.max() + 1, -np.inf)
        lo = np.full(label.max() + 1, np.inf)
        np.maximum.at(hi, label, xi)
        np.minimum.at(lo, label, xi)
        if sum(map(abs, v)) == 1:
            need = scale - tol                 # edge to edge, one diameter of slack
        else:
            need = 2.0 * scale * (1 - DIAGONAL_SLACK)
        out[d] = bool(np.any(hi - lo >= need))
    return out


@njit(cache=True)
def _independent(basis, rank, c, dim):
    """Is the integer vector c independent of the rank vectors in basis (rank < dim)?"""
    if rank == 0:
        return c[0] != 0 or c[1] != 0 or (dim == 3 and c[2] != 0)
    a = basis[0]
    if dim == 2:
        return a[0] * c[1] - a[1] * c[0] != 0
    cx = a[1] * c[2] - a[2] * c[1]
    cy = a[2] * c[0] - a[0] * c[2]
    cz = a[0] * c[1] - a[1] * c[0]
    if rank == 1:
        return cx != 0 or cy != 0 or cz != 0
    b = basis[1]                            # rank 2 in 3D: the triple product
    return cx * b[0] + cy * b[1] + cz * b[2] != 0


@njit(cache=True)
def _unwrap(n_nodes, ptr, nbr, shift, dim):
    """BFS lattice offsets; per component a basis of its cycle shifts (up to dim - 1
    vectors kept) and their rank."""
    comp = -np.ones(n_nodes, np.int64)
    off = np.zeros((n_nodes, dim), np.int64)
    basis = np.zeros((n_nodes, 2, dim), np.int64)
    rank = np.zeros(n_nodes, np.int64)
    queue = np.zeros(n_nodes, np.int64)
    c = np.zeros(dim, np.int64)
    n_comp = 0
    for root in range(n_nodes):
        if comp[root] >= 0:
            continue
        comp[root] = n_comp
        head, tail = 0, 1
        queue[0] = root
        while head < tail:
            v = queue[head]
            head += 1
            for p in range(ptr[v], ptr[v + 1]):
                w = nbr[p]
                if comp[w] < 0:
                    comp[w] = n_comp
                    for a in range(dim):
                        off[w, a] = off[v, a] + shift[p, a]
                    queue[tail] = w
                    tail += 1
                    continue
                r = rank[n_comp]
                if r == dim:
                    continue
                for a in range(dim):
                    c[a] = off[v, a] + shift[p, a] - off[w, a]
                if _independent(basis[n_comp], r, c, dim):
                    if r < 2:
                        for a in range(dim):
                            basis[n_comp, r, a] = c[a]
                    rank[n_comp] = r + 1
        n_comp += 1
    return comp, basis[:n_comp], rank[:n_comp]


def wrapping_components(n_nodes, edges, shifts):
    """Component of each node and, per component, whether it wraps along each direction
    of DIRECTION_VECTORS (2D: x, y, dilative (1, 1), compressive (1, -1); 3D: x, y, z,
    and the shear plane's (1, 0, 1), (1, 0, -1)): whether the lattice of its cycle shifts
    holds a non-zero vector along it (all of them when the cycles span the space).
    Returns (component (n,), wraps (n_comp, directions) bool, rank (n_comp,): 0 no
    wrapping, up to dim)."""
    shifts = np.asarray(shifts, np.int64)
    dim = shifts.shape[1] if shifts.ndim == 2 and shifts.shape[1] in (2, 3) else 2
    edges = np.asarray(edges, np.int64).reshape(-1, 2)
    shifts = shifts.reshape(-1, dim)
    ends = np.concatenate([edges[:, 0], edges[:, 1]])
    other = np.concatenate([edges[:, 1], edges[:, 0]])
    sh = np.concatenate([shifts, -shifts])
    order = np.argsort(ends, kind="stable")
    ptr = np.zeros(n_nodes + 1, np.int64)
    np.cumsum(np.bincount(ends, minlength=n_nodes), out=ptr[1:])
    comp, basis, rank = _unwrap(n_nodes, ptr, other[order], np.ascontiguousarray(sh[order]), dim)
    dirs = np.array(list(DIRECTION_VECTORS[dim].values()), np.int64)
    wraps = np.zeros((len(rank), len(dirs)), bool)
    wraps[rank == dim] = True
    for k, v in enumerate(dirs):
        a = basis[:, 0]
        if dim == 2:
            along = a[:, 0] * v[1] - a[:, 1] * v[0] == 0
            wraps[rank == 1, k] = along[rank == 1]
        else:
            cross = np.cross(a, v)
            wraps[rank == 1, k] = ~np.any(cross[rank == 1], axis=1)
            triple = np.einsum("ij,ij->i", np.cross(a, basis[:, 1]), np.broadcast_to(v, a.shape))
            wraps[rank == 2, k] = triple[rank == 2] == 0
    return comp, wraps, rank


def percolation(frac, diameter, edges, shifts):
    """Percolation flags of the sites with fractional positions ``frac`` (n, dim) joined by
    ``edges`` (E, 2) with lattice image shifts ``shifts`` (E, dim) (branch = x_j - x_i + H n).

    ``diameter``: one particle diameter in fractional units per axis (the edge tolerance).
    Returns {definition: {direction: bool}}, plus "one" and "all" per definition.
    """
    frac = np.asarray(frac, float)
    dim = frac.shape[1] if frac.ndim == 2 and frac.shape[1] in (2, 3) else 2
    frac = frac.reshape(-1, dim)
    edges = np.asarray(edges, np.int64).reshape(-1, 2)
    shifts = np.asarray(shifts, np.int64).reshape(-1, dim)
    n = len(frac)
    tol = float(diameter)
    inside = np.all(shifts == 0, axis=1)
    flags = {"box": _spanning(n, edges[inside], frac, tol, 1.0)}
    # the 3^dim extended system: node (v, copy) with copy offsets c in {-1, 0, 1}^dim
    copies = np.array(list(itertools.product((-1, 0, 1), repeat=dim)), np.int64)
    place = 3 ** np.arange(dim - 1, -1, -1)           # copy c has index sum((c + 1) 3^(dim-1-a))
    src, dst = [], []
    for k, c in enumerate(copies):
        target = c + shifts
        ok = np.all(np.abs(target) <= 1, axis=1)
        tk = (target[ok] + 1) @ place
        src.append(k * n + edges[ok, 0])
        dst.append(tk * n + edges[ok, 1])
    big_edges = np.column_stack([np.concatenate(src), np.concatenate(dst)]) if n else np.zeros((0, 2), np.int64)
    big_frac = (frac[None, :, :] + copies[:, None, :]).reshape(-1, dim)
    flags["extended"] = _spanning(len(copies) * n, big_edges, big_frac, tol, 3.0)
    names = list(DIRECTION_VECTORS[dim])
    if n:
        _, wraps, _ = wrapping_components(n, edges, shifts)
        any_wrap = wraps.any(axis=0) if len(wraps) else np.zeros(len(names), bool)
    else:
        any_wrap = np.zeros(len(names), bool)
    flags["wrapping"] = dict(zip(names, map(bool, any_wrap)))
    for f in flags.values():
        if dim == 2:
            f["one"] = f["x"] or f["y"] or f["compressive"]
            f["all"] = (f["x"] and f["y"]) or (f["compressive"] and f["dilative"])
        else:
            f["one"] = f["x"] or f["y"] or f["z"] or f["compressive"]
            f["all"] = (f["x"] and f["y"] and f["z"]) or (f["compressive"] and f["dilative"] and f["y"])
    return flags


def lattice_shifts(frame, contacts):
    """Integer image vector n of each contact (branch = x_j - x_i + H n)."""
    i, j = contacts[:, 0], contacts[:, 1]
    sep = frame.position[j] - frame.position[i]
    return np.round(image_shift(frame.branch, sep, frame.box_lengths, frame.box_tilt)).astype(np.int64)


def subset_percolation(frame, frac, tol, sites, contacts, shifts):
    """``percolation`` of the discs ``sites`` joined by the ``contacts`` among them (with their
    image ``shifts``); ``frac``: every disc's fractional position, ``tol``: the spanning tolerance."""
    mask = np.zeros(frame.n_particles, bool)
    mask[sites] = True
    keep = mask[contacts[:, 0]] & mask[contacts[:, 1]]
    local = -np.ones(frame.n_particles, np.int64)
    local[sites] = np.arange(len(sites))
    edges = local[contacts[keep]]
    return percolation(frac[sites], tol, edges, shifts[keep])


def set_percolation(frame, particles, contacts):
    """Percolation flags ({definition: {direction: bool}}) of the discs of the mask
    ``particles`` (N,) joined by the frame's contacts of the mask ``contacts`` (C,):
    the rigidity analysis's definitions (in 3D their extension, ``analysis.rigidity.percolation``),
    for any set: the load-bearing backbone, for example."""
    contacts = np.asarray(contacts, bool)
    pairs = np.asarray(frame.contacts, np.int64).reshape(-1, 2)
    H = box_matrix(frame.box_lengths, frame.box_tilt)
    frac = np.linalg.solve(H, frame.position.T).T
    frac -= np.floor(frac)
    tol = 2 * frame.radius.max() / frame.box_lengths.min()
    return subset_percolation(frame, frac, tol, np.flatnonzero(particles), pairs[contacts],
                            lattice_shifts(frame, pairs)[contacts])


def flat_flags(table, prefix="percolates"):
    """{definition: {direction: bool}} -> {prefix_<direction>[_<definition>]: bool} (the
    extended-system definition unsuffixed), the attribute names of the result files."""
    out = {}
    for definition, dirs in table.items():
        for d, v in dirs.items():
            out[f"{prefix}_{d}" + ("" if definition == "extended" else f"_{definition}")] = bool(v)
    return out
