"""Configurations from other codes into contact networks: HOOMD-blue GSD files, LAMMPS
data and dump files, XYZ and whatever else MDAnalysis reads, with contacts by the gap
rule (``python -m analysis import``).

The cells accepted are the sheared cells of this package (Lees-Edwards, docs/file_format.md):
the lattice vectors a = (Lx, 0, 0), b = (0, Ly, 0), c = (t, 0, Lz) in 3D (t: the xz tilt)
and a = (Lx, 0), b = (t, Ly) in 2D (t: the xy tilt).  Any other tilt is refused.

* GSD: the box is read from the file with the ``gsd`` library. HOOMD's tilt factors are
  fractions of the box lengths, so t = xz Lz (3D) or xy Ly (2D). MDAnalysis's own GSD
  box takes the arc-cosines of the tilt factors as angles, which is exact only for an
  unsheared box, so it is not used. The dimension comes from ``configuration.dimensions``.
* LAMMPS dump files: the radius comes from the dump's ``radius`` or ``diameter`` column
  (or the one named by ``--radius-column``), frame by frame.
* LAMMPS data files: the atom style is read from the "Atoms # STYLE" line write_data
  writes (or given as columns, ``--atom-style``); with a diameter column (atom_style
  sphere) the radii are read from it.
* Every other format: the box is MDAnalysis's triclinic matrix. Entries that must vanish
  may be nonzero by rounding (MDAnalysis keeps the box in single precision); they are
  accepted up to 1e-5 of the box lengths.

MDAnalysis holds positions in single precision: positions are exact to ~1e-7 of the box
(the gap rule at h_c = 1e-5 is unaffected). The package's own LAMMPS dumps are imported
in double precision by ``import-lammps``.
"""

from pathlib import Path

import numpy as np

from analysis.io import checks
from analysis.io.arrays import make_network, network_frame
from analysis.io.network import NetworkFormatError, write_network
from analysis.io.paths import check_inputs, check_outputs, input_file

# file extension -> MDAnalysis format name
FORMATS = {".gsd": "GSD", ".data": "DATA", ".lmp": "DATA", ".dump": "LAMMPSDUMP",
           ".lammpstrj": "LAMMPSDUMP", ".xyz": "XYZ", ".pdb": "PDB", ".gro": "GRO"}
ZERO_TILT = 1e-5          # |entry| / box length below which a tilt entry counts as 0


def _fail(path, message):
    raise NetworkFormatError(f"{path}: {message}")


def file_format(path, fmt=None):
    """The MDAnalysis format name of ``path``: ``fmt`` if given, else from the extension."""
    if fmt:
        return fmt.upper()
    ext = Path(path).suffix.lower()
    if ext not in FORMATS:
        _fail(path, f"format unknown from the extension {ext!r}: give --format (one of "
                    f"{sorted(set(FORMATS.values()))} or any MDAnalysis format)")
    return FORMATS[ext]


# the Atoms columns of the LAMMPS atom styles a granular data file is written in (LAMMPS
# read_data docs); "Atoms # sphere" in a file written by write_data names its style
DATA_STYLES = {"sphere": "id type diameter density x y z", "atomic": "id type x y z",
               "bond": "id resid type x y z", "molecular": "id resid type x y z",
               "charge": "id type charge x y z", "full": "id resid type charge x y z"}


def data_style(path):
    """The atom style named by the "Atoms # STYLE" line of a LAMMPS data file (or None)."""
    with open(path, errors="replace") as fh:
        for line in fh:
            if line.strip().startswith("Atoms"):
                _, _, comment = line.partition("#")
                return comment.strip().split()[0] if comment.strip() else None
    return None


def data_diameters(path, columns):
    """Per-atom diameters of a LAMMPS data file whose Atoms columns include 'diameter',
    in atom-ID order (the order MDAnalysis keeps)."""
    names = columns.split()
    rows, inside = [], False
    with open(path, errors="replace") as fh:
        for line in fh:
            text = line.split("#")[0].strip()
            if line.strip().startswith("Atoms"):
                inside = True
                continue
            if inside and text and text[0].isalpha():        # the next section
                break
            if inside and text:
                rows.append(text.split())
    try:
        ids = np.array([int(r[names.index("id")]) for r in rows])
        diameter = np.array([float(r[names.index("diameter")]) for r in rows])
    except (ValueError, IndexError):
        _fail(path, f"its Atoms section does not have the columns {columns!r}")
    return diameter[np.argsort(ids, kind="stable")]


