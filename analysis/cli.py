"""Command line: python -m analysis COMMAND ...

Every command checks its options and inputs before any work, exits 2 with a one-line
reason on bad input (naming the option or the file and field), never writes over one of
its inputs, and writes its output under a temporary name that is renamed on success.
"""

import argparse
import os
import signal
import sys
import threading
from pathlib import Path

import numpy as np

from analysis.forces import methods as force_methods
from analysis.forces.ensemble import MAX_SOLUTIONS
from analysis.io import checks
from analysis.io.checks import OptionError
from analysis.io.network import NetworkFormatError
from analysis.observables.contacts import Z_CONVENTIONS


def _parse_value(text):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


# root attributes the importer itself records: --meta may not set them
RESERVED_META = ("format", "version", "dim", "contact_rule", "contact_gap", "contact_overlap_min", "N")


def _meta(items):
    out = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise OptionError("--meta", item, "KEY=VALUE")
        if key in RESERVED_META:
            raise OptionError("--meta", item, f"a KEY other than {', '.join(RESERVED_META)} "
                              f"(recorded by the importer itself)")
        out[key] = _parse_value(value)
    return out


def check_inputs(*paths):
    """Each input is a regular file (a FIFO would block the read): one line naming it otherwise."""
    from analysis.io.paths import input_file

    for path in paths:
        if path is not None:
            input_file(path)


def check_outputs(outputs, inputs):
    """No output is (or resolves to, through links or '..') one of the inputs, and none is
    a directory: refused before any work, so a user's file is never written over."""
    from analysis.io.atomic import check_writable

    for out in outputs:
        check_writable(out)
        for src in inputs:
            if src is None:
                continue
            same = Path(out).resolve() == Path(src).resolve()
            try:
                same = same or (os.path.exists(out) and os.path.samefile(out, src))
            except OSError:
                pass
            if same:
                raise OptionError("-o", str(out), "an output path other than the inputs",
                                  f"-o {out} is the input {src}: refusing to write over it")


def cmd_import_lammps(args):
    from analysis.io.lammps_dump import iter_dump, read_steps, stream_lammps
    from analysis.io.network import write_network_frames

    meta = _meta(args.meta)
    if args.gap is not None and args.overlap_min is not None:
        raise OptionError("--gap", args.gap, "no --overlap-min with it",
                          "--gap and --overlap-min are two contact rules: give one")
    steps = Path(args.steps) if args.steps else Path(args.atoms).with_name("steps.txt")
    check_inputs(args.atoms, args.contacts, steps)
    check_outputs([args.output], [args.atoms, args.contacts, steps])
    dim = args.dim
    if dim is None:  # a 2D run (fix enforce2d) has z = 0 for every atom in every frame
        first = next(iter_dump(args.atoms))
        z = first["data"][:, first["columns"].index("z")] if "z" in first["columns"] else None
        dim = 2 if z is not None and not np.any(z) else 3
    # frames streamed from the dumps into the file: the memory of a few frames, at any N
    attrs, frames = stream_lammps(args.atoms, args.contacts, steps, dim, overlap_min=args.overlap_min or 0.0,
                                  gap=args.gap, attrs=meta)
    n = write_network_frames(args.output, dim, attrs, _progress(args, frames, len(read_steps(steps)["k"])))
    print(f"{args.output}: dim {dim}, N {attrs['N']}, {n} frames")


def cmd_import(args):
    from analysis.io.foreign import parse_box, parse_radius, read_configurations
    from analysis.io.network import write_network

    meta = _meta(args.meta)
    check_inputs(args.file)
    check_outputs([args.output], [args.file])
    frames = None
    if args.frames not in (None, "all"):
        frames = _frame_list(args.frames)
    net = read_configurations(args.file, fmt=args.format, frames=frames, dim=args.dim,
                              radius=parse_radius(args.radius), gap=args.gap,
                              box=parse_box(args.box, args.box_tilt),
                              progress=lambda frames: _progress(args, frames, len(frames)),
                              strain_step=args.strain_step, atom_style=args.atom_style,
                              radius_column=args.radius_column)
    net.attrs.update(meta)
    write_network(args.output, net)
    print(f"{args.output}: dim {net.dim}, N {net.frames[0].n_particles}, {len(net.frames)} frames "
          f"from {net.attrs['source']} {args.file}")


def cmd_export(args):
    from analysis.io.backbone_file import read_backbone
    from analysis.io.export import write_gsd, write_vtk
    from analysis.io.force_file import read_forces
    from analysis.io.network import read_network, read_strains
    from analysis.io.rigidity_file import read_rigidity
    from analysis.observables.force_network import frame_record

    given = {"forces": args.forces, "backbone": args.backbone, "rigidity": args.rigidity}
    given = {k: v for k, v in given.items() if v}
    check_inputs(args.network, *given.values())
    out = Path(args.output)
    if args.format == "vtk" and out.exists() and not out.is_dir():
        raise OptionError("-o", str(out), "a directory (--format vtk writes one .vtu per frame and kind)")
    if args.format == "ovito":
        check_outputs([out], [args.network, *given.values()])
    readers = {"forces": read_forces, "backbone": read_backbone, "rigidity": read_rigidity}
    results = {kind: {f.network_frame: f for f in readers[kind](path).frames} for kind, path in given.items()}
    _, _, strains = read_strains(args.network)
    indices = _parse_frames(args.frames, len(strains), args.network)
    for kind, frames in results.items():       # each exported frame must be in every result file
        missing = [k for k in indices if k not in frames]
        if missing and args.frames == "all":
            indices = [k for k in indices if k in frames]
        elif missing:
            raise NetworkFormatError(f"{given[kind]}: has no frame for network frame {missing[0]} "
                                     f"(it has {sorted(frames)[:8]}...)")
    if not indices:
        raise NetworkFormatError(f"{args.network}: no frame is in every result file given")
    if args.format == "vtk":     # every file it will write, checked against the inputs first
        check_outputs([out / f"{kind}_{k}.vtu" for kind in ("particles", "contacts") for k in range(len(indices))]
                      + [out / "particles.pvd", out / "contacts.pvd"], [args.network, *given.values()])
    if "forces" in results:
        _check_solution(args.solution, given["forces"], [results["forces"][k] for k in indices])
    net = read_network(args.network, frames=indices)
    records = [frame_record(frame, *(results[kind][k] if kind in results else None
                                     for kind in ("forces", "backbone", "rigidity")),
                            solution=args.solution, where=(given, k))
               for k, frame in zip(indices, net.frames)]
    if args.format == "ovito":
        write_gsd(out, records)
    else:
        write_vtk(out, records)
    print(f"{out}: {len(records)} frames, {args.format} ({', '.join(given) or 'the network only'})")


