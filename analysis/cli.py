"""Command line: python -m analysis COMMAND ...

Every command checks its options and inputs before any work, exits 2 with a one-line
reason on bad input (naming the option or the file and field), never writes over one of
its inputs, and writes its output under a temporary name that is renamed on success.
This module only parses, calls the package and reports: each command is one call.
"""

import argparse
import os
import signal
import sys
import threading

from analysis.forces import methods as force_methods
from analysis.forces.ensemble import MAX_SOLUTIONS
from analysis.io import checks
from analysis.io.checks import OptionError
from analysis.io.network import NetworkFormatError
from analysis.observables.contacts import Z_CONVENTIONS


def _progress(args):
    """A wrapper of a frame loop: a progress bar on stderr (frames done, rate, time left)
    when stderr is a terminal and --quiet is not given; nothing otherwise (a log, a pipe
    and Snakemake's jobs see nothing extra)."""
    if getattr(args, "quiet", False) or not sys.stderr.isatty():
        return lambda frames, total: frames
    from tqdm import tqdm
    return lambda frames, total: tqdm(frames, total=total, unit="frame", file=sys.stderr, leave=False,
                                      dynamic_ncols=True, desc=args.command)


def _say(args):
    """A per-frame line on stdout: above the bar where one is shown, none with --quiet."""
    if getattr(args, "quiet", False):
        return lambda line: None
    from tqdm import tqdm
    return (lambda line: tqdm.write(line, file=sys.stdout)) if sys.stderr.isatty() else print


def cmd_import_lammps(args):
    from analysis.io.lammps_dump import import_lammps_files

    dim, attrs, n = import_lammps_files(args.atoms, args.contacts, args.output, args.steps, args.dim,
                                        args.overlap_min, args.gap, checks.meta(args.meta), _progress(args))
    print(f"{args.output}: dim {dim}, N {attrs['N']}, {n} frames")


def cmd_import(args):
    from analysis.io.foreign import import_file

    net = import_file(args.file, args.output, args.frames, checks.meta(args.meta), args.radius, args.box,
                      args.box_tilt, lambda frames: _progress(args)(frames, len(frames)), fmt=args.format,
                      dim=args.dim, gap=args.gap, strain_step=args.strain_step, atom_style=args.atom_style,
                      radius_column=args.radius_column)
    print(f"{args.output}: dim {net.dim}, N {net.frames[0].n_particles}, {len(net.frames)} frames "
          f"from {net.attrs['source']} {args.file}")


def cmd_export(args):
    from analysis.observables.network_export import export_network

    kinds, n = export_network(args.network, args.output, args.format, frames=args.frames, solution=args.solution,
                              forces=args.forces, backbone=args.backbone, rigidity=args.rigidity)
    print(f"{args.output}: {n} frames, {args.format} ({', '.join(kinds) or 'the network only'})")


def cmd_info(args):
    from analysis.observables.file_summary import summary

    print("\n".join(summary(args.file)))


def cmd_plot(args):
    from analysis.figures.quicklook import plot_file

    out, k, frame, look = plot_file(args.file, args.frame, args.network, args.solution, args.output)
    print(f"{out}: frame {k} (strain {frame.strain:.4g}), {look.n_particles} particles, "
          f"{look.n_segments} contacts drawn")


def cmd_series(args):
    from analysis.observables.strain_series import series_file

    z = series_file(args.network, args.output, _progress(args))["z"]
    print(f"{args.output}: {len(z)} frames, Z (rattlers removed) {z.min():.4g} .. {z.max():.4g}")


def cmd_contact_scan(args):
    from analysis.observables.contact_scan import SCAN_GAPS, column_name, scan_file

    gaps = args.gaps or list(SCAN_GAPS)
    scan = scan_file(args.network, args.output, gaps)
    lo, hi = scan[column_name(gaps[0])], scan[column_name(gaps[-1])]
    print(f"{args.output}: {len(lo)} frames, {len(gaps)} gaps; last frame Z_all "
          f"{lo[-1]:.4g} (h = {gaps[0]:g}) .. {hi[-1]:.4g} (h = {gaps[-1]:g})")