def dump_radii(path, column=None):
    """Per-frame radii of a LAMMPS dump custom file from its ``radius`` or ``diameter``
    column (or ``column``), in atom-ID order (the order MDAnalysis keeps); None when the
    dump has neither.  Every frame is read by the package's own dump reader, so a damaged
    dump is named by its line and timestep before MDAnalysis reads it."""
    from analysis.io.lammps_dump import iter_dump
    out = []
    for frame in iter_dump(path):
        names = frame["columns"]
        ids = frame["data"][:, names.index("id")] if "id" in names else None
        _check_unique_ids(ids, path, f"timestep {frame['timestep']}")
        name = column or next((c for c in ("radius", "diameter") if c in names), None)
        if name is None:
            out = None
            continue
        if name not in names or ids is None:
            _fail(path, f"the dump has no column {name if ids is not None else 'id'!r} "
                        f"(its columns: {' '.join(names)})")
        order = np.argsort(ids, kind="stable")
        r = frame["data"][order, names.index(name)]
        if out is not None:
            out.append(0.5 * r if name == "diameter" else r)
    return out


def _check_unique_ids(ids, path, where=None):
    """Each atom id once: a repeated id is two records of one particle, or a merge gone wrong."""
    if ids is None or not len(ids):
        return
    values, counts = np.unique(np.asarray(ids), return_counts=True)
    if np.any(counts > 1):
        _fail(path, f"{where + ': ' if where else ''}atom id {values[np.argmax(counts > 1)]:g} appears "
                    f"{int(counts.max())} times: each atom once")


def _universe(path, fmt, atom_style):
    import warnings

    import MDAnalysis as mda
    kwargs = {"atom_style": atom_style} if fmt == "DATA" and atom_style else {}
    try:
        with warnings.catch_warnings():      # guessed masses, no time step: not ours to fix
            warnings.simplefilter("ignore")
            return mda.Universe(str(path), format=fmt, topology_format=fmt, **kwargs)
    except Exception as err:   # MDAnalysis raises many types for an unreadable file
        _fail(path, f"not a {fmt} file MDAnalysis can read ({_first_line(err)})")


def _first_line(err):
    text = str(err).strip()
    return (text.splitlines()[0] if text else type(err).__name__)[:200]


def _read_frame(u, k, path, fmt):
    """Frame k of the trajectory: MDAnalysis reads a frame when asked for it, so damage
    past the first frame is met here."""
    import warnings
    try:
        with warnings.catch_warnings():      # "no dt information": strains are set by us
            warnings.simplefilter("ignore")
            return u.trajectory[k]
    except Exception as err:   # as in _universe: many types
        _fail(path, f"frame {k} is not a {fmt} frame MDAnalysis can read ({_first_line(err)})")


def gsd_box(path, index):
    """(box_lengths (3,), tilts xy, xz, yz as displacements, dimensions) of one GSD frame."""
    import gsd.hoomd
    with gsd.hoomd.open(str(path), "r") as traj:
        c = traj[index].configuration
        lx, ly, lz, xy, xz, yz = (float(v) for v in c.box)
        return np.array([lx, ly, lz]), (xy * ly, xz * lz, yz * lz), int(c.dimensions)


def matrix_box(matrix):
    """(box_lengths (3,), tilts xy, xz, yz) of a triclinic matrix (rows a, b, c); refuses a
    cell whose a is not along x or whose b is not in the xy plane."""
    m = np.asarray(matrix, float)
    lengths = np.array([m[0, 0], m[1, 1], m[2, 2]])
    scale = float(np.max(np.abs(lengths)))
    if abs(m[0, 1]) > ZERO_TILT * scale or abs(m[0, 2]) > ZERO_TILT * scale or abs(m[1, 2]) > ZERO_TILT * scale:
        raise ValueError("its first vector is not along x or its second not in the xy plane")
    return lengths, (m[1, 0], m[2, 0], m[2, 1])


