"""LAMMPS output of the AQS and DEM templates -> contact-network frames.

Three files per run (see ``lammps_inputs/aqs.lmp``):

* ``atoms.dump``    ``dump custom``: id type radius x y z, one frame per strain step
* ``contacts.dump`` ``dump local``: patom1 patom2 dist dx dy dz of every pair closer
                    than its interaction range; dx = x_i - x_j at the minimum image
* ``steps.txt``     one row per strain step: k timestep strain tilt energy pxx pyy pzz
                    pxy pxz pyz fnorm iterations

Our own readers, in float64: MDAnalysis's LAMMPS dump reader stores positions as
float32, which would destroy the ~1e-14 overlaps that define contacts below jamming
(the test suite uses it as an independent check of the box and positions).
"""

import itertools
import warnings
from pathlib import Path

import numpy as np

from analysis.io import checks
from analysis.io.arrays import check_search_input
from analysis.io.geometry import wrap_positions
from analysis.io.neighbours import gap_contacts
from analysis.io.network import Frame, Network, NetworkFormatError, validate_frame, write_network_frames
from analysis.io.paths import check_inputs, check_outputs, input_file


class DumpFormatError(NetworkFormatError):
    """A LAMMPS dump or steps file is not what the templates write."""


def _fail(path, message):
    raise DumpFormatError(f"{path}: {message}")


def read_dump(path):
    """Read a multi-frame LAMMPS ``dump custom`` or ``dump local`` text file.

    Returns a list of dicts with keys ``timestep``, ``columns`` (names), ``data``
    (float64 array, one row per atom/entry), and for atom dumps ``box_lo``,
    ``box_lengths`` (3,), ``tilt`` (xy, xz, yz).  ``iter_dump`` yields the same frames
    one at a time.
    """
    return list(iter_dump(path))


def iter_dump(path):
    """The frames of ``read_dump``, read one at a time: the memory is one frame's, so a
    run of 10^6 particles over hundreds of steps imports in the memory of a few frames."""
    path = input_file(path)
    try:
        fh = open(path, encoding="utf-8")
    except OSError as err:
        _fail(path, f"cannot read ({err.strerror})")
    with fh:
        reader = _Lines(fh, path)
        n_frames = 0
        while (line := reader.next_nonblank()) is not None:
            if line.strip() != "ITEM: TIMESTEP":
                _fail(path, f"line {reader.number}: expected 'ITEM: TIMESTEP', found {line[:40]!r}")
            yield _read_frame(reader, path)
            n_frames += 1
    if not n_frames:
        _fail(path, "holds no frame")


class _Lines:
    """The lines of an open text file with their numbers; a file that is not text fails
    with the dump's message."""

    def __init__(self, fh, path):
        self.fh, self.path, self.number = fh, path, 0

    def take(self, n, raw=False):
        """The next n lines (fewer at the end of the file), without their newlines unless
        ``raw``."""
        try:
            out = list(itertools.islice(self.fh, n))
            if not raw:
                out = [line.rstrip("\n") for line in out]
        except UnicodeDecodeError:
            _fail(self.path, "not a text file (a LAMMPS dump is text)")
        except OSError as err:
            _fail(self.path, f"cannot read ({err.strerror})")
        self.number += len(out)
        return out

    def next_nonblank(self):
        while (line := self.take(1)) and not line[0].strip():
            pass
        return line[0] if line else None


