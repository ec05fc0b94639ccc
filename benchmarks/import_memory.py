"""Peak memory and time of the network import (`python -m analysis import-lammps`)
against the number of frames, at the N of an existing network file:

    python benchmarks/import_memory.py results/finite_size@gamma_max=0.5/2d/N100000/phi0.820/seed1/network.h5 --frames 10 40 160

For each count k it writes LAMMPS dumps of the file's first k frames in the AQS
templates' format (atoms.dump: id type radius x y z at 17 digits; contacts.dump with no
pairs, since the gap rule finds contacts from the positions; steps.txt), imports them
with the file's contact gap under /usr/bin/time, and prints the wall time, the peak
resident memory and what each frame adds.  The importer streams the dumps into the file,
so the peak should not grow with k; before it did (8.6 GB for 501 frames of 10^5 discs).
"""

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import h5py
import numpy as np

STEPS_HEADER = "# k timestep strain tilt energy pxx pyy pzz pxy pxz pyz fnorm iterations fire_retry\n"


def write_dumps(network, k, folder):
    """atoms.dump, contacts.dump and steps.txt of the first k frames; returns the gap."""
    with h5py.File(network, "r") as h5:
        dim = int(h5.attrs["dim"])
        gap = float(h5.attrs["contact_gap"])
        names = sorted(h5["frames"], key=int)[:k]
        with open(folder / "atoms.dump", "w") as atoms, open(folder / "contacts.dump", "w") as pairs, \
                open(folder / "steps.txt", "w") as steps:
            steps.write(STEPS_HEADER)
            for row, name in enumerate(names):
                g = h5["frames"][name]
                x = g["position"][()]
                r = g["radius"][()]
                L = [float(v) for v in g.attrs["box_lengths"]]
                tilt = float(g.attrs["box_tilt"])
                ts = row + 1
                n = x.shape[0]
                lz = L[2] if dim == 3 else 1.0
                xy, xz = (tilt, 0.0) if dim == 2 else (0.0, tilt)
                lo, hi = min(0.0, xy, xz, xy + xz), max(0.0, xy, xz, xy + xz)
                box = (f"{lo!r} {L[0] + hi!r} {xy!r}\n0 {L[1]!r} {xz!r}\n"
                       f"{0.0 if dim == 3 else -0.5!r} {lz if dim == 3 else 0.5!r} 0\n")
                atoms.write(f"ITEM: TIMESTEP\n{ts}\nITEM: NUMBER OF ATOMS\n{n}\n"
                            f"ITEM: BOX BOUNDS xy xz yz pp pp pp\n{box}ITEM: ATOMS id type radius x y z\n")
                xyz = np.zeros((n, 3))
                xyz[:, :dim] = x
                table = np.column_stack([np.arange(1, n + 1), np.ones(n), r, xyz])
                np.savetxt(atoms, table, fmt=["%d", "%d", "%.17g", "%.17g", "%.17g", "%.17g"])
                pairs.write(f"ITEM: TIMESTEP\n{ts}\nITEM: NUMBER OF ENTRIES\n0\n"
                            f"ITEM: BOX BOUNDS xy xz yz pp pp pp\n{box}"
                            f"ITEM: ENTRIES c_pair[1] c_pair[2] c_dist c_dx c_dy c_dz\n")
                p = g.attrs["pressure_tensor"]
                full = np.zeros((3, 3))
                full[:dim, :dim] = p
                values = [float(g.attrs["strain"]), tilt, float(g.attrs["energy"]), *full[[0, 1, 2, 0, 0, 1],
                                                                                     [0, 1, 2, 1, 2, 2]]]
                steps.write(f"{row} {ts} " + " ".join(repr(float(v)) for v in values) + " 0 0 0\n")
    return dim, gap


def _check_same_contacts(original, imported, k):
    """The dumps are the file's frames: the import finds the same contacts (first, last)."""
    with h5py.File(original, "r") as a, h5py.File(imported, "r") as b:
        names = sorted(a["frames"], key=int)[:k]
        for row in (0, k - 1):
            if not np.array_equal(a["frames"][names[row]]["contacts"][()], b["frames"][str(row)]["contacts"][()]):
                raise SystemExit(f"import_memory: frame {row}: the import of the written dumps finds other "
                                 f"contacts than {original}: the dumps are wrong")


def measure(network, counts):
    rows = []
    for k in counts:
        with tempfile.TemporaryDirectory() as tmp:
            folder = Path(tmp)
            dim, gap = write_dumps(network, k, folder)
            size = sum(p.stat().st_size for p in folder.iterdir())
            r = subprocess.run(["/usr/bin/time", "-f", "%e %M", sys.executable, "-m", "analysis", "import-lammps",
                                folder / "atoms.dump", folder / "contacts.dump", "--dim", str(dim), "--gap", str(gap),
                                "-o", folder / "net.h5"], capture_output=True, text=True)
            if r.returncode != 0:
                raise SystemExit(f"import_memory: the import of {k} frames failed:\n{r.stderr[-2000:]}")
            wall, kb = r.stderr.strip().splitlines()[-1].split()
            _check_same_contacts(network, folder / "net.h5", k)
            rows.append((k, size / 1e6, float(wall), float(kb) / 1e3))
            print(f"{k:5d} frames  dumps {size / 1e6:8.0f} MB  import {float(wall):7.1f} s  "
                  f"peak {float(kb) / 1e3:8.0f} MB", flush=True)
    if len(rows) >= 2:
        (k0, _, t0, m0), (k1, _, t1, m1) = rows[0], rows[-1]
        print(f"per frame between {k0} and {k1} frames: {(t1 - t0) / (k1 - k0):.2f} s, "
              f"{(m1 - m0) / (k1 - k0):+.2f} MB of peak memory")
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("network", type=Path, help="a network file written by the import (its N and frames)")
    ap.add_argument("--frames", type=int, nargs="+", default=[10, 40], help="frame counts to import")
    a = ap.parse_args(argv)
    if not a.network.is_file():
        print(f"import_memory: {a.network}: no such file", file=sys.stderr)
        return 2
    measure(a.network, a.frames)
    return 0


if __name__ == "__main__":
    sys.exit(main())