def sheared_cell(lengths, tilts, dim, where):
    """(box_lengths (dim,), box_tilt) of this package's convention, or a one-line refusal."""
    xy, xz, yz = tilts
    if dim == 3:
        bad = [(name, t, L) for name, t, L in (("xy", xy, lengths[1]), ("yz", yz, lengths[2]))
               if abs(t) > ZERO_TILT * L]
        shear = xz
    else:                   # a 2D cell has no z tilts (a 2D run's xz, yz stay 0)
        scale = max(abs(lengths[0]), abs(lengths[1]))
        bad = [(name, t, scale) for name, t in (("xz", xz), ("yz", yz)) if abs(t) > ZERO_TILT * scale]
        shear = xy
    if bad:
        name, t, L = bad[0]
        raise NetworkFormatError(f"{where}: the cell has an {name} tilt of {t:.6g} (box length {L:.6g}); "
                                 f"only the {'xz' if dim == 3 else 'xy'} tilt of simple shear is supported "
                                 f"(Lees-Edwards, docs/file_format.md)")
    if not np.all(np.asarray(lengths[:dim]) > 0):
        raise NetworkFormatError(f"{where}: box lengths {list(lengths[:dim])}: expected > 0 (a periodic box)")
    return np.asarray(lengths[:dim], float), float(shear)


def parse_radius(text):
    """--radius: one number (every particle), or TYPE:R,TYPE:R,... (per particle type)."""
    if text is None:
        return None
    if ":" not in text:
        return checks.finite(text, "--radius")
    table = {}
    for item in text.split(","):
        name, sep, value = item.partition(":")
        if not sep or not name.strip():
            raise checks.OptionError("--radius", text, "R, or TYPE:R,TYPE:R,... (e.g. 1:0.5,2:0.7)")
        table[name.strip()] = checks.finite(value, "--radius")
    return table


def _radii(u, radius, path, atom_style=None):
    if radius is None and atom_style and "diameter" in atom_style.split():
        r = 0.5 * data_diameters(path, atom_style)
        if r.size != u.atoms.n_atoms:
            _fail(path, f"{r.size} diameters in the Atoms section, {u.atoms.n_atoms} atoms")
    elif radius is None:
        if not hasattr(u.atoms, "radii"):
            _fail(path, "the file has no particle radii (GSD diameter, a LAMMPS sphere data file): "
                        "give --radius R or --radius TYPE:R,...")
        r = np.asarray(u.atoms.radii, float)
    elif isinstance(radius, dict):
        types = np.asarray(u.atoms.types).astype(str)
        missing = sorted(set(types) - set(radius))
        if missing:
            _fail(path, f"particle types {missing[:5]} have no radius in --radius (it has {sorted(radius)})")
        r = np.array([radius[t] for t in types], float)
    else:
        r = np.full(u.atoms.n_atoms, float(radius))
    if not np.all(np.isfinite(r) & (r > 0)):
        k = int(np.flatnonzero(~(np.isfinite(r) & (r > 0)))[0])
        _fail(path, f"particle {k} has radius {r[k]}: expected a positive number")
    return r


def parse_box(text, tilt=0.0):
    """--box LX,LY (2D) or LX,LY,LZ (3D), with --box-tilt T (the shear tilt: xy in 2D, xz
    in 3D) -> (lengths (3,), tilts (xy, xz, yz), dim): the cell of a file that has none."""
    if text is None:
        return None
    expected = "LX,LY (2D) or LX,LY,LZ (3D): box lengths > 0"
    parts = text.split(",")
    if len(parts) not in (2, 3):
        raise checks.OptionError("--box", text, expected)
    lengths = [checks.finite(v, "--box") for v in parts]
    if min(lengths) <= 0:
        raise checks.OptionError("--box", text, expected)
    tilt = checks.finite(tilt, "--box-tilt")
    dim = len(lengths)
    tilts = (tilt, 0.0, 0.0) if dim == 2 else (0.0, tilt, 0.0)
    return np.array(lengths + [1.0] * (3 - dim)), tilts, dim


def _matrix_cell(matrix, where):
    """(lengths, tilts, None) of a cell matrix (rows a, b, c), or the one-line refusal."""
    try:
        lengths, tilts = matrix_box(matrix)
    except ValueError as err:
        raise NetworkFormatError(f"{where}: {err}: not a sheared cell of this package "
                                 f"(docs/file_format.md)") from None
    return lengths, tilts, None


