"""Percolation of a set of discs through the periodic (Lees-Edwards) box.

A set of sites and the contacts among them percolates along a direction by one of
three definitions (all in the box's lattice frame, fractional coordinates s = H^-1 x,
where Lees-Edwards images are the integer lattice):

* ``box``: a connected component made of contacts that do not cross the box boundary
  spans the box edge to edge: its extent in the coordinate, plus one disc diameter,
  reaches the box's extent (1 along x and y; 2 along the diagonals s_x +- s_y).
* ``extended``: the paper's definition: the box surrounded by its 8 periodic copies
  (Lees-Edwards shifted), contacts across copies included, and a component spanning
  that 3 x 3 area edge to edge (extent 3 along x, y; 6 along the diagonals).
* ``wrapping``: a component whose unwrapped copy reaches its own image (a cycle of
  contacts with a non-zero lattice shift n): the infinite-system limit.  Along x:
  n_x != 0; y: n_y != 0; dilative (s_x + s_y): n_x + n_y != 0; compressive
  (s_x - s_y): n_x - n_y != 0.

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
_SPAN = {"x": 1.0, "y": 1.0, "dilative": 2.0, "compressive": 2.0}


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
        span = _SPAN[d] * scale
        out[d] = bool(np.any(hi - lo + (2.0 if d in ("dilative", "compressive") else 1.0) * tol >= span))
    return out


@njit(cache=True)
def _unwrap(n_nodes, ptr, nbr, shift):
    """BFS lattice offsets; returns per-node component and, per component, the OR of
    the wrapping tests (x, y, x+y, x-y) over all cycles."""
    comp = -np.ones(n_nodes, np.int64)
    off = np.zeros((n_nodes, 2), np.int64)
    wraps = np.zeros((n_nodes, 4), np.bool_)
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
                else:
                    cx = ox - off[w, 0]
                    cy = oy - off[w, 1]
                    if cx != 0:
                        wraps[n_comp, 0] = True
                    if cy != 0:
                        wraps[n_comp, 1] = True
                    if cx + cy != 0:
                        wraps[n_comp, 2] = True
                    if cx - cy != 0:
                        wraps[n_comp, 3] = True
        n_comp += 1
    return comp, wraps[:n_comp]


def wrapping_components(n_nodes, edges, shifts):
    """(component of each node, (n_comp, 4) bool: wraps along x, y, x+y, x-y)."""
    edges = np.asarray(edges, np.int64).reshape(-1, 2)
    shifts = np.asarray(shifts, np.int64).reshape(-1, 2)
    ends = np.concatenate([edges[:, 0], edges[:, 1]])
    other = np.concatenate([edges[:, 1], edges[:, 0]])
    sh = np.concatenate([shifts, -shifts])
    order = np.argsort(ends, kind="stable")
    ptr = np.zeros(n_nodes + 1, np.int64)
    np.cumsum(np.bincount(ends, minlength=n_nodes), out=ptr[1:])
    return _unwrap(n_nodes, ptr, other[order], sh[order])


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
        _, wraps = wrapping_components(n, edges, shifts)
        any_wrap = wraps.any(axis=0) if len(wraps) else np.zeros(4, bool)
    else:
        any_wrap = np.zeros(4, bool)
    flags["wrapping"] = dict(zip(DIRECTIONS, map(bool, any_wrap)))
    for f in flags.values():
        f["one"] = f["x"] or f["y"] or f["compressive"]
        f["all"] = (f["x"] and f["y"]) or (f["compressive"] and f["dilative"])
    return flags
