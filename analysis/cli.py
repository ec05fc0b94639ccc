"""Command line: python -m analysis COMMAND ...

Every command validates its input, exits non-zero with a one-line reason on bad
input, and writes its output under a temporary name that is renamed on success.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

from analysis.network import NetworkFormatError


def _parse_value(text):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


def _meta(items):
    out = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise NetworkFormatError(f"--meta {item!r}: expected KEY=VALUE")
        out[key] = _parse_value(value)
    return out


def cmd_import_lammps(args):
    from analysis.lammps_dump import import_lammps, read_dump
    from analysis.network import write_network

    steps = Path(args.steps) if args.steps else Path(args.atoms).with_name("steps.txt")
    dim = args.dim
    if dim is None:  # a 2D run (fix enforce2d) has z = 0 for every atom in every frame
        first = read_dump(args.atoms)[0]
        z = first["data"][:, first["columns"].index("z")] if "z" in first["columns"] else None
        dim = 2 if z is not None and not np.any(z) else 3
    net = import_lammps(args.atoms, args.contacts, steps, dim, overlap_min=args.overlap_min,
                        attrs=_meta(args.meta))
    write_network(args.output, net)
    print(f"{args.output}: dim {dim}, N {net.frames[0].n_particles}, {len(net.frames)} frames")


def cmd_info(args):
    from analysis.contacts import contact_number
    from analysis.network import read_network

    net = read_network(args.file)
    print(f"{args.file}: shearjam-network v{net.attrs.get('version')}, dim {net.dim}, "
          f"{len(net.frames)} frames, N {net.frames[0].n_particles}")
    meta = {k: v for k, v in net.attrs.items() if k not in ("format", "version", "dim")}
    if meta:
        print("  " + ", ".join(f"{k}={v}" for k, v in sorted(meta.items())))
    print(f"  {'frame':>5} {'strain':>10} {'contacts':>9} {'Z':>8} {'rattlers':>8}")
    for k, f in enumerate(net.frames):
        zc = contact_number(f.n_particles, f.contacts, net.dim)
        print(f"  {k:>5} {f.strain:>10.5g} {f.n_contacts:>9} {zc.z:>8.4f} {zc.n_rattlers:>8}")


def cmd_series(args):
    from analysis.network import read_network
    from analysis.strain_series import strain_series

    series = strain_series(read_network(args.network))
    series.write_csv(args.output)
    z = series["z"]
    print(f"{args.output}: {len(z)} frames, Z (rattlers removed) {z.min():.4g} .. {z.max():.4g}")


def build_parser():
    p = argparse.ArgumentParser(prog="python -m analysis", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True)

    s = sub.add_parser("import-lammps", help="LAMMPS AQS dumps -> contact-network HDF5")
    s.add_argument("atoms", help="multi-frame dump custom: id type radius x y z")
    s.add_argument("contacts", help="multi-frame dump local: patom1 patom2 dist dx dy dz")
    s.add_argument("-o", "--output", required=True, help="network file to write (.h5)")
    s.add_argument("--steps", help="per-step table (default: steps.txt beside ATOMS)")
    s.add_argument("--dim", type=int, choices=(2, 3), help="default: 2 if every z is 0")
    s.add_argument("--overlap-min", type=float, default=0.0,
                   help="contact when overlap > OVERLAP_MIN * (r_i + r_j) (default 0)")
    s.add_argument("--meta", action="append", metavar="KEY=VALUE",
                   help="metadata stored as root attributes (repeatable)")
    s.set_defaults(func=cmd_import_lammps)

    s = sub.add_parser("info", help="validate a file and summarise what it holds")
    s.add_argument("file")
    s.set_defaults(func=cmd_info)

    s = sub.add_parser("series", help="Z (rattlers removed) and stress per frame -> CSV")
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True)
    s.set_defaults(func=cmd_series)
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        args.func(args)
    except (NetworkFormatError, FileNotFoundError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0