def _check_solution(solution, path, frames):
    """--solution K exists in every exported frame that stores solutions."""
    for f in frames:
        stored = len(f.normal)
        if stored and solution >= stored:
            raise OptionError("--solution", solution, f"a stored solution, 0..{stored - 1}",
                              f"--solution {solution}: {path} stores {stored} solution(s) for network "
                              f"frame {f.network_frame} (0..{stored - 1})")


def _bar_shown(args):
    return not getattr(args, "quiet", False) and sys.stderr.isatty()


def _progress(args, frames, total):
    """``frames``, with a progress bar on stderr (frames done, rate, time left) when
    stderr is a terminal and --quiet is not given; as they are otherwise (a log, a pipe
    and Snakemake's jobs see nothing extra)."""
    if not _bar_shown(args):
        return frames
    from tqdm import tqdm
    return tqdm(frames, total=total, unit="frame", file=sys.stderr, leave=False, dynamic_ncols=True,
                desc=args.command)


def _say(args, line):
    """A per-frame line on stdout: above the bar where one is shown, none with --quiet."""
    if getattr(args, "quiet", False):
        return
    if _bar_shown(args):
        from tqdm import tqdm
        tqdm.write(line, file=sys.stdout)
    else:
        print(line)


def _frame_list(text):
    """--frames of ``import``: last, or K,K,... (negative counts from the end)."""
    if text == "last":
        return [-1]
    try:
        return [int(x) for x in text.split(",")]
    except ValueError:
        raise OptionError("--frames", text, "all, last or K,K,... (frame indices; -1: the last)") from None


def _file_format(path):
    """The root attribute 'format' of an HDF5 file of this package (None if it has none)."""
    import h5py
    try:
        with h5py.File(path, "r") as h5:
            fmt = h5.attrs.get("format")
    except (OSError, ValueError, TypeError) as err:
        raise NetworkFormatError(f"{path}: cannot open as HDF5 ({err})") from None
    return fmt.decode() if isinstance(fmt, bytes) else fmt


def cmd_info(args):
    """Validate any file the package writes and summarise it: a network (per frame: contacts,
    Z_all = 2C/N and the (D+1)-core Z with its rattlers), a force file (status, <f_c>,
    residual), a rigidity file (clusters, over-constrained discs, percolation) or a
    backbone file (status, size, rounds)."""
    import h5py

    from analysis.io.backbone_file import read_backbone
    from analysis.io.force_file import read_forces
    from analysis.io.rigidity_file import read_rigidity

    check_inputs(args.file)
    if Path(args.file).suffix.lower() == ".csv" and not h5py.is_hdf5(args.file):   # series, percolation tables
        from analysis.io.table import read_table
        table = read_table(args.file)
        names = list(table.columns)
        rows = len(table[names[0]]) if names else 0
        print(f"{args.file}: a table of {rows} row{'s' if rows != 1 else ''}, columns {', '.join(names)}")
        return
    fmt = _file_format(args.file)
    if fmt in (None, "shearjam-network"):
        return _info_network(args.file)
    readers = {"shearjam-forces": read_forces, "shearjam-rigidity": read_rigidity,
               "shearjam-backbone": read_backbone}
    if fmt not in readers:
        raise NetworkFormatError(f"{args.file}: root attribute 'format' = {fmt!r}, expected one of "
                                 f"{['shearjam-network', *readers]}")
    result = readers[fmt](args.file)
    attrs, frames = result.attrs, result.frames
    shown = {k: v for k, v in attrs.items() if k not in ("format", "version")}
    print(f"{args.file}: {fmt} v{attrs.get('version')}, {len(frames)} frames")
    print("  " + ", ".join(f"{k}={v}" for k, v in sorted(shown.items())))
    if fmt == "shearjam-forces":
        print(f"  {'frame':>5} {'network':>7} {'strain':>10} {'status':>18} {'<f_c>':>10} {'rel.resid':>10}")
        for k, f in enumerate(frames):
            mean = float(np.mean(f.mean_force)) if len(f.mean_force) else float("nan")
            print(f"  {k:>5} {f.network_frame:>7} {f.strain:>10.5g} {f.status:>18} "
                  f"{mean:>10.4g} {f.attrs['rel_residual']:>10.2g}")
    elif fmt == "shearjam-rigidity":
        print(f"  {'frame':>5} {'network':>7} {'strain':>10} {'clusters':>8} {'largest':>8} "
              f"{'overconstr.':>11} {'rigid all':>9} {'stressed all':>12}")
        for k, f in enumerate(frames):
            a = f.attrs
            print(f"  {k:>5} {f.network_frame:>7} {f.strain:>10.5g} {a['n_clusters']:>8} "
                  f"{a['largest_cluster']:>8} {a['n_overconstrained']:>11} {bool(a['percolates_rigid_all'])!s:>9} "
                  f"{bool(a['percolates_stressed_all'])!s:>12}")
    else:
        print(f"  {'frame':>5} {'network':>7} {'strain':>10} {'status':>18} {'particles':>9} "
              f"{'contacts':>8} {'rounds':>6}")
        for k, f in enumerate(frames):
            a = f.attrs
            print(f"  {k:>5} {f.network_frame:>7} {f.strain:>10.5g} {a['status']:>18} "
                  f"{a['n_particles']:>9} {a['n_contacts']:>8} {a.get('rounds', 0):>6}")