def cmd_claims_compare(args):
    from analysis.observables.claims_compare import compare_files

    result = compare_files(args.before, args.after, args.output, args.labels)
    print(f"{args.output}: {len(result.claims)} distinct claims; differs -> agrees "
          f"{result.count('differs', 'agrees')}, agrees -> differs {result.count('agrees', 'differs')}; "
          f"{'adopt' if result.adopt else 'keep'} by the pre-registered rule")


def cmd_forces(args):
    from analysis.forces.network_forces import NetworkForces

    run = NetworkForces(args.network, args.frames, args.strain_min, mu=args.mu, method=args.method,
                        solutions=args.solutions, seed=args.seed, coulomb=args.coulomb, guess=args.guess,
                        tol=args.tol, null_space_dim=args.null_space_dim,
                        progress=_progress(args), report=_say(args)).run(args.output)
    print(f"{args.output}: {run.n_written} frames, mu = {args.mu:g}, method {args.method}"
          + (f"; {run.n_failed} frame(s) NOT solved: see their status" if run.n_failed else ""))
    if run.n_unsolved and args.strict:
        print(f"{args.output}: --strict: {run.n_unsolved} frame(s) not solved", file=sys.stderr)
        raise SystemExit(1)


def cmd_jamming(args):
    from analysis.observables.network_jamming import NetworkJamming

    run = NetworkJamming(args.network, args.forces, tol=args.tol, progress=_progress(args),
                         report=_say(args)).run(args.output)
    b = run.bracket
    print(f"{args.output}: " + (f"{run.n_solved} frame(s) solved between frames {b.lo_frame} and {b.hi_frame} "
                                f"(threshold <f_c> {b.threshold:.4g})" if b else "no jump to bisect"))


def cmd_rigidity(args):
    from analysis.rigidity.network_rigidity import NetworkRigidity

    run = NetworkRigidity(args.network, args.frames, forces=args.forces, mu=args.mu,
                          progress=_progress(args), report=_say(args)).run(args.output)
    print(f"{args.output}: {run.n_written} frames (compiled code loaded in {run.load_compiled_s:.2f} s)")


def cmd_backbone(args):
    from analysis.observables.network_backbone import NetworkBackbone

    run = NetworkBackbone(args.network, args.frames, mu=args.mu, coulomb=args.coulomb,
                          progress=_progress(args), report=_say(args)).run(args.output)
    print(f"{args.output}: {run.n_written} frames, mu = {args.mu:g}"
          + (f"; {run.n_failed} frame(s) numerical-failure" if run.n_failed else ""))
    if run.n_failed and args.strict:
        raise SystemExit(1)


def cmd_percolation(args):
    from analysis.observables.network_percolation import percolation_tables

    st, n_runs = percolation_tables(args.rigidity, args.series, args.output_dir, args.z_column)
    t = st.thresholds
    changed = st.periodic_changes.get("percolates_rigid_all", 0.0)
    print(f"{args.output_dir}: wrapping correction changes 'rigid, all' in {100 * changed:.1f} % of frames")
    print(f"{args.output_dir}: {n_runs} configurations; P = 1/2 at Z = "
          f"{t['percolates_rigid_all']['z']:.4g} (rigid, all), {t['percolates_stressed_all']['z']:.4g} (stressed, all)")


class _Parser(argparse.ArgumentParser):
    """argparse, with an error as one line (the usage is one --help away), and no
    abbreviated options: ``--sol 2`` must not be taken for ``--solutions 2``."""

    def error(self, message):
        self.exit(2, f"error: {self.prog}: {message} (see {self.prog} --help)\n")


def _option(check):
    """An argparse type from a check of analysis.io.checks: its message names the value
    and what was expected; argparse adds the option's name."""
    def parse(text):
        try:
            return check(text, "value")
        except OptionError as err:
            raise argparse.ArgumentTypeError(f"{text!r}: expected {err.expected}") from None
    parse.__name__ = check.__name__
    return parse


def _command(sub, func, help, quiet=False, meta=False):
    """The subcommand named after ``func`` (cmd_import_lammps: import-lammps)."""
    s = sub.add_parser(func.__name__[4:].replace("_", "-"), help=help, allow_abbrev=False)
    s.set_defaults(func=func)
    if meta:
        s.add_argument("--meta", action="append", metavar="KEY=VALUE",
                       help="metadata stored as root attributes (repeatable)")
    if quiet:
        s.add_argument("--quiet", action="store_true", help="no progress bar and no per-frame lines")
    return s