def _read_frame(reader, path):
    """One frame after its 'ITEM: TIMESTEP' line."""
    start = reader.number
    try:
        head = reader.take(2)
        frame = {"timestep": int(head[0])}
        if len(head) < 2 or not head[1].startswith(("ITEM: NUMBER OF ATOMS", "ITEM: NUMBER OF ENTRIES")):
            _fail(path, f"line {start + 2}: expected 'ITEM: NUMBER OF ATOMS/ENTRIES'")
        n = int(reader.take(1)[0])
        header = reader.take(1)
        if not header or not header[0].startswith("ITEM: BOX BOUNDS"):
            _fail(path, f"line {start + 4}: expected 'ITEM: BOX BOUNDS'")
        triclinic = "xy" in header[0].split()
        rows = [line.split() for line in reader.take(3)]
        width = 3 if triclinic else 2
        bad = next((k for k, r in enumerate(rows) if len(r) != width), None)
        if len(rows) < 3 or bad is not None:
            _fail(path, f"line {start + 5 + (len(rows) if bad is None else bad)}: expected a box-bounds "
                        f"line of {width} numbers (lo hi{' tilt' if triclinic else ''}) of timestep "
                        f"{frame['timestep']}" + (": the file ends there" if len(rows) < 3 else ""))
        bounds = np.array(rows, dtype=float)
        header = (reader.take(1) or [""])[0].split()
        if header[:2] not in (["ITEM:", "ATOMS"], ["ITEM:", "ENTRIES"]):
            _fail(path, f"line {start + 8}: expected 'ITEM: ATOMS' or 'ITEM: ENTRIES'")
        frame["columns"] = header[2:]
        block = reader.take(n, raw=True)
        if len(block) < n:
            _fail(path, f"frame at timestep {frame['timestep']} is truncated "
                        f"({len(block)} of {n} rows)")
        data = np.array("".join(block).split(), dtype=float) if n else np.zeros(0)
        if data.size != n * len(frame["columns"]):
            _fail(path, f"frame at timestep {frame['timestep']}: rows do not have "
                        f"{len(frame['columns'])} columns")
        frame["data"] = data.reshape(n, len(frame["columns"]))
    except (IndexError, ValueError) as err:
        if isinstance(err, DumpFormatError):
            raise
        _fail(path, f"near line {start + 1}: malformed dump ({err})")
    tilt = bounds[:, 2] if triclinic else np.zeros(3)
    xy, xz, yz = tilt
    lo = bounds[:, 0] - [min(0, xy, xz, xy + xz), min(0, yz), 0]
    hi = bounds[:, 1] - [max(0, xy, xz, xy + xz), max(0, yz), 0]
    frame.update(box_lo=lo, box_lengths=hi - lo, tilt=tilt)
    return frame


def dump_dim(atoms_path):
    """2 when every atom of the first frame has z = 0 (a 2D run, fix enforce2d), else 3."""
    first = next(iter_dump(atoms_path))
    z = first["data"][:, first["columns"].index("z")] if "z" in first["columns"] else None
    return 2 if z is not None and not np.any(z) else 3


def read_steps(path):
    """Read the per-step table written by the templates; returns {column: array}."""
    path = input_file(path)
    try:
        with open(path) as fh, warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)    # no rows: our own message below
            header = fh.readline()
            table = np.loadtxt(fh, ndmin=2)
    except (OSError, ValueError) as err:
        _fail(path, f"cannot read the steps table ({err})")
    names = header.lstrip("#").split()
    if table.size == 0:
        _fail(path, "holds no step (no row below its header)")
    if not names or table.shape[1] != len(names):
        _fail(path, f"header names {len(names)} columns, rows have {table.shape[1]}")
    for c, name in enumerate(names):
        v = table[:, c]
        bad = np.flatnonzero(~np.isfinite(v) | ((v != np.round(v)) if name in INTEGER_STEP_COLUMNS else False))
        if bad.size:
            kind = "an integer" if name in INTEGER_STEP_COLUMNS else "a finite number"
            _fail(path, f"row {int(bad[0]) + 1}, column '{name}' = {v[bad[0]]!r}: expected {kind}")
    return {name: table[:, c] for c, name in enumerate(names)}


def _column(frame, name, path):
    try:
        return frame["data"][:, frame["columns"].index(name)]
    except ValueError:
        _fail(path, f"timestep {frame['timestep']}: missing column '{name}' "
                    f"(have {frame['columns']})")