def _info_network(path):
    from analysis.io.network import read_network
    from analysis.observables.contacts import contact_number

    net = read_network(path)
    print(f"{path}: shearjam-network v{net.attrs.get('version')}, dim {net.dim}, "
          f"{len(net.frames)} frames, N {net.frames[0].n_particles}")
    meta = {k: v for k, v in net.attrs.items() if k not in ("format", "version", "dim")}
    if meta:
        print("  " + ", ".join(f"{k}={v}" for k, v in sorted(meta.items())))
    print("  Z_all = 2C/N; Z and rattlers: the (D+1)-core (particles with < D + 1 contacts "
          "removed iteratively)")
    print(f"  {'frame':>5} {'strain':>10} {'contacts':>9} {'Z_all':>8} {'Z':>8} {'rattlers':>8}")
    for k, f in enumerate(net.frames):
        zc = contact_number(f.n_particles, f.contacts, net.dim)
        print(f"  {k:>5} {f.strain:>10.5g} {f.n_contacts:>9} {zc.z_all:>8.4f} {zc.z:>8.4f} {zc.n_rattlers:>8}")


def cmd_plot(args):
    """One frame of a network, a force file (force chains) or a rigidity file (clusters)
    as a picture: analysis.figures.quicklook."""
    from analysis.figures.quicklook import quicklook, save_quicklook
    from analysis.io.force_file import read_forces
    from analysis.io.network import read_network, read_strains
    from analysis.io.rigidity_file import read_rigidity

    check_inputs(args.file, args.network)
    fmt = _file_format(args.file)
    readers = {"shearjam-forces": read_forces, "shearjam-rigidity": read_rigidity}
    if fmt in (None, "shearjam-network"):
        _, _, strains = read_strains(args.file)
        k = _parse_frames(args.frame, len(strains), args.file)[0]
        network, network_frame, result = args.file, k, None
    elif fmt in readers:
        result_file = readers[fmt](args.file)
        k = _parse_frames(args.frame, len(result_file.frames), args.file)[0]
        result = result_file.frames[k]
        network, network_frame = args.network or result_file.attrs.get("network", ""), result.network_frame
        if not network or not os.path.isfile(network):
            raise OptionError("--network", network, "the network file the results were computed on",
                              f"{args.file}: its network {network!r} is not at hand: give it with --network")
    else:
        raise NetworkFormatError(f"{args.file}: root attribute 'format' = {fmt!r}: plot draws a network, "
                                 f"a force file or a rigidity file")
    out = Path(args.output or f"{Path(args.file).stem}_frame{k}.png")
    check_outputs([out], [args.file, network])
    frame = read_network(network, frames=[network_frame]).frames[0]
    if result is not None and (len(result.contacts) != frame.n_contacts or np.any(result.contacts != frame.contacts)):
        raise NetworkFormatError(f"{args.file}: frame {k}: contacts differ from {network} frame {network_frame}")
    if result is not None and fmt == "shearjam-forces" and len(result.normal) and args.solution >= len(result.normal):
        raise OptionError("--solution", args.solution, f"a stored solution, 0..{len(result.normal) - 1}")
    title = f"{args.file}, frame {k}: strain {frame.strain:.4g}, N = {frame.n_particles}, C = {frame.n_contacts}"
    look = quicklook(frame, forces=result if fmt == "shearjam-forces" else None,
                     rigidity=result if fmt == "shearjam-rigidity" else None, solution=args.solution, title=title)
    save_quicklook(look, out)
    print(f"{out}: frame {k} (strain {frame.strain:.4g}), {look.n_particles} particles, "
          f"{look.n_segments} contacts drawn")


def cmd_series(args):
    from analysis.io.network import Network, iter_network, read_strains
    from analysis.observables.strain_series import strain_series

    check_inputs(args.network)
    check_outputs([args.output], [args.network])
    dim, attrs, strains = read_strains(args.network)      # the root and the strain order first
    frames = _progress(args, iter_network(args.network), len(strains))
    series = strain_series(Network(dim=dim, frames=frames, attrs=attrs))
    series.write_csv(args.output)
    z = series["z"]
    print(f"{args.output}: {len(z)} frames, Z (rattlers removed) {z.min():.4g} .. {z.max():.4g}")


def cmd_contact_scan(args):
    from analysis.io.network import iter_network, read_strains
    from analysis.observables.contact_scan import SCAN_GAPS, column_name, contact_scan

    check_inputs(args.network)
    check_outputs([args.output], [args.network])
    read_strains(args.network)                      # the root and the strain order first
    gaps = args.gaps or list(SCAN_GAPS)
    scan = contact_scan(iter_network(args.network), gaps)
    scan.write_csv(args.output)
    lo, hi = scan[column_name(gaps[0])], scan[column_name(gaps[-1])]
    print(f"{args.output}: {len(lo)} frames, {len(gaps)} gaps; last frame Z_all "
          f"{lo[-1]:.4g} (h = {gaps[0]:g}) .. {hi[-1]:.4g} (h = {gaps[-1]:g})")


