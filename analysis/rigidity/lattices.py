"""Lattice networks with known rigidity: answers for tests and benchmarks."""

import numpy as np

from analysis.io.network import Frame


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
