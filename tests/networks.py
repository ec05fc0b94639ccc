"""Hand-built contact networks with known answers (lattices, rings, pairs)."""

import numpy as np

from analysis.io.arrays import network_frame  # noqa: F401
from analysis.rigidity.lattices import diluted_triangular  # noqa: F401


def triangular_lattice(nx=6, ny=6, radius=0.51):
    """Periodic triangular lattice of discs (ny even), compressed: 6 contacts each."""
    return diluted_triangular(nx, ny, 1.0, radius=radius)


def fcc_lattice(n=3, a=1.0, radius=None):
    """Periodic FCC crystal of n^3 cells, nearest neighbours overlapping: 12 contacts each."""
    radius = a / np.sqrt(8) * 1.01 if radius is None else radius
    cell = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.array([[i, j, k] for i in range(n) for j in range(n) for k in range(n)])
    pos = (grid[:, None, :] + cell[None]).reshape(-1, 3) * a
    return network_frame(pos, radius, [n * a] * 3)


def ring(n, radius=0.5, overlap=1e-3, box=50.0):
    """n equal discs on a regular n-gon, each touching its two neighbours (not wrapping)."""
    side = 2 * radius - overlap
    R = side / (2 * np.sin(np.pi / n))
    ang = 2 * np.pi * np.arange(n) / n
    pos = box / 2 + R * np.column_stack([np.cos(ang), np.sin(ang)])
    return network_frame(pos, radius, [box, box])


def zigzag_chain(n=8, theta=np.radians(20), radius=0.5, overlap=1e-3, ly=20.0):
    """n (even) discs in a zig-zag that wraps the box along x, contacts at +-theta from x.

    All contact points lie on one line parallel to x, so the chain's one self-stress is a
    uniform force along x at every contact: f_n = F cos(theta), |f_t| = F sin(theta);
    it is admissible iff mu >= tan(theta).  theta = 0: a straight chain, f_t = 0.
    """
    d = 2 * radius - overlap
    c, h = d * np.cos(theta), d * np.sin(theta)
    pos = np.column_stack([np.arange(n) * c + 0.1, ly / 2 + (np.arange(n) % 2) * h])
    return network_frame(pos, radius, [n * c, ly])


def pair(dim=2, overlap=0.01, box=10.0):
    x = np.full((2, dim), box / 2)
    x[1, 0] += 1.0 - overlap
    return network_frame(x, 0.5, [box] * dim)


def toggle_in_crystal(theta, nx=6, ny=6):
    """A force amplifier in a periodic triangular crystal: the disc P keeps only three of
    its contacts, with its left and right neighbours K1, K2 and its upper-left one U, and
    is moved up by tan(theta) lattice spacings, so that K1-P-K2 is a toggle bent by theta.
    At mu < tan(theta) P cannot hold K1 and K2 alone: U must push it down, by about
    2 (sin(theta) - mu) f for a toggle force f, which the crystal around then carries.
    The U-P contact can therefore be loaded only at a small ratio to the largest force
    (~3.5 theta at mu = theta / 2); theta < 0 bends the toggle away from U and nothing
    of P can carry force at mu < tan|theta|.  Returns (frame, index of U-P, indices of
    K1-P and K2-P)."""
    lat = triangular_lattice(nx, ny)
    pos = lat.position.copy()
    p = int(np.argmin(np.linalg.norm(pos - lat.box_lengths / 2, axis=1)))
    mine = np.flatnonzero((lat.contacts == p).any(axis=1))
    other = lat.contacts[mine].sum(axis=1) - p
    sign = np.where(lat.contacts[mine, 0] == p, 1.0, -1.0)
    angle = np.degrees(np.arctan2(sign * lat.branch[mine, 1], sign * lat.branch[mine, 0])) % 360
    k1, k2, u = (int(other[np.argmin(np.abs((angle - a + 180) % 360 - 180))]) for a in (180, 0, 120))
    pos[p, 1] += np.tan(theta)                       # lattice spacing 1
    keep = [tuple(c) for c in lat.contacts.tolist() if p not in c or set(c) - {p} <= {k1, k2, u}]
    frame = network_frame(pos, lat.radius, lat.box_lengths, lat.box_tilt, contacts=np.array(keep))
    index = {tuple(c): k for k, c in enumerate(frame.contacts.tolist())}
    return frame, index[tuple(sorted((p, u)))], [index[tuple(sorted((p, k)))] for k in (k1, k2)]
