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
"""

import numpy as np
import scipy.sparse as sp
from numba import njit
from scipy.sparse.csgraph import connected_components

DIRECTIONS = ("x", "y", "dilative", "compressive")
DEFINITIONS = ("box", "extended", "wrapping")
DIAGONAL_SLACK = 0.25   # diagonals: reach within a quarter of the span of each corner


def _coordinate(s, direction):
    if direction == "x":
        return s[:, 0]
    if direction == "y":
        return s[:, 1]
    return s[:, 0] + s[:, 1] if direction == "dilative" else s[:, 0] - s[:, 1]


def _spanning(n_nodes, edges, s, tol, scale):
    """Per direction: does a component of this (non-periodic) graph span ``scale`` boxes?"""
    if n_nodes == 0:
        return {d: False for d in DIRECTIONS}
    g = sp.coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(n_nodes, n_nodes))
    _, label = connected_components(g, directed=False)
    out = {}
    for d in DIRECTIONS:
        xi = _coordinate(s, d)
        hi = np.full(label.max() + 1, -np.inf)
        lo = np.full(label.max() + 1, np.inf)
        np.maximum.at(hi, label, xi)
        np.minimum.at(lo, label, xi)
        if d in ("x", "y"):
            need = scale - tol                 # edge to edge, one diameter of slack
        else:
            need = 2.0 * scale * (1 - DIAGONAL_SLACK)
        out[d] = bool(np.any(hi - lo >= need))
    return out


@njit(cache=True)
def _unwrap(n_nodes, ptr, nbr, shift):
    """BFS lattice offsets; per component the first non-zero cycle shift and whether
    the cycle shifts span the plane (rank 2)."""
    comp = -np.ones(n_nodes, np.int64)
    off = np.zeros((n_nodes, 2), np.int64)
    first = np.zeros((n_nodes, 2), np.int64)
    rank = np.zeros(n_nodes, np.int64)
    queue = np.zeros(n_nodes, np.int64)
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
                ox = off[v, 0] + shift[p, 0]
                oy = off[v, 1] + shift[p, 1]
                if comp[w] < 0:
                    comp[w] = n_comp
                    off[w, 0] = ox
                    off[w, 1] = oy
                    queue[tail] = w
                    tail += 1
                    continue
                cx = ox - off[w, 0]
                cy = oy - off[w, 1]
                if cx == 0 and cy == 0:
                    continue
                if rank[n_comp] == 0:
                    first[n_comp, 0] = cx
                    first[n_comp, 1] = cy
                    rank[n_comp] = 1
                elif first[n_comp, 0] * cy - first[n_comp, 1] * cx != 0:
                    rank[n_comp] = 2
        n_comp += 1
    return comp, first[:n_comp], rank[:n_comp]


def wrapping_components(n_nodes, edges, shifts):
    """Component of each node and, per component, whether it wraps along x, y, the
    dilative (1, 1) and the compressive (1, -1) lattice direction: whether the lattice
    of its cycle shifts holds a non-zero vector along that direction (all of them when
    the cycles span the plane).  Returns (component (n,), wraps (n_comp, 4) bool, rank
    (n_comp,): 0 no wrapping, 1 along one lattice vector, 2 both)."""
    edges = np.asarray(edges, np.int64).reshape(-1, 2)
    shifts = np.asarray(shifts, np.int64).reshape(-1, 2)
    ends = np.concatenate([edges[:, 0], edges[:, 1]])
    other = np.concatenate([edges[:, 1], edges[:, 0]])
    sh = np.concatenate([shifts, -shifts])
    order = np.argsort(ends, kind="stable")
    ptr = np.zeros(n_nodes + 1, np.int64)
    np.cumsum(np.bincount(ends, minlength=n_nodes), out=ptr[1:])
    comp, g, rank = _unwrap(n_nodes, ptr, other[order], sh[order])
    one = rank == 1
    wraps = np.zeros((len(rank), 4), bool)
    wraps[rank == 2] = True
    wraps[one, 0] = g[one, 1] == 0
    wraps[one, 1] = g[one, 0] == 0
    wraps[one, 2] = g[one, 0] == g[one, 1]
    wraps[one, 3] = g[one, 0] == -g[one, 1]
    return comp, wraps, rank


def percolation(frac, diameter, edges, shifts):
    """Percolation flags of the sites with fractional positions ``frac`` (n, 2) joined by
    ``edges`` (E, 2) with lattice image shifts ``shifts`` (E, 2) (branch = x_j - x_i + H n).

    ``diameter``: one disc diameter in fractional units per axis (the edge tolerance).
    Returns {definition: {direction: bool}}, plus "one" and "all" per definition.
    """
    frac = np.asarray(frac, float).reshape(-1, 2)
    edges = np.asarray(edges, np.int64).reshape(-1, 2)
    shifts = np.asarray(shifts, np.int64).reshape(-1, 2)
    n = len(frac)
    tol = float(diameter)
    inside = np.all(shifts == 0, axis=1)
    flags = {"box": _spanning(n, edges[inside], frac, tol, 1.0)}
    # the 3 x 3 extended system: node (v, copy) with copy offsets c in {-1, 0, 1}^2
    copies = np.array([(a, b) for a in (-1, 0, 1) for b in (-1, 0, 1)], np.int64)
    src, dst = [], []
    for k, c in enumerate(copies):                 # copy k = 3 (a + 1) + (b + 1)
        target = c + shifts
        ok = np.all(np.abs(target) <= 1, axis=1)
        tk = 3 * (target[ok, 0] + 1) + target[ok, 1] + 1
        src.append(k * n + edges[ok, 0])
        dst.append(tk * n + edges[ok, 1])
    big_edges = np.column_stack([np.concatenate(src), np.concatenate(dst)]) if n else np.zeros((0, 2), np.int64)
    big_frac = (frac[None, :, :] + copies[:, None, :]).reshape(-1, 2)
    flags["extended"] = _spanning(9 * n, big_edges, big_frac, tol, 3.0)
    if n:
        _, wraps, _ = wrapping_components(n, edges, shifts)
        any_wrap = wraps.any(axis=0) if len(wraps) else np.zeros(4, bool)
    else:
        any_wrap = np.zeros(4, bool)
    flags["wrapping"] = dict(zip(DIRECTIONS, map(bool, any_wrap)))
    for f in flags.values():
        f["one"] = f["x"] or f["y"] or f["compressive"]
        f["all"] = (f["x"] and f["y"]) or (f["compressive"] and f["dilative"])
    return flags