def cmd_claims_compare(args):
    from analysis.io.atomic import atomic_path
    from analysis.observables.claims_compare import compare, markdown, read_claims_markdown

    check_inputs(args.before, args.after)
    check_outputs([args.output], [args.before, args.after])
    tables = []
    for path in (args.before, args.after):
        try:
            rows = read_claims_markdown(Path(path).read_text())
        except (UnicodeDecodeError, ValueError) as err:
            raise OptionError("table", str(path), "a claims table (claims.md)", f"{path}: {err}") from None
        if not rows:
            raise OptionError("table", str(path), "a claims table (claims.md)",
                              f"{path}: no claims-table row (| source | claim | paper | ours | verdict | note |)")
        tables.append(rows)
    result = compare(*tables)
    with atomic_path(args.output) as tmp:
        Path(tmp).write_text(markdown(result, *args.labels))
    print(f"{args.output}: {len(result.claims)} distinct claims; differs -> agrees "
          f"{result.count('differs', 'agrees')}, agrees -> differs {result.count('agrees', 'differs')}; "
          f"{'adopt' if result.adopt else 'keep'} by the pre-registered rule")


def _gap_list(text):
    """'0,1e-5,3e-4' -> sorted distinct gaps, each a finite number >= 0."""
    parts = [p.strip() for p in text.split(",")]
    if not parts or any(not p for p in parts):
        raise argparse.ArgumentTypeError(f"{text!r}: expected comma-separated gaps, e.g. 0,1e-5,3e-4")
    gaps = [_option(checks.gap)(p) for p in parts]
    if len(set(gaps)) != len(gaps):
        raise argparse.ArgumentTypeError(f"{text!r}: a gap is given twice")
    return sorted(gaps)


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
            raise OptionError("--frames", text, "every:K with K an integer >= 1")
        return sorted(set(range(0, n_frames, step)) | {n_frames - 1})
    try:
        picked = [int(t) for t in text.split(",")]
    except ValueError:
        raise OptionError("--frames", text, "all, last, every:K or K,K,... (frame indices)") from None
    out = []
    for k in picked:
        kk = k + n_frames if k < 0 else k
        if not 0 <= kk < n_frames:
            raise NetworkFormatError(f"{where}: frame {k} requested; the file has frames 0..{n_frames - 1}")
        if kk in out:
            raise OptionError("--frames", text, "each frame once",
                              f"--frames {text}: frame {kk} is asked for twice")
        out.append(kk)
    return sorted(out)


def cmd_forces(args):
    from analysis.forces.ensemble import frame_forces
    from analysis.forces.equilibrium import ForceInputError
    from analysis.io.force_file import write_forces
    from analysis.io.network import read_network, read_strains

    check_inputs(args.network)
    check_outputs([args.output], [args.network])
    _, _, strains = read_strains(args.network)
    indices = _parse_frames(args.frames, len(strains), args.network)
    if args.strain_min is not None:
        indices = [k for k in indices if strains[k] >= args.strain_min]
        if not indices:
            raise NetworkFormatError(f"{args.network}: no frame of --frames {args.frames} has "
                                     f"strain >= --strain-min {args.strain_min}")
    net = read_network(args.network, frames=indices)     # only the frames asked for
    _check_memory(args, net)
    results, failed, unsolved = [], 0, 0
    for index, frame in _progress(args, zip(indices, net.frames), len(indices)):
        where = f"{args.network}: /frames/{index}"
        try:
            ff = frame_forces(frame, mu=args.mu, method=args.method, solutions=args.solutions,
                              seed=[args.seed, index], coulomb=args.coulomb, guess=args.guess,
                              tol=args.tol, with_null_space_dim=args.null_space_dim, where=where)
        except OptionError:
            raise
        except (ForceInputError, ValueError) as err:   # a bad frame, or --guess network without forces
            raise NetworkFormatError(str(err)) from None
        failed += ff.status not in ("solved", "unjammed")
        unsolved += ff.status != "solved"
        per = ff.per_solution
        fc = per["mean_force"].mean() if per["mean_force"].size else float("nan")
        rel = per["rel_residual"].max() if per["rel_residual"].size else float("nan")
        _say(args, f"  frame {index:>4} strain {frame.strain:<9.5g} {ff.status:<17} "
              f"<f_c> {fc:<10.4g} max rel residual {rel:.2e}  ({ff.message})")
        results.append((index, frame.strain, frame.contacts, ff))
    attrs = {"network": str(args.network), "mu": args.mu, "method": args.method,
             "coulomb": args.coulomb, "solutions": args.solutions, "seed": args.seed,
             "guess": args.guess}
    write_forces(args.output, net.dim, results, attrs)
    print(f"{args.output}: {len(results)} frames, mu = {args.mu:g}, method {args.method}"
          + (f"; {failed} frame(s) NOT solved: see their status" if failed else ""))
    if unsolved and args.strict:
        print(f"{args.output}: --strict: {unsolved} frame(s) not solved", file=sys.stderr)
        raise SystemExit(1)


def _check_memory(args, net):
    """The solutions are held until the file is written: refuse a request that cannot fit
    (f_n and f_t of every solution, 8 bytes each) in half of this machine's memory."""
    need = 8 * args.solutions * (net.dim + 1) * sum(f.n_contacts for f in net.frames)
    have = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    if need > have / 2:
        raise OptionError("--solutions", args.solutions, "solutions that fit in memory",
                          f"--solutions {args.solutions} over {len(net.frames)} frames holds "
                          f"{need / 2**30:.1f} GiB of forces; this machine has {have / 2**30:.1f} GiB: "
                          f"select fewer frames (--frames) or solutions")