class _MDAnalysisFrames:
    """Frames of any format MDAnalysis reads: (positions, radii, cell or None)."""

    def __init__(self, path, fmt, atom_style, radius, radius_column):
        if fmt == "DATA" and atom_style is None:
            style = data_style(path)
            atom_style = DATA_STYLES.get(style)
            if style and atom_style is None:
                _fail(path, f"atom style {style!r}: give its Atoms columns with --atom-style")
        if fmt == "DATA":
            check_data_count(path)
        self.path, self.fmt = path, fmt
        if radius_column and fmt != "LAMMPSDUMP":
            _fail(path, f"--radius-column reads a LAMMPS dump's column; this is a {fmt} file")
        radii = dump_radii(path, radius_column) if fmt == "LAMMPSDUMP" else None   # also checks the dump
        self.u = _universe(path, fmt, atom_style)
        self.n_frames = len(self.u.trajectory)
        _check_unique_ids(getattr(self.u.atoms, "ids", None), path)
        self.per_frame = radii if radius is None else None
        self.radius = (_radii(self.u, radius, path, atom_style if fmt == "DATA" else None)
                       if self.per_frame is None else None)

    def frame(self, k):
        ts = _read_frame(self.u, k, self.path, self.fmt)
        if self.fmt == "GSD":
            cell = gsd_box(self.path, k)
        elif ts.dimensions is None:
            cell = None
        else:
            cell = _matrix_cell(ts.triclinic_dimensions, f"{self.path}: frame {k}")
        with np.errstate(invalid="ignore", over="ignore"):   # a NaN is named by network_frame
            position = np.asarray(ts.positions, float)
        radii = self.per_frame[k] if self.per_frame is not None else self.radius
        return position, radii, cell


class _XYZFrames:
    """Frames of an XYZ file (plain or extended), read in double precision."""

    def __init__(self, path, radius):
        from analysis.io.xyz import read_xyz
        self.path, self.frames, self.radius = path, read_xyz(path), radius
        self.n_frames = len(self.frames)

    def frame(self, k):
        f = self.frames[k]
        where = f"{self.path}: frame {k}"
        if isinstance(self.radius, dict):
            missing = sorted(set(f.species) - set(self.radius))
            if missing:
                _fail(self.path, f"particle types {missing[:5]} have no radius in --radius "
                                 f"(it has {sorted(self.radius)})")
            radii = np.array([self.radius[t] for t in f.species], float)
        elif self.radius is not None:
            radii = np.full(len(f.position), float(self.radius))
        elif f.radius is not None:
            radii = f.radius
        else:
            _fail(self.path, "the file has no particle radii (an extended-XYZ radius or diameter "
                             "column): give --radius R or --radius TYPE:R,...")
        cell = None if f.cell is None else _matrix_cell(f.cell, f"{where}: Lattice")
        return f.position, radii, cell


def import_file(path, output, frames="all", attrs=None, radius=None, box=None, box_tilt=0.0, progress=None,
                **options):
    """``python -m analysis import``: :func:`read_configurations` of ``path`` (``frames``:
    all, last or K,K,...; ``radius`` and ``box`` as text, :func:`parse_radius`,
    :func:`parse_box`; ``options``: its other arguments) written to the network file
    ``output`` with ``attrs`` among its root attributes; returns the Network."""
    check_inputs(path)
    check_outputs([output], [path])
    indices = None if frames in (None, "all") else checks.frame_list(frames)
    net = read_configurations(path, frames=indices, radius=parse_radius(radius), box=parse_box(box, box_tilt),
                              progress=progress, **options)
    net.attrs.update(attrs or {})
    write_network(output, net)
    return net