def _at_timesteps(frames, timesteps, path, steps):
    """The dump's frame at each of ``timesteps`` (increasing), read as a stream: frames at
    other timesteps are skipped, and of consecutive frames with the same timestep the last
    counts (the first minimisation also dumps its starting state at timestep 0; the later
    frame is the converged one)."""
    frames = iter(frames)
    pending = next(frames, None)
    last_timestep, found = None, None
    for row, ts in enumerate(timesteps):
        if found is not None and found["timestep"] == ts:
            while pending is not None and pending["timestep"] == ts:   # a step that did not
                found, pending = pending, next(frames, None)           # advance the clock
            yield found
            continue
        found = None
        while pending is not None and pending["timestep"] <= ts:
            if last_timestep is not None and pending["timestep"] < last_timestep:
                _fail(path, f"timestep {pending['timestep']} follows {last_timestep}: the frames "
                            f"must be in timestep order, as LAMMPS writes them")
            last_timestep = pending["timestep"]
            if pending["timestep"] == ts:
                found = pending
            pending = next(frames, None)
        if found is None:
            _fail(path, f"no frame at timestep {ts} (strain step {int(steps['k'][row])})")
        yield found
    while pending is not None and found is not None and pending["timestep"] == found["timestep"]:
        pending = next(frames, None)
    if pending is not None:
        _fail(path, f"has frames after the steps table's last timestep {timesteps[-1]} (next: "
                    f"{pending['timestep']}): the table of another run, or cut short?")


INTEGER_STEP_COLUMNS = ("k", "timestep", "iterations", "fire_retry")
STEP_COLUMNS = ("k", "timestep", "strain", "tilt", "energy", "pxx", "pyy", "pzz",
                "pxy", "pxz", "pyz", "fnorm", "iterations")


def import_lammps(atoms_path, contacts_path, steps_path, dim, overlap_min=0.0, gap=None,
                  attrs=None):
    """Build a Network from the three AQS output files, with one of two contact rules.

    * overlap rule (``gap=None``): a pair of LAMMPS's pair list is a contact when its
      overlap (r_i + r_j) - |r_ij| exceeds ``overlap_min * (r_i + r_j)``
      (``overlap_min = 0``: every overlapping pair);
    * gap rule (``gap = h_c >= 0``): every pair with |r_ij| < (r_i + r_j)(1 + h_c),
      found from the dumped positions (``analysis.io.neighbours.gap_contacts``); the pair
      list is not used, and DEM dumps (which carry forces) keep their own contacts.

    The rule and its parameter are recorded in the root attributes ``contact_rule``
    ("overlap" | "gap"), ``contact_overlap_min`` and ``contact_gap``.
    """
    attrs, frames = stream_lammps(atoms_path, contacts_path, steps_path, dim, overlap_min, gap, attrs)
    return Network(dim=dim, frames=list(frames), attrs=attrs)


def import_lammps_files(atoms_path, contacts_path, output, steps_path=None, dim=None, overlap_min=None,
                        gap=None, attrs=None, progress=None):
    """``python -m analysis import-lammps``: the three AQS files (``steps_path``: default
    steps.txt beside the atoms dump; ``dim``: default :func:`dump_dim`) streamed into the
    network file ``output`` (``progress(frames, total)`` wraps them).  Returns (dim, root
    attributes, frames written)."""
    if gap is not None and overlap_min is not None:
        raise checks.OptionError("--gap", gap, "no --overlap-min with it",
                                 "--gap and --overlap-min are two contact rules: give one")
    steps_path = Path(steps_path) if steps_path else Path(atoms_path).with_name("steps.txt")
    check_inputs(atoms_path, contacts_path, steps_path)
    check_outputs([output], [atoms_path, contacts_path, steps_path])
    dim = dim or dump_dim(atoms_path)
    attrs, frames = stream_lammps(atoms_path, contacts_path, steps_path, dim, overlap_min=overlap_min or 0.0,
                                  gap=gap, attrs=attrs)
    if progress:
        frames = progress(frames, len(read_steps(steps_path)["k"]))
    return dim, attrs, write_network_frames(output, dim, attrs, frames)


def stream_lammps(atoms_path, contacts_path, steps_path, dim, overlap_min=0.0, gap=None, attrs=None):
    """``import_lammps`` as a stream: (the network's root attributes, an iterator of its
    frames) with only the first frame read; ``write_network_frames`` writes the rest as
    they come, in the memory of a few frames at any N and any number of steps."""
    checks.choice(dim, "dim", (2, 3))
    overlap_min = checks.gap(overlap_min, "overlap_min")
    if gap is not None:
        gap = checks.gap(gap, "gap")
    steps = read_steps(steps_path)
    missing = [c for c in STEP_COLUMNS if c not in steps]
    if missing:
        _fail(steps_path, f"missing columns {missing}")
    frames = iter_lammps_frames(atoms_path, contacts_path, steps, dim, overlap_min, gap, steps_path)
    first = next(frames)
    if gap is None:
        meta = {"source": "LAMMPS", "contact_rule": "overlap",
                "contact_overlap_min": float(overlap_min)}
    else:
        meta = {"source": "LAMMPS", "contact_rule": "gap", "contact_gap": float(gap)}
    meta.update(attrs or {})
    meta["N"] = first.n_particles
    return meta, itertools.chain([first], frames)