def cmd_rigidity(args):
    from analysis.io.force_file import read_forces
    from analysis.io.network import read_strains
    from analysis.io.rigidity_file import write_rigidity
    from analysis.rigidity.clusters import load_compiled

    check_inputs(args.network, args.forces)
    check_outputs([args.output], [args.network, args.forces])
    if args.mu is not None and not args.forces:
        raise OptionError("--mu", args.mu, "--forces with it: it is the force file's friction "
                          "(sliding contacts count as one bond)")
    dim, _, strains = read_strains(args.network)
    if dim != 2:
        raise NetworkFormatError(f"{args.network}: dim = {dim}; the (3,3) pebble game is for 2D networks")
    indices = _parse_frames(args.frames, len(strains), args.network)
    forces = {}
    if args.forces:
        force_file = read_forces(args.forces)
        fattrs, fframes = force_file.attrs, force_file.frames
        recorded = float(fattrs.get("mu", float("nan")))
        if fattrs.get("dim", dim) != dim:
            raise NetworkFormatError(f"{args.forces}: dim = {fattrs.get('dim')}, but {args.network} is {dim}D")
        if args.mu is None:
            args.mu = recorded
        elif args.mu != recorded:
            raise OptionError("--mu", args.mu, f"the mu the force file was solved at, {recorded:g} "
                              f"({args.forces}); leave --mu out to use it")
        forces = {f.network_frame: f for f in fframes}
    load_s = load_compiled()          # apart from the per-frame timers
    n_written = write_rigidity(args.output, _rigidity_frames(args, indices, forces),
                               {"network": str(args.network), "forces": str(args.forces or ""),
                                "mu": float(args.mu) if args.mu is not None else float("nan"),
                                "load_compiled_s": load_s})
    print(f"{args.output}: {n_written} frames (compiled code loaded in {load_s:.2f} s)")


def _rigidity_frames(args, indices, forces):
    """The pebble game on the frames asked for, one network frame read at a time and its
    result written before the next (only the frames asked for are read)."""
    from analysis.io.network import iter_network
    from analysis.rigidity.clusters import rigidity, sliding_contacts

    for index, frame in _progress(args, zip(indices, iter_network(args.network, indices)), len(indices)):
        sliding = np.zeros(frame.n_contacts, bool)
        if args.forces:
            f = forces.get(index)
            if f is None:
                raise NetworkFormatError(f"{args.forces}: no force solution for network frame {index}")
            if len(f.contacts) != frame.n_contacts or np.any(f.contacts != frame.contacts):
                raise NetworkFormatError(f"{args.forces}: frame {index}: contacts differ from {args.network}")
            if len(f.normal):
                sliding = sliding_contacts(f.normal[0], f.tangential[0], args.mu)
        r = rigidity(frame, sliding)
        flags = r.flags()
        _say(args, f"  frame {index:>4} strain {frame.strain:<9.5g} independent {r.n_independent:>8} "
              f"redundant {r.n_redundant:>7} clusters {r.n_clusters:>6} largest "
              f"{int(r.cluster_sizes.max()) if r.n_clusters else 0:>7} percolates rigid/stressed (all): "
              f"{flags['percolates_rigid_all']}/{flags['percolates_stressed_all']}")
        yield index, frame.strain, frame.contacts, r, sliding


def cmd_backbone(args):
    from analysis.forces.backbone import backbone
    from analysis.forces.equilibrium import ForceInputError
    from analysis.io.backbone_file import write_backbone
    from analysis.io.network import read_network, read_strains

    check_inputs(args.network)
    check_outputs([args.output], [args.network])
    dim, _, strains = read_strains(args.network)
    indices = _parse_frames(args.frames, len(strains), args.network)
    net = read_network(args.network, frames=indices)     # only the frames asked for
    from analysis.rigidity.percolation import flat_flags, set_percolation
    results, failed = [], 0
    for index, frame in _progress(args, zip(indices, net.frames), len(indices)):
        try:
            bb = backbone(frame, mu=args.mu, coulomb=args.coulomb, where=f"{args.network}: /frames/{index}")
        except ForceInputError as err:
            raise NetworkFormatError(str(err)) from None
        flags = flat_flags(set_percolation(frame, bb.particle, bb.contact))
        failed += bb.status == "numerical-failure"
        _say(args, f"  frame {index:>4} strain {frame.strain:<9.5g} {bb.status:<17} contacts {bb.n_contacts:>7} of "
              f"{frame.n_contacts:<7} particles {bb.n_particles:>7} of {frame.n_particles:<7} Z_b {bb.z:.4f}"
              + f"  percolates (all): {flags['percolates_all']}")
        results.append((index, frame.strain, frame.contacts, bb, flags))
    write_backbone(args.output, dim, results, {"network": str(args.network), "mu": args.mu,
                                               "coulomb": args.coulomb})
    print(f"{args.output}: {len(results)} frames, mu = {args.mu:g}"
          + (f"; {failed} frame(s) numerical-failure" if failed else ""))
    if failed and args.strict:
        raise SystemExit(1)


PERCOLATION_OUTPUTS = ("percolation_strain.csv", "percolation_z.csv", "cluster_sizes.csv",
                       "cluster_sizes_dz.csv", "critical_z.json", "thresholds.json",
                       "periodic_correction.json", "percolation_z_conventions.csv")
# P against Z in every Z convention of series.csv (which one the paper's Z_c match)
CONVENTION_FLAGS = ("percolates_rigid_all", "percolates_stressed_all")


