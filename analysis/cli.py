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


def _parse_frames(text, n_frames, where):
    """'all' | 'last' | 'every:K' (0, K, 2K, ... and the last) | 'K,K,...' (negative K
    counts from the end) -> sorted indices."""
    if text in ("all", None):
        return list(range(n_frames))
    if text == "last":
        return [n_frames - 1]
    if text.startswith("every:"):
        try:
            step = int(text[6:])
        except ValueError:
            step = 0
        if step < 1:
            raise NetworkFormatError(f"--frames {text!r}: expected every:K with K >= 1")
        return sorted(set(range(0, n_frames, step)) | {n_frames - 1})
    try:
        picked = [int(t) for t in text.split(",")]
    except ValueError:
        raise NetworkFormatError(f"--frames {text!r}: expected all, last or K,K,...") from None
    out = []
    for k in picked:
        kk = k + n_frames if k < 0 else k
        if not 0 <= kk < n_frames:
            raise NetworkFormatError(f"{where}: frame {k} requested; the file has frames 0..{n_frames - 1}")
        out.append(kk)
    return sorted(set(out))


def cmd_forces(args):
    from analysis.equilibrium import ForceInputError
    from analysis.force_ensemble import frame_forces
    from analysis.forces_io import write_forces
    from analysis.network import read_network

    if args.solutions < 1:
        raise NetworkFormatError(f"--solutions {args.solutions}: expected >= 1")
    if not args.mu > 0:
        raise NetworkFormatError(f"--mu {args.mu}: expected a positive number or inf")
    full = read_network(args.network)
    indices = _parse_frames(args.frames, len(full.frames), args.network)
    net = type(full)(dim=full.dim, frames=[full.frames[k] for k in indices], attrs=full.attrs)
    results, failed = [], 0
    for index, frame in zip(indices, net.frames):
        where = f"{args.network}: /frames/{index}"
        try:
            ff = frame_forces(frame, mu=args.mu, method=args.method, solutions=args.solutions,
                              seed=[args.seed, index], coulomb=args.coulomb, guess=args.guess,
                              tol=args.tol, with_null_space_dim=args.null_space_dim, where=where)
        except (ForceInputError, ValueError) as err:   # bad frame or bad --guess: named
            raise NetworkFormatError(str(err)) from None
        failed += ff.status not in ("solved", "unjammed")
        per = ff.per_solution
        fc = per["mean_force"].mean() if per["mean_force"].size else float("nan")
        rel = per["rel_residual"].max() if per["rel_residual"].size else float("nan")
        print(f"  frame {index:>4} strain {frame.strain:<9.5g} {ff.status:<17} "
              f"<f_c> {fc:<10.4g} max rel residual {rel:.2e}  ({ff.message})")
        results.append((index, frame.strain, frame.contacts, ff))
    attrs = {"network": str(args.network), "mu": args.mu, "method": args.method,
             "coulomb": args.coulomb, "solutions": args.solutions, "seed": args.seed,
             "guess": args.guess}
    write_forces(args.output, net.dim, results, attrs)
    print(f"{args.output}: {len(results)} frames, mu = {args.mu:g}, method {args.method}"
          + (f"; {failed} frame(s) NOT solved: see their status" if failed else ""))
    if failed and args.strict:
        raise SystemExit(1)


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
    s = sub.add_parser("forces", help="force and torque balance solutions (BCM) -> HDF5")
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True, help="force file to write (.h5)")
    s.add_argument("--mu", type=float, default=float("inf"),
                   help="friction coefficient; inf (default) imposes f_n >= 0 only")
    s.add_argument("--method", choices=("cone", "nullspace", "direct"), default="cone")
    s.add_argument("--coulomb", choices=("exact", "linear"), default="exact",
                   help="3D Coulomb condition: exact second-order cone or the paper's linearisation")
    s.add_argument("--solutions", type=int, default=1, help="independent solutions per frame")
    s.add_argument("--seed", type=int, default=1, help="seed of the random initial guesses")
    s.add_argument("--frames", default="all", help="all | last | every:K | K,K,... (network frame indices)")
    s.add_argument("--guess", choices=("random", "network"), default="random",
                   help="network: first guess from the frame's force_normal/force_tangential")
    s.add_argument("--tol", type=float, default=1e-10, help="Clarabel tolerance (method cone)")
    s.add_argument("--null-space-dim", action="store_true",
                   help="also compute D_ns by a dense SVD (always done by --method nullspace)")
    s.add_argument("--strict", action="store_true", help="exit 1 if a frame is not solved")
    s.set_defaults(func=cmd_forces)
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        args.func(args)
    except (NetworkFormatError, FileNotFoundError, OSError) as err:
        print(f"error: {err}", file=sys.stderr)
        return 2
    return 0