def read_configurations(path, fmt=None, frames=None, dim=None, radius=None, gap=1e-5,
                        strain_step=None, atom_style=None, radius_column=None, box=None, progress=None):
    """A validated Network of the configurations in ``path`` (frames: indices, default all;
    radius: None (the file's), a number or {type: R}; ``radius_column``: a LAMMPS dump's
    column to read it from (default its ``radius`` or ``diameter``); strain of frame k:
    k * strain_step, or, without it, the cell's shear tilt over its height; ``box``: the
    cell (:func:`parse_box`) of a file that has none, e.g. plain XYZ); ``progress``: a
    wrapper of the list of frame indices (a progress bar), applied as they are read)."""
    input_file(path)
    fmt = file_format(path, fmt)
    gap = checks.gap(gap, "gap")
    if radius is not None and radius_column:
        raise checks.OptionError("--radius-column", radius_column, "no --radius with it",
                                 "--radius and --radius-column are two sources of the radii: give one")
    if strain_step is not None and not checks.finite(strain_step, "--strain-step") > 0:
        raise checks.OptionError("--strain-step", strain_step, "a strain step > 0")
    if fmt == "LAMMPSDUMP" and strain_step is not None:
        refuse_workflow_dump(path)          # its frames are not one per strain step
    source = _XYZFrames(path, radius) if fmt == "XYZ" else _MDAnalysisFrames(path, fmt, atom_style, radius,
                                                                            radius_column)
    n_frames = source.n_frames
    indices = list(range(n_frames)) if frames is None else [k + n_frames if k < 0 else k for k in frames]
    bad = [k for k in indices if not 0 <= k < n_frames]
    if bad:
        _fail(path, f"frame {bad[0]} requested; the file has frames 0..{n_frames - 1}")
    if len(set(indices)) != len(indices):
        twice = next(k for k in indices if indices.count(k) > 1)
        raise checks.OptionError("--frames", ",".join(map(str, frames)), "each frame once",
                                 f"--frames: frame {twice} is asked for twice")
    if indices != sorted(indices):
        raise checks.OptionError("--frames", ",".join(map(str, frames)), "frames in increasing order")
    out = []
    for k in (progress or iter)(indices):
        where = f"{path}: frame {k}"
        position, radii, cell = source.frame(k)
        if cell is None and box is None:
            _fail(path, f"frame {k} has no periodic box: give it with --box LX,LY[,LZ] "
                        f"[--box-tilt T] (or use a format that stores one, e.g. extended XYZ's Lattice=)")
        if cell is not None and box is not None:
            _fail(path, f"frame {k} has its own periodic box; --box is for files without one")
        lengths, tilts, file_dim = cell if cell is not None else box
        d = dim or file_dim or (2 if np.ptp(position[:, 2]) == 0 else 3)
        if d == 2 and position.shape[1] > 2 and np.ptp(position[:, 2]) > 0:
            _fail(path, f"frame {k}: the particles' z spans {np.ptp(position[:, 2]):.6g}: not a 2D "
                        f"configuration (--dim 2 would drop z); leave --dim out or give --dim 3")
        box_lengths, tilt = sheared_cell(lengths, tilts, d, where)
        height = box_lengths[-1]
        strain = k * strain_step if strain_step is not None else tilt / height
        out.append(network_frame(position[:, :d], radii, box_lengths, tilt, gap=gap, strain=strain, where=where))
    strains = [f.strain for f in out]
    if strain_step is None and np.any(np.diff(strains) < 0):
        if fmt == "LAMMPSDUMP":
            refuse_workflow_dump(path)
        _fail(path, "the cells' shear (tilt / height) does not grow from frame to frame (a Lees-Edwards "
                    "cell flips its tilt): give --strain-step, the strain between frames")
    return make_network(out, gap=gap, source=f"{fmt} file", source_file=str(path),
                        source_frames=np.asarray(indices, np.int64))


STEPS_HEADER = "# k timestep strain"


def refuse_workflow_dump(path):
    """Refuse the workflow's own AQS dump (steps.txt beside it) where ``import`` would give
    its frames wrong strains: it holds frames before and after each minimisation, and only
    steps.txt says which frame is which strain, as ``import-lammps`` reads it."""
    steps = Path(path).with_name("steps.txt")
    try:
        with open(steps) as fh:
            ours = fh.readline().startswith(STEPS_HEADER)
    except OSError:
        return
    if ours:
        _fail(path, f"a dump of the workflow's AQS run: its frames are not one per strain step "
                    f"(steps.txt beside it says which is which): import it with `import-lammps` "
                    f"(docs/command_line.md)")


def check_data_count(path):
    """A LAMMPS data file's header count ('N atoms') equals the rows of its Atoms section."""
    announced, rows, inside = None, 0, False
    with open(path, errors="replace") as fh:
        for line in fh:
            text = line.split("#")[0].strip()
            parts = text.split()
            if announced is None and len(parts) == 2 and parts[1] == "atoms" and parts[0].isdigit():
                announced = int(parts[0])
            elif line.strip().startswith("Atoms"):
                inside = True
            elif inside and text and text[0].isalpha():
                break
            elif inside and text:
                rows += 1
    if announced is not None and rows and rows != announced:
        _fail(path, f"its header says {announced} atoms; its Atoms section holds {rows}")