def write_conventions_table(path, frames_per_run, z_per_run):
    """P(rigid, all) and P(rigid + stress, all) against Z in each convention: for each
    convention c the columns c, c_frames, c_p_rigid_all, c_p_stressed_all (bins of its
    own; shorter columns padded with NaN)."""
    from analysis.io.table import write_rows
    from analysis.rigidity.percolation_stats import percolation_by_convention

    per = percolation_by_convention(frames_per_run, z_per_run, CONVENTION_FLAGS)
    header, cols = [], []
    for c, (centres, count, p_z, _) in per.items():
        header += [c, f"{c}_frames", f"{c}_p_rigid_all", f"{c}_p_stressed_all"]
        cols += [centres, count, p_z[:, 0], p_z[:, 1]]
    n = max(len(v) for v in cols)
    padded = [np.concatenate([np.asarray(v, float), np.full(n - len(v), np.nan)]) for v in cols]
    write_rows(path, header, ([f"{x:.10g}" for x in row] for row in zip(*padded)))


def _check_distinct(name, paths):
    """No file given twice (a configuration counted twice biases every probability)."""
    for k, a in enumerate(paths):
        for b in paths[:k]:
            if os.path.samefile(a, b):
                raise OptionError(name, str(a), "one file per configuration",
                                  f"{name}: {a} is given twice (also as {b}): each configuration once")


def _check_one_ensemble(rigidity_files):
    """The rigidity files are of distinct runs of one density and size: read from the
    network each was computed on (its root attributes phi and N) where it is at hand,
    else from the rigidity file's own disc count."""
    from analysis.io.network import read_strains

    first, networks = None, []
    for rf in rigidity_files:
        key = {"N": rf.frames[0].n_sites if rf.frames else None}
        network = rf.attrs.get("network", "")
        if network and os.path.isfile(network):
            twin = next((p for p, n in networks if os.path.samefile(n, network)), None)
            if twin is not None:
                raise OptionError("rigidity", rf.path, "one file per configuration",
                                  f"{rf.path} and {twin} are of the same run ({network}): "
                                  f"each configuration once")
            networks.append((rf.path, network))
            _, attrs, _ = read_strains(network)
            key.update({k: attrs[k] for k in ("phi", "N") if k in attrs})
        if first is None:
            first = (rf.path, key)
        elif any(key[k] != first[1][k] for k in key.keys() & first[1].keys()):
            raise OptionError("rigidity", rf.path, "configurations of one density and size",
                              f"{rf.path} is {_ensemble(key)}, {first[0]} is {_ensemble(first[1])}: "
                              f"percolation pools one density and size")


def _ensemble(key):
    return ", ".join(f"{k} = {v:g}" for k, v in sorted(key.items()) if v is not None)


def cmd_percolation(args):
    import json

    from analysis.io.rigidity_file import read_rigidity
    from analysis.io.table import read_table
    from analysis.rigidity.percolation_stats import percolation_statistics

    if len(args.rigidity) != len(args.series):
        raise OptionError("--series", f"{len(args.series)} files", f"one per rigidity file "
                          f"({len(args.rigidity)})")
    check_inputs(*args.rigidity, *args.series)
    out = Path(args.output_dir)
    if out.exists() and not out.is_dir():
        raise OptionError("-o", str(out), "a directory (the eight tables are written into it)")
    check_outputs([out / name for name in PERCOLATION_OUTPUTS], [*args.rigidity, *args.series])
    _check_distinct("rigidity", args.rigidity)
    _check_distinct("--series", args.series)
    rigidity_files = [read_rigidity(p) for p in args.rigidity]
    _check_one_ensemble(rigidity_files)
    runs, by_convention = [], {c: [] for c in Z_CONVENTIONS}
    for rigidity_file, rpath, spath in zip(rigidity_files, args.rigidity, args.series):
        frames = rigidity_file.frames
        series = read_table(spath)
        for c in Z_CONVENTIONS:
            if by_convention.get(c) is not None and c in series.columns:
                by_convention[c].append(series[c])
            else:
                by_convention[c] = None             # a series without it: left out
        if args.z_column not in series.columns:
            raise NetworkFormatError(f"{spath}: no column {args.z_column!r}")
        z = series[args.z_column]
        if max(f.network_frame for f in frames) >= len(z):
            raise NetworkFormatError(f"{spath}: {len(z)} frames, fewer than {rpath} refers to")
        if "z_all" in series.columns:     # the same run: each frame's 2C/N agrees
            for f in frames:
                k = f.network_frame
                z_all = 2.0 * len(f.contacts) / f.n_sites
                if not np.isclose(series["z_all"][k], z_all, rtol=1e-9, atol=0):
                    raise NetworkFormatError(
                        f"{spath}: frame {k} has Z_all = 2C/N = {series['z_all'][k]:.6g} but {rpath} "
                        f"has {z_all:.6g}: not the series of the same run")
        runs.append((frames, z))
    st = percolation_statistics(runs)
    from analysis.io.atomic import atomic_files, atomic_path

    with atomic_files():           # the eight tables, or none of them
        def table(path, header, rows):
            with atomic_path(path) as tmp:
                np.savetxt(tmp, rows, delimiter=",", header=",".join(header), comments="", fmt="%.10g")

        table(out / "percolation_strain.csv", ["strain", "z"] + st.flags,
              np.column_stack([st.strain, st.z_strain, st.p_strain]))
        table(out / "percolation_z.csv", ["z", "frames"] + st.flags,
              np.column_stack([st.z_bins, st.count_z, st.p_z]))
        table(out / "cluster_sizes.csv", ["s_low", "s_high", "n_s_rigid", "n_s_stressed"],
              np.column_stack([st.sizes[:-1], st.sizes[1:], st.n_s_rigid, st.n_s_stressed]))
        table(out / "cluster_sizes_dz.csv", ["s_low", "s_high"] + [f"n_s_dz{d:g}" for d in st.dz],
              np.column_stack([st.sizes[:-1], st.sizes[1:], *st.n_s_dz]))
        found = st.z_c[np.isfinite(st.z_c)]
        with atomic_path(out / "critical_z.json") as tmp:
            tmp.write_text(json.dumps({
                "flag": "percolates_stressed_one", "z_column": args.z_column,
                "per_configuration": [None if not np.isfinite(x) else float(x) for x in st.z_c],
                "mean": float(found.mean()) if found.size else None,
                "std": float(found.std(ddof=1)) if found.size > 1 else None,
                "n_found": int(found.size), "dz": list(st.dz)}, indent=1))
        with atomic_path(out / "thresholds.json") as tmp:
            tmp.write_text(json.dumps(st.thresholds, indent=1))
        with atomic_path(out / "periodic_correction.json") as tmp:
            tmp.write_text(json.dumps(st.periodic_changes, indent=1))
        write_conventions_table(out / "percolation_z_conventions.csv", [fr for fr, _ in runs],
                                {c: zs for c, zs in by_convention.items() if zs})
    t = st.thresholds
    changed = st.periodic_changes.get("percolates_rigid_all", 0.0)
    print(f"{out}: wrapping correction changes 'rigid, all' in {100 * changed:.1f} % of frames")
    print(f"{out}: {len(runs)} configurations; P = 1/2 at Z = "
          f"{t['percolates_rigid_all']['z']:.4g} (rigid, all), {t['percolates_stressed_all']['z']:.4g} (stressed, all)")