def iter_lammps_frames(atoms_path, contacts_path, steps, dim, overlap_min=0.0, gap=None,
                       steps_path="steps table"):
    """The Frames of ``import_lammps`` one at a time (``steps``: the table of
    ``read_steps``), reading both dumps as streams."""
    tilt_axis = {2: 0, 3: 1}[dim]  # dump tilt order (xy, xz, yz): 2D xy, 3D xz
    timesteps = [int(t) for t in steps["timestep"]]
    back = [k + 1 for k, (a, b) in enumerate(zip(timesteps, timesteps[1:])) if b < a]
    if back:
        k = back[0]
        _fail(steps_path, f"row {k + 1}: timestep {timesteps[k]} is before the previous row's "
                          f"{timesteps[k - 1]}: the strain steps must be in timestep order")
    atoms = _at_timesteps(iter_dump(atoms_path), timesteps, atoms_path, steps)
    pairs = _at_timesteps(iter_dump(contacts_path), timesteps, contacts_path, steps)
    for row, (atom_frame, pair_frame) in enumerate(zip(atoms, pairs)):
        yield _frame(atom_frame, pair_frame, steps, row, dim, tilt_axis, overlap_min, gap,
                     atoms_path, contacts_path)


def _frame(atom_frame, pair_frame, steps, row, dim, tilt_axis, overlap_min, gap, atoms_path,
           contacts_path):
    ts = atom_frame["timestep"]
    ids = _column(atom_frame, "id", atoms_path)
    n = ids.size
    if not np.array_equal(ids, np.arange(1, n + 1)):      # compared as read: a NaN id fails here
        _fail(atoms_path, f"timestep {ts}: atom ids must be 1..{n} in order (dump_modify sort id)")
    xyz = np.column_stack([_column(atom_frame, c, atoms_path) for c in "xyz"])
    if dim == 2 and np.any(xyz[:, 2] != 0):
        _fail(atoms_path, f"timestep {ts}: a 2D run must have z = 0 for every atom")
    xy, xz, yz = atom_frame["tilt"]
    if dim == 2 and (xz or yz):
        _fail(atoms_path, f"timestep {ts}: the box has an xz or yz tilt ({xz:g}, {yz:g}); a 2D run "
                          f"shears in xy only")
    if dim == 3 and n > 1 and not np.any(xyz[:, 2]) and xy and not xz:
        _fail(atoms_path, f"timestep {ts}: every atom has z = 0 and the box is tilted in xy: a 2D run "
                          f"(leave --dim out, or give --dim 2)")
    position = (xyz - atom_frame["box_lo"])[:, :dim]
    radius = _column(atom_frame, "radius", atoms_path)
    box_lengths = np.asarray(atom_frame["box_lengths"][:dim], float)
    # checked before the contact search, which assumes finite numbers
    if not (np.all(np.isfinite(box_lengths)) and np.all(box_lengths > 0)
            and np.all(np.isfinite(atom_frame["tilt"]))):
        _fail(atoms_path, f"timestep {ts}: the box {atom_frame['box_lengths'].tolist()}, tilt "
                          f"{atom_frame['tilt'].tolist()} is not finite and positive")
    bad = np.flatnonzero(~np.all(np.isfinite(position), axis=1) | ~np.isfinite(radius) | ~(radius > 0))
    if bad.size:
        _fail(atoms_path, f"timestep {ts}: atom {int(bad[0]) + 1}: position {xyz[bad[0]].tolist()}, radius "
                          f"{radius[bad[0]]!r}: expected finite numbers and a radius > 0")
    box_tilt = float(atom_frame["tilt"][tilt_axis])
    if not np.isclose(box_tilt, steps["tilt"][row], rtol=1e-12, atol=1e-12 * box_lengths[0]):
        _fail(atoms_path, f"timestep {ts}: box tilt {box_tilt} differs from steps table "
                          f"{steps['tilt'][row]}")

    cols = pair_frame["columns"]
    if len(cols) not in (6, 10):
        _fail(contacts_path, f"timestep {ts}: expected 6 columns (patom1 patom2 dist dx dy dz) "
                             f"or 10 (... fn ftx fty ftz, from dem.lmp), found {len(cols)}")
    forces = len(cols) == 10
    if gap is not None and forces:
        _fail(contacts_path, f"timestep {ts}: a DEM dump (with forces) keeps its own contacts; "
                             f"the gap rule applies to AQS dumps")
    data = pair_frame["data"]
    if gap is not None:     # contacts from the positions; the pair list is not used
        data = data[:0]
    ids = data[:, :2]
    bad = np.flatnonzero(~np.all((ids >= 1) & (ids <= n) & (ids == np.round(ids)), axis=1))
    if bad.size:      # out of range, fractional or NaN: checked before the cast to integers
        _fail(contacts_path, f"timestep {ts}: pair {int(bad[0])}: atom ids {ids[bad[0]].tolist()} "
                             f"are not integers in 1..{n}")
    a = ids[:, 0].astype(np.int64) - 1
    b = ids[:, 1].astype(np.int64) - 1
    dist = data[:, 2]
    branch = -data[:, 3:3 + dim]  # LAMMPS gives x_i - x_j; branch is i -> j
    reach = radius[a] + radius[b]
    keep = reach - dist > overlap_min * reach
    a, b, branch = a[keep], b[keep], branch[keep]
    if gap is not None:
        check_search_input(position, radius, box_lengths, box_tilt, gap, f"{atoms_path}: timestep {ts}")
        pairs, branch = gap_contacts(position, radius, box_lengths, box_tilt, gap)
        a, b = pairs[:, 0].copy(), pairs[:, 1].copy()
    if forces:
        # dem.lmp: fn (> 0 repulsive) and the tangential force on patom1, lab frame;
        # on the other particle of a swapped pair the tangential force is -ft
        fn = data[keep, 6]
        ft = data[keep, 7:7 + dim].copy()
    swap = a > b
    a[swap], b[swap] = b[swap].copy(), a[swap].copy()
    branch[swap] *= -1
    order = np.lexsort((b, a))
    contacts = np.column_stack([a, b])[order]
    branch = branch[order]
    extra = {}
    if forces:
        ft[swap] *= -1
        extra = {"force_normal": fn[order], "force_tangential": ft[order]}

    if gap is None:        # the pair list is the contacts dump's: checked against the positions here,
        probe = Frame(strain=0.0, box_lengths=box_lengths, box_tilt=box_tilt,   # naming the dumps
                      position=wrap_positions(position, box_lengths, box_tilt), radius=radius,
                      contacts=contacts, branch=branch)
        validate_frame(probe, dim, f"{contacts_path}: timestep {ts} (with the atoms of {atoms_path})",
                       0.0)
    p = {c: float(steps[c][row]) for c in ("pxx", "pyy", "pzz", "pxy", "pxz", "pyz")}
    if dim == 3:
        ptensor = np.array([[p["pxx"], p["pxy"], p["pxz"]],
                            [p["pxy"], p["pyy"], p["pyz"]],
                            [p["pxz"], p["pyz"], p["pzz"]]])
    else:
        ptensor = np.array([[p["pxx"], p["pxy"]], [p["pxy"], p["pyy"]]])
    attrs = {
        "pressure": float(np.trace(ptensor) / dim),
        "pressure_tensor": ptensor,
        "fnorm": float(steps["fnorm"][row]),
        "min_iterations": int(steps["iterations"][row]),
        "timestep": int(ts),
    }
    if "fire_retry" in steps:    # 0 converged, 1 after a FIRE retry, 2 not converged (kept)
        attrs["min_retry"] = int(steps["fire_retry"][row])
    return Frame(strain=float(steps["strain"][row]), box_lengths=box_lengths, box_tilt=box_tilt,
                 position=position, radius=radius, contacts=contacts, branch=branch,
                 energy=float(steps["energy"][row]), attrs=attrs, **extra)
