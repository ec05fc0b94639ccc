"""HDF5 storage of the result files: size, write and read time per filter, side by side.

    python benchmarks/storage.py results/claims/3d/N2000/phi0.610/seed1/network.h5 [--frames 200]

Copies the per-frame datasets of a file (network, force or rigidity: every dataset below
/frames, one chunk per dataset and frame) with each filter: none, gzip 1 / 4 with and
without the byte shuffle, lzf (h5py only). It times writing them and reading them back
(the same order as read_network: frame by frame), and prints bytes per frame and the
ratios to the uncompressed copy. gzip is HDF5's standard filter, which every HDF5 reader
(C, Fortran, h5py, MATLAB, Julia) decodes; lzf comes with h5py only.
"""

import argparse
import os
import tempfile
import time

import h5py
import numpy as np

FILTERS = {
    "none": {},
    "gzip1": {"compression": "gzip", "compression_opts": 1},
    "shuffle+gzip1": {"compression": "gzip", "compression_opts": 1, "shuffle": True},
    "shuffle+gzip4": {"compression": "gzip", "compression_opts": 4, "shuffle": True},
    "lzf": {"compression": "lzf"},
    "shuffle+lzf": {"compression": "lzf", "shuffle": True},
}


def load(path, n_frames):
    """[(frame name, {dataset: array}, attrs)] of the first n_frames frames."""
    out = []
    with h5py.File(path, "r") as h5:
        names = sorted(h5["frames"], key=int)[:n_frames]
        for name in names:
            g = h5["frames"][name]
            out.append((name, {k: g[k][()] for k in g if isinstance(g[k], h5py.Dataset)}, dict(g.attrs)))
    return out


def write(path, frames, opts):
    with h5py.File(path, "w") as h5:
        top = h5.create_group("frames")
        for name, data, attrs in frames:
            g = top.create_group(name)
            g.attrs.update(attrs)
            for k, v in data.items():
                g.create_dataset(k, data=v, **(opts if v.size > 1 else {}))


def read(path):
    total = 0
    with h5py.File(path, "r") as h5:
        for name in sorted(h5["frames"], key=int):
            g = h5["frames"][name]
            for k in g:
                total += g[k][()].nbytes
    return total


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("file")
    ap.add_argument("--frames", type=int, default=200, help="first K frames (default 200)")
    ap.add_argument("--repeat", type=int, default=3, help="best of R timings (default 3)")
    args = ap.parse_args(argv)
    frames = load(args.file, args.frames)
    print(f"{args.file}: {len(frames)} frames")
    print(f"{'filter':<16}{'kB/frame':>10}{'size ratio':>12}{'write s':>10}{'read s':>9}{'write x':>9}{'read x':>8}")
    base = None
    with tempfile.TemporaryDirectory() as d:
        for name, opts in FILTERS.items():
            path = os.path.join(d, f"{name}.h5")
            tw = min(_timed(write, path, frames, opts) for _ in range(args.repeat))
            tr = min(_timed(read, path) for _ in range(args.repeat))
            size = os.path.getsize(path) / len(frames) / 1e3
            base = base or (size, tw, tr)
            print(f"{name:<16}{size:>10.1f}{size / base[0]:>12.3f}{tw:>10.2f}{tr:>9.2f}"
                  f"{tw / base[1]:>9.2f}{tr / base[2]:>8.2f}")
    return 0


def _timed(fn, *a):
    t = time.perf_counter()
    fn(*a)
    return time.perf_counter() - t


if __name__ == "__main__":
    raise SystemExit(main())