FRAMES = "all | last | every:K | K,K,... (network frame indices)"
COULOMB = {"choices": ("exact", "linear"), "default": "exact",
           "help": "3D Coulomb condition: exact second-order cone or the paper's linearisation"}
SOLUTION = {"type": _option(lambda v, name: checks.count(v, name, minimum=0)), "default": 0}


def build_parser():
    p = _Parser(prog="python -m analysis", description=__doc__.splitlines()[0], allow_abbrev=False)
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    s = _command(sub, cmd_import_lammps, "LAMMPS AQS dumps -> contact-network HDF5", quiet=True, meta=True)
    s.add_argument("atoms", help="multi-frame dump custom: id type radius x y z")
    s.add_argument("contacts", help="multi-frame dump local: patom1 patom2 dist dx dy dz")
    s.add_argument("-o", "--output", required=True, help="network file to write (.h5)")
    s.add_argument("--steps", help="per-step table (default: steps.txt beside ATOMS)")
    s.add_argument("--dim", type=int, choices=(2, 3), help="default: 2 if every z is 0")
    s.add_argument("--overlap-min", type=_option(checks.gap),
                   help="overlap rule: contact when overlap > OVERLAP_MIN * (r_i + r_j) (default 0)")
    s.add_argument("--gap", type=_option(checks.gap), metavar="H_C",
                   help="gap rule instead: contact when |r_ij| < (r_i + r_j)(1 + H_C), "
                        "found from the positions over Lees-Edwards images")

    s = _command(sub, cmd_import, "configurations of other codes (GSD, LAMMPS data / dump, XYZ, ...) "
                                  "-> contact-network HDF5 (gap rule)", quiet=True, meta=True)
    s.add_argument("file", help="a file MDAnalysis reads (GSD via the gsd package)")
    s.add_argument("-o", "--output", required=True, help="network file to write (.h5)")
    s.add_argument("--format", help="MDAnalysis format (GSD, DATA, LAMMPSDUMP, XYZ, ...; default: "
                                    "from the extension)")
    s.add_argument("--frames", default="all", help="all (default), last, or K,K,... (-1: the last)")
    s.add_argument("--dim", type=int, choices=(2, 3),
                   help="default: the GSD file's; else 2 if every z is equal")
    s.add_argument("--radius", help="R for every particle, or TYPE:R,TYPE:R,... (default: the "
                                    "file's radii, e.g. GSD diameter / 2)")
    s.add_argument("--radius-column", help="LAMMPS dump files: the column with the radius (a column "
                                           "named diameter is halved; default radius or diameter)")
    s.add_argument("--gap", type=_option(checks.gap), default=1e-5, metavar="H_C",
                   help="contact when |r_ij| < (r_i + r_j)(1 + H_C) (default 1e-5, the workflow's)")
    s.add_argument("--strain-step", type=_option(checks.finite),
                   help="strain between frames, > 0 (default: each cell's shear tilt / height)")
    s.add_argument("--box", metavar="LX,LY[,LZ]",
                   help="the periodic box of a file without one (plain XYZ): two lengths (2D) or three (3D)")
    s.add_argument("--box-tilt", type=_option(checks.finite), default=0.0, metavar="T",
                   help="with --box: its shear tilt (xy in 2D, xz in 3D; default 0)")
    s.add_argument("--atom-style", help="LAMMPS data files: the atom_style columns, e.g. "
                                        "'id type x y z' (MDAnalysis's default is 'full')")

    s = _command(sub, cmd_export, "a network and its forces, backbone, rigidity -> OVITO (GSD) or "
                                  "ParaView (VTK .vtu + .pvd)")
    s.add_argument("network")
    s.add_argument("--forces", help="force file of this network (per contact f_n, |f_t|, |F_c|, load_bearing)")
    s.add_argument("--backbone", help="backbone file of this network (per contact and particle: backbone)")
    s.add_argument("--rigidity", help="rigidity file of this network (2D; per disc: rigidity class, cluster)")
    s.add_argument("--frames", default="all",
                   help="all (the frames every given file has), last, every:K or K,K,... (default all)")
    s.add_argument("--solution", **SOLUTION, help="which stored solution of the force file (default 0)")
    s.add_argument("--format", required=True, choices=("ovito", "vtk"),
                   help="ovito: one GSD file (bond properties under log/bonds/); vtk: a directory of "
                        ".vtu files with particles.pvd and contacts.pvd")
    s.add_argument("-o", "--output", required=True, help="the .gsd file (ovito) or a directory (vtk)")

    s = _command(sub, cmd_info, "validate any file the package writes (network, forces, rigidity, "
                                "backbone, CSV tables) and summarise it")
    s.add_argument("file")

    s = _command(sub, cmd_plot, "one frame of a network, force or rigidity file as a picture -> PNG")
    s.add_argument("file", help="a network, force or rigidity file")
    s.add_argument("--frame", default="last", help="the file's frame: K (-1: the last; default last)")
    s.add_argument("--network", help="the network of a force or rigidity file (default: the one it records)")
    s.add_argument("--solution", **SOLUTION, help="which stored solution of a force file (default 0)")
    s.add_argument("-o", "--output", help="the picture (.png; default FILE-STEM_frameK.png here)")

    s = _command(sub, cmd_series, "Z (rattlers removed) and stress per frame -> CSV", quiet=True)
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True)
    s = _command(sub, cmd_contact_scan, "Z_all per frame at each contact gap h, from the stored positions -> CSV")
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--gaps", type=_option(checks.gaps), default=None, metavar="H,H,...",
                   help="relative gaps h (contact when |r_ij| < (R_i + R_j)(1 + h)); default the "
                        "grid SCAN_GAPS: 0 and 1, 2, 3, 5 x 10^k, k = -6..-3, and 1e-2")
    s = _command(sub, cmd_claims_compare, "two claims tables side by side, per row and per distinct claim "
                                          "-> Markdown")
    s.add_argument("before", help="claims.md of the reference run")
    s.add_argument("after", help="claims.md of the other run")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--labels", nargs=2, default=("before", "after"), metavar=("A", "B"),
                   help="the two tables' names in the output (e.g. 'h_c = 1e-5' 'h_c = 1.4e-4')")

    s = _command(sub, cmd_forces, "force and torque balance solutions (BCM) -> HDF5", quiet=True)
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True, help="force file to write (.h5)")
    s.add_argument("--mu", type=_option(checks.friction), default=float("inf"),
                   help="friction coefficient > 0; inf (default) imposes f_n >= 0 only")
    s.add_argument("--method", choices=force_methods.names(), default="dual",
                   help="; ".join(f"{m}: {force_methods.method_class(m).summary}" for m in force_methods.names()))
    s.add_argument("--coulomb", **COULOMB)
    s.add_argument("--solutions", type=_option(lambda v, name: checks.count(v, name, maximum=MAX_SOLUTIONS)),
                   default=1, help=f"independent solutions per frame (1..{MAX_SOLUTIONS})")
    s.add_argument("--seed", type=_option(checks.seed), default=1, help="seed (>= 0) of the random initial guesses")
    s.add_argument("--frames", default="all", help=FRAMES)
    s.add_argument("--strain-min", type=_option(checks.finite), metavar="GAMMA",
                   help="keep only the selected frames with strain >= GAMMA (steady state)")
    s.add_argument("--guess", choices=("random", "network"), default="random",
                   help="network: first guess from the frame's force_normal/force_tangential")
    s.add_argument("--tol", type=_option(checks.tolerance), default=1e-10,
                   help="solver tolerance in (0, 1) (Clarabel: methods cone and cvxpy)")
    s.add_argument("--null-space-dim", action="store_true",
                   help="also compute D_ns by a dense SVD (always done by --method nullspace)")
    s.add_argument("--strict", action="store_true",
                   help="exit 1 if a frame's status is not solved (unjammed, infeasible or numerical-failure)")

    s = _command(sub, cmd_jamming, "the BCM jamming strain to one AQS step: bisection between a force "
                 "file's frames -> HDF5 (a force file of the frames solved)", quiet=True)
    s.add_argument("network")
    s.add_argument("--forces", required=True,
                   help="force file of the network on a grid of frames (its solver options are used)")
    s.add_argument("-o", "--output", required=True, help="force file of the bisection's frames to write (.h5)")
    s.add_argument("--tol", type=_option(checks.tolerance),
                   help="the solver tolerance of --forces where the file does not record it (if it does, "
                        "it must be that one)")

    s = _command(sub, cmd_rigidity, "2D (3,3) pebble game: rigid clusters, percolation -> HDF5", quiet=True)
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True, help="rigidity file to write (.h5)")
    s.add_argument("--frames", default="all", help=FRAMES)
    s.add_argument("--forces", help="force file: contacts at the Coulomb limit count as one bond")
    s.add_argument("--mu", type=_option(checks.friction),
                   help="friction coefficient of --forces (default: the one recorded in it; if given, "
                        "it must be that one)")

    s = _command(sub, cmd_backbone, "load-bearing backbone: contacts that can carry force -> HDF5", quiet=True)
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True, help="backbone file to write (.h5)")
    s.add_argument("--mu", type=_option(checks.friction), default=float("inf"),
                   help="friction coefficient > 0 (default inf)")
    s.add_argument("--coulomb", **COULOMB)
    s.add_argument("--frames", default="all", help=FRAMES)
    s.add_argument("--strict", action="store_true", help="exit 1 if a frame is a numerical-failure")

    s = _command(sub, cmd_percolation, "percolation probabilities over configurations -> CSV")
    s.add_argument("rigidity", nargs="+", help="rigidity files, one per configuration")
    s.add_argument("--series", nargs="+", required=True, help="series.csv of the same runs, same order")
    s.add_argument("-o", "--output-dir", required=True)
    s.add_argument("--z-column", default="z_all", choices=tuple(Z_CONVENTIONS),
                   help="which Z of series.csv (default z_all = 2C/N: the (D+1)-core Z removes "
                        "discs with 2 contacts, which rigid triangles are made of)")
    return p