class _Parser(argparse.ArgumentParser):
    """argparse, with an error as one line (the usage is one --help away), and no
    abbreviated options: ``--sol 2`` must not be taken for ``--solutions 2``."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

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


def _add_meta(s):
    s.add_argument("--meta", action="append", metavar="KEY=VALUE",
                   help="metadata stored as root attributes (repeatable)")


def build_parser():
    p = _Parser(prog="python -m analysis", description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    s = sub.add_parser("import-lammps", help="LAMMPS AQS dumps -> contact-network HDF5")
    s.add_argument("atoms", help="multi-frame dump custom: id type radius x y z")
    s.add_argument("contacts", help="multi-frame dump local: patom1 patom2 dist dx dy dz")
    s.add_argument("-o", "--output", required=True, help="network file to write (.h5)")
    s.add_argument("--steps", help="per-step table (default: steps.txt beside ATOMS)")
    s.add_argument("--dim", type=int, choices=(2, 3), help="default: 2 if every z is 0")
    s.add_argument("--overlap-min", type=_option(checks.gap),
                   help="overlap rule: contact when overlap > OVERLAP_MIN * (r_i + r_j) "
                        "(default 0)")
    s.add_argument("--gap", type=_option(checks.gap), metavar="H_C",
                   help="gap rule instead: contact when |r_ij| < (r_i + r_j)(1 + H_C), "
                        "found from the positions over Lees-Edwards images")
    _add_meta(s)
    s.add_argument("--quiet", action="store_true", help="no progress bar and no per-frame lines")
    s.set_defaults(func=cmd_import_lammps)

    s = sub.add_parser("import", help="configurations of other codes (GSD, LAMMPS data / dump, XYZ, ...) "
                                      "-> contact-network HDF5 (gap rule)")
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
    _add_meta(s)
    s.add_argument("--quiet", action="store_true", help="no progress bar and no per-frame lines")
    s.set_defaults(func=cmd_import)

    s = sub.add_parser("export", help="a network and its forces, backbone, rigidity -> OVITO (GSD) or "
                                      "ParaView (VTK .vtu + .pvd)")
    s.add_argument("network")
    s.add_argument("--forces", help="force file of this network (per contact f_n, |f_t|, |F_c|, load_bearing)")
    s.add_argument("--backbone", help="backbone file of this network (per contact and particle: backbone)")
    s.add_argument("--rigidity", help="rigidity file of this network (2D; per disc: rigidity class, cluster)")
    s.add_argument("--frames", default="all",
                   help="all (the frames every given file has), last, every:K or K,K,... (default all)")
    s.add_argument("--solution", type=_option(lambda v, name: checks.count(v, name, minimum=0)), default=0,
                   help="which stored solution of the force file (default 0)")
    s.add_argument("--format", required=True, choices=("ovito", "vtk"),
                   help="ovito: one GSD file (bond properties under log/bonds/); vtk: a directory of "
                        ".vtu files with particles.pvd and contacts.pvd")
    s.add_argument("-o", "--output", required=True, help="the .gsd file (ovito) or a directory (vtk)")
    s.set_defaults(func=cmd_export)

    s = sub.add_parser("info", help="validate any file the package writes (network, forces, rigidity, "
                                    "backbone, CSV tables) and summarise it")
    s.add_argument("file")
    s.set_defaults(func=cmd_info)

    s = sub.add_parser("plot", help="one frame of a network, force or rigidity file as a picture -> PNG")
    s.add_argument("file", help="a network, force or rigidity file")
    s.add_argument("--frame", default="last", help="the file's frame: K (-1: the last; default last)")
    s.add_argument("--network", help="the network of a force or rigidity file (default: the one it records)")
    s.add_argument("--solution", type=_option(lambda v, name: checks.count(v, name, minimum=0)), default=0,
                   help="which stored solution of a force file (default 0)")
    s.add_argument("-o", "--output", help="the picture (.png; default FILE-STEM_frameK.png here)")
    s.set_defaults(func=cmd_plot)

    s = sub.add_parser("series", help="Z (rattlers removed) and stress per frame -> CSV")
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--quiet", action="store_true", help="no progress bar and no per-frame lines")
    s.set_defaults(func=cmd_series)
    s = sub.add_parser("contact-scan", help="Z_all per frame at each contact gap h, from the "
                                            "stored positions -> CSV")
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--gaps", type=_gap_list, default=None, metavar="H,H,...",
                   help="relative gaps h (contact when |r_ij| < (R_i + R_j)(1 + h)); default the "
                        "grid SCAN_GAPS: 0 and 1, 2, 3, 5 x 10^k, k = -6..-3, and 1e-2")
    s.set_defaults(func=cmd_contact_scan)
    s = sub.add_parser("claims-compare", help="two claims tables side by side, per row and per "
                                              "distinct claim -> Markdown")
    s.add_argument("before", help="claims.md of the reference run")
    s.add_argument("after", help="claims.md of the other run")
    s.add_argument("-o", "--output", required=True)
    s.add_argument("--labels", nargs=2, default=("before", "after"), metavar=("A", "B"),
                   help="the two tables' names in the output (e.g. 'h_c = 1e-5' 'h_c = 1.4e-4')")
    s.set_defaults(func=cmd_claims_compare)
    s = sub.add_parser("forces", help="force and torque balance solutions (BCM) -> HDF5")
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True, help="force file to write (.h5)")
    s.add_argument("--mu", type=_option(checks.friction), default=float("inf"),
                   help="friction coefficient > 0; inf (default) imposes f_n >= 0 only")
    s.add_argument("--method", choices=force_methods.names(), default="dual",
                   help="; ".join(f"{m}: {force_methods.method_class(m).summary}" for m in force_methods.names()))
    s.add_argument("--coulomb", choices=("exact", "linear"), default="exact",
                   help="3D Coulomb condition: exact second-order cone or the paper's linearisation")
    s.add_argument("--solutions", type=_option(lambda v, name: checks.count(v, name, maximum=MAX_SOLUTIONS)),
                   default=1, help=f"independent solutions per frame (1..{MAX_SOLUTIONS})")
    s.add_argument("--seed", type=_option(checks.seed), default=1, help="seed (>= 0) of the random initial guesses")
    s.add_argument("--frames", default="all", help="all | last | every:K | K,K,... (network frame indices)")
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
    s.add_argument("--quiet", action="store_true", help="no progress bar and no per-frame lines")
    s.set_defaults(func=cmd_forces)

    s = sub.add_parser("rigidity", help="2D (3,3) pebble game: rigid clusters, percolation -> HDF5")
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True, help="rigidity file to write (.h5)")
    s.add_argument("--frames", default="all", help="all | last | every:K | K,K,...")
    s.add_argument("--forces", help="force file: contacts at the Coulomb limit count as one bond")
    s.add_argument("--mu", type=_option(checks.friction),
                   help="friction coefficient of --forces (default: the one recorded in it; if given, "
                        "it must be that one)")
    s.add_argument("--quiet", action="store_true", help="no progress bar and no per-frame lines")
    s.set_defaults(func=cmd_rigidity)

    s = sub.add_parser("backbone", help="load-bearing backbone: contacts that can carry force -> HDF5")
    s.add_argument("network")
    s.add_argument("-o", "--output", required=True, help="backbone file to write (.h5)")
    s.add_argument("--mu", type=_option(checks.friction), default=float("inf"),
                   help="friction coefficient > 0 (default inf)")
    s.add_argument("--coulomb", choices=("exact", "linear"), default="exact",
                   help="3D Coulomb condition: exact second-order cone or the paper's linearisation")
    s.add_argument("--frames", default="all", help="all | last | every:K | K,K,... (network frame indices)")
    s.add_argument("--strict", action="store_true", help="exit 1 if a frame is a numerical-failure")
    s.add_argument("--quiet", action="store_true", help="no progress bar and no per-frame lines")
    s.set_defaults(func=cmd_backbone)

    s = sub.add_parser("percolation", help="percolation probabilities over configurations -> CSV")
    s.add_argument("rigidity", nargs="+", help="rigidity files, one per configuration")
    s.add_argument("--series", nargs="+", required=True, help="series.csv of the same runs, same order")
    s.add_argument("-o", "--output-dir", required=True)
    s.add_argument("--z-column", default="z_all", choices=tuple(Z_CONVENTIONS),
                   help="which Z of series.csv (default z_all = 2C/N: the (D+1)-core Z removes "
                        "discs with 2 contacts, which rigid triangles are made of)")
    s.set_defaults(func=cmd_percolation)
    return p


def _values_after_options(parser):
    """The long options (of every command) that take a value."""
    out = set()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                out |= _values_after_options(sub)
        elif action.option_strings and action.nargs != 0:
            out |= {o for o in action.option_strings if o.startswith("--")}
    return out


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def _join_negative_values(argv, takes_value):
    """``--mu -inf`` -> ``--mu=-inf``: argparse reads a value that starts with '-' and is
    not a plain negative number (-inf, -nan, -1e-5) as an option, and says 'expected one
    argument'; joined, the option's own check names what is wrong with it."""
    out, k = [], 0
    while k < len(argv):
        if (argv[k] in takes_value and k + 1 < len(argv) and argv[k + 1].startswith("-")
                and _is_number(argv[k + 1])):
            out.append(f"{argv[k]}={argv[k + 1]}")
            k += 2
        else:
            out.append(argv[k])
            k += 1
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
