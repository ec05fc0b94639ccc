"""Hand-built contact networks with known answers (lattices, rings, pairs)."""

import numpy as np

from analysis.geometry import minimum_image
from analysis.network import Frame


def frame_from_positions(position, radius, box_lengths, box_tilt=0.0, strain=0.0):
    """Every overlapping pair (all-pairs minimum image) becomes a contact."""
    position = np.asarray(position, float)
    radius = np.broadcast_to(np.asarray(radius, float), (len(position),)).copy()
    a, b = np.triu_indices(len(position), 1)
    d = minimum_image(position[b] - position[a], box_lengths, box_tilt)
    touching = np.linalg.norm(d, axis=1) < radius[a] + radius[b]
    return Frame(strain=strain, box_lengths=np.asarray(box_lengths, float), box_tilt=box_tilt,
                 position=position, radius=radius,
                 contacts=np.column_stack([a[touching], b[touching]]).astype(np.int64),
                 branch=d[touching], energy=0.0)


def triangular_lattice(nx=6, ny=6, spacing=1.0, radius=0.51):
    """Periodic triangular lattice of discs (ny even), compressed: 6 contacts each."""
    ly = ny * spacing * np.sqrt(3) / 2
    pos = [((i + 0.5 * (j % 2)) * spacing, j * spacing * np.sqrt(3) / 2)
           for j in range(ny) for i in range(nx)]
    return frame_from_positions(pos, radius, [nx * spacing, ly])


def fcc_lattice(n=3, a=1.0, radius=None):
    """Periodic FCC crystal of n^3 cells, nearest neighbours overlapping: 12 contacts each."""
    radius = a / np.sqrt(8) * 1.01 if radius is None else radius
    cell = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
    grid = np.array([[i, j, k] for i in range(n) for j in range(n) for k in range(n)])
    pos = (grid[:, None, :] + cell[None]).reshape(-1, 3) * a
    return frame_from_positions(pos, radius, [n * a] * 3)


def ring(n, radius=0.5, overlap=1e-3, box=50.0):
    """n equal discs on a regular n-gon, each touching its two neighbours (not wrapping)."""
    side = 2 * radius - overlap
    R = side / (2 * np.sin(np.pi / n))
    ang = 2 * np.pi * np.arange(n) / n
    pos = box / 2 + R * np.column_stack([np.cos(ang), np.sin(ang)])
    return frame_from_positions(pos, radius, [box, box])


def zigzag_chain(n=8, theta=np.radians(20), radius=0.5, overlap=1e-3, ly=20.0):
    """n (even) discs in a zig-zag that wraps the box along x, contacts at +-theta from x.

    All contact points lie on one line parallel to x, so the chain's one self-stress is a
    uniform force along x at every contact: f_n = F cos(theta), |f_t| = F sin(theta);
    it is admissible iff mu >= tan(theta).  theta = 0: a straight chain, f_t = 0.
    """
    d = 2 * radius - overlap
    c, h = d * np.cos(theta), d * np.sin(theta)
    pos = np.column_stack([np.arange(n) * c + 0.1, ly / 2 + (np.arange(n) % 2) * h])
    return frame_from_positions(pos, radius, [n * c, ly])


def pair(dim=2, overlap=0.01, box=10.0):
    x = np.full((2, dim), box / 2)
    x[1, 0] += 1.0 - overlap
    return frame_from_positions(x, 0.5, [box] * dim)


def diluted_triangular(nx, ny, keep=1.0, seed=0, radius=0.505):
    """Periodic triangular lattice (ny even) of nx * ny discs, each of its 3 N contacts
    kept with probability ``keep`` (vectorised: for 10^6 discs).  Z = 6 keep."""
    i, j = np.meshgrid(np.arange(nx), np.arange(ny), indexing="xy")
    i, j = i.ravel(), j.ravel()
    site = lambda a, b: (b % ny) * nx + (a % nx)          # noqa: E731
    odd = j % 2
    pos = np.column_stack([i + 0.5 * odd, j * np.sqrt(3) / 2])
    nbrs = [(site(i + 1, j), np.array([1.0, 0.0])),
            (site(i - 1 + odd, j + 1), np.array([-0.5, np.sqrt(3) / 2])),
            (site(i + odd, j + 1), np.array([0.5, np.sqrt(3) / 2]))]
    a = np.concatenate([site(i, j)] * 3)
    b = np.concatenate([n for n, _ in nbrs])
    branch = np.concatenate([np.broadcast_to(v, (len(i), 2)) for _, v in nbrs])
    kept = np.random.default_rng(seed).random(len(a)) < keep
    a, b, branch = a[kept], b[kept], branch[kept]
    flip = a > b                                           # the format wants i < j
    a[flip], b[flip] = b[flip], a[flip]
    branch[flip] *= -1
    return Frame(strain=0.0, box_lengths=np.array([nx, ny * np.sqrt(3) / 2]), box_tilt=0.0,
                 position=pos, radius=np.full(len(pos), radius),
                 contacts=np.column_stack([a, b]).astype(np.int64), branch=branch, energy=0.0)