def _values_after_options(parser):
    """The long options (of every command) that take a value."""
    out = set()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            out = out.union(*map(_values_after_options, action.choices.values()))
        elif action.nargs != 0:
            out |= {o for o in action.option_strings if o.startswith("--")}
    return out


def _is_number(text):
    try:
        return float(text) is not None
    except ValueError:
        return False


def _join_negative_values(argv, takes_value):
    """``--mu -inf`` -> ``--mu=-inf``: argparse reads a value that starts with '-' and is
    not a plain negative number (-inf, -nan, -1e-5) as an option, and says 'expected one
    argument'; joined, the option's own check names what is wrong with it."""
    out = []
    for arg in argv:
        if out and out[-1] in takes_value and arg.startswith("-") and _is_number(arg):
            out[-1] = f"{out[-1]}={arg}"
        else:
            out.append(arg)
    return out


def _terminated(signum, frame):
    raise KeyboardInterrupt          # unwinds through atomic_path: its temporary is removed


def main(argv=None):
    if threading.current_thread() is not threading.main_thread():
        return _main(argv)
    previous = signal.signal(signal.SIGTERM, _terminated)
    try:
        return _main(argv)
    finally:
        signal.signal(signal.SIGTERM, previous)


def _main(argv):
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(_join_negative_values(argv, _values_after_options(parser)))
    try:
        args.func(args)
    except BrokenPipeError:          # stdout closed early (| head)
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        if getattr(args, "output", None) or getattr(args, "output_dir", None):
            print("error: standard output closed before the command finished: no output written",
                  file=sys.stderr)
            return 2
        return 0
    except (OptionError, NetworkFormatError, OSError) as err:
        print(f"error: {_one_line(err)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("error: interrupted (no output written)", file=sys.stderr)
        return 130
    except Exception as err:      # a case no check foresaw: still one line, and no output
        if os.environ.get("SHEARJAM_DEBUG"):
            raise
        print(f"error: unexpected {type(err).__name__}: {_one_line(err)} (no output written; "
              f"SHEARJAM_DEBUG=1 shows the traceback; please report it)", file=sys.stderr)
        return 2
    return 0


def _one_line(err):
    return " ".join(str(err).split())
