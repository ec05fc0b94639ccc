"""The contact-network file: data model, validation, reading and writing.

HDF5 layout (version 1; docs/file_format.md):

    /                 attrs: format="shearjam-network", version=1, dim, + metadata
    /frames/<k>/      attrs: strain, box_lengths (dim,), box_tilt, energy, [pressure, ...]
        position  float64 (N, dim)     radius float64 (N,)
        contacts  int64 (C, 2), i < j  branch float64 (C, dim): centre i -> centre j
        [force_normal float64 (C,)]    [force_tangential float64 (C, dim)]

Sign convention: n = branch/|branch| points from i to j; the force on i from j is
F_ij = -f_n n + f_t, with f_n >= 0 (repulsive) and f_t perpendicular to n.

Every file is validated on read; a bad file raises :class:`NetworkFormatError`
whose message names the file, the field and what was expected.
"""

import contextlib
from dataclasses import dataclass, field, replace

import h5py
import numpy as np

from analysis.io.geometry import box_matrix, image_shift, wrap_positions
from analysis.io.hdf5_output import hdf5_output
from analysis.io.paths import input_file

FORMAT = "shearjam-network"
VERSION = 1

# Branch vectors must equal x_j - x_i plus a lattice vector to this accuracy
# (in units of the box edge), and be no longer than r_i + r_j by more than this
# relative amount: both far above float64 round-off of dumped coordinates.
LATTICE_TOLERANCE = 1e-8
CONTACT_TOLERANCE = 1e-6
# Data that came in single precision (float32 MD output) is checked to its own round-off:
# both tolerances become at least PRECISION_MARGIN * eps of the input (positions in the
# box are exact to eps of a box length; a branch vector, a difference of two, to 2 eps).
FLOAT64_EPS = float(np.finfo(np.float64).eps)
PRECISION_MARGIN = 16
# A stored contact force may miss f_n >= 0 by this much of its own size (LAMMPS writes
# %.17g; a force projected in float64 is off by ~1e-16), and f_t . n = 0 by
# PERPENDICULAR_TOLERANCE: LAMMPS's granular Mindlin force, as compute pair/local reports
# it, keeps a component along n of up to 5e-5 |F_c| (measured on the DEM tests' frames);
# a force written in the wrong frame or with f_n and f_t mixed up is off by order one.
FORCE_TOLERANCE = 1e-9
PERPENDICULAR_TOLERANCE = 1e-3


class NetworkFormatError(ValueError):
    """A network file (or an in-memory frame) does not follow the format."""


@dataclass
class Frame:
    """One strain step of a contact network."""

    strain: float
    box_lengths: np.ndarray
    box_tilt: float
    position: np.ndarray
    radius: np.ndarray
    contacts: np.ndarray
    branch: np.ndarray
    energy: float = float("nan")
    force_normal: np.ndarray | None = None
    force_tangential: np.ndarray | None = None
    attrs: dict = field(default_factory=dict)  # further per-frame metadata
    # relative precision of the input the frame came from (float32: 1.2e-7); stored as the
    # frame attribute 'precision' when coarser than float64, and the checks' tolerance
    precision: float = FLOAT64_EPS

    @property
    def dim(self):
        return self.position.shape[1]

    @property
    def n_particles(self):
        return self.position.shape[0]

    @property
    def n_contacts(self):
        return self.contacts.shape[0]

    @property
    def volume(self):
        return float(np.prod(self.box_lengths))

    @property
    def box(self):
        return box_matrix(self.box_lengths, self.box_tilt)


@dataclass
class Network:
    """A contact network: global metadata and frames in strain order."""

    dim: int
    frames: list
    attrs: dict = field(default_factory=dict)


def _fail(where, message):
    raise NetworkFormatError(f"{where}: {message}")


def _check_array(where, name, value, dtype_kind, shape):
    """Shape, dtype and finiteness of one dataset; ``shape`` entries None = any."""
    arr = np.asarray(value)
    kinds = {"f": "float64", "i": "int64"}
    if arr.dtype.kind != dtype_kind and not (dtype_kind == "f" and arr.dtype.kind == "i"):
        _fail(where, f"'{name}' has dtype {arr.dtype}, expected {kinds[dtype_kind]}")
    if arr.ndim != len(shape) or any(s is not None and s != a for s, a in zip(shape, arr.shape)):
        want = "(" + ", ".join("any" if s is None else str(s) for s in shape) + ")"
        _fail(where, f"'{name}' has shape {arr.shape}, expected {want}")
    if dtype_kind == "f" and arr.size and not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        _fail(where, f"'{name}' has a non-finite value (NaN or inf) at index {tuple(int(x) for x in bad)}")


def contact_gap(attrs, where="network"):
    """The gap h_c of a network's contact rule (root attribute ``contact_gap``; 0 when
    absent): contacts may be apart by up to (R_i + R_j) h_c."""
    value = attrs.get("contact_gap", 0.0)
    gap = float(value) if is_number(value) else float("nan")
    if not np.isfinite(gap) or gap < 0:
        _fail(where, f"root attribute 'contact_gap' = {value!r}, expected a number >= 0")
    return gap


def is_number(value):
    """A real number stored as one (not a string that reads as one, not a bool)."""
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(value, (bool, np.bool_))


def check_not_empty(n_particles, where):
    """A frame has at least one particle (one rule for files, arrays and every command)."""
    if n_particles == 0:
        _fail(where, "'position' holds no particle (N = 0): a frame needs at least one")


def precision_of(*arrays):
    """The coarsest relative precision among the float arrays given (float64's for
    integers and Python numbers): what their values can be trusted to."""
    eps = [float(np.finfo(a.dtype).eps) for a in arrays
           if isinstance(a, np.ndarray) and a.dtype.kind == "f"]
    return max([FLOAT64_EPS, *eps])


def validate_frame(frame, dim, where="frame", gap=0.0):
    """Check one frame for consistency; raise NetworkFormatError naming the field.
    ``gap``: the contact rule's h_c (a contact's |branch| may reach (R_i + R_j)(1 + h_c))."""
    if frame.position.ndim != 2 or frame.position.shape[1] != dim:
        _fail(where, f"'position' has shape {np.shape(frame.position)}, expected (N, {dim})")
    n = frame.position.shape[0]
    check_not_empty(n, where)
    _check_array(where, "position", frame.position, "f", (n, dim))
    _check_array(where, "radius", frame.radius, "f", (n,))
    if n and np.any(frame.radius <= 0):
        _fail(where, f"'radius' must be > 0 (particle {int(np.argmin(frame.radius))})")
    lengths = np.asarray(frame.box_lengths, float)
    if lengths.shape != (dim,) or not np.all(np.isfinite(lengths)) or np.any(lengths <= 0):
        _fail(where, f"attribute 'box_lengths' = {frame.box_lengths!r}, expected {dim} positive floats")
    if not np.isfinite(frame.box_tilt):
        _fail(where, f"attribute 'box_tilt' = {frame.box_tilt!r}, expected a finite float")
    if not np.isfinite(frame.strain):
        _fail(where, f"attribute 'strain' = {frame.strain!r}, expected a finite float")
    _check_array(where, "contacts", frame.contacts, "i", (None, 2))
    c = frame.contacts.shape[0]
    _check_array(where, "branch", frame.branch, "f", (c, dim))
    if frame.force_normal is not None:
        _check_array(where, "force_normal", frame.force_normal, "f", (c,))
    if frame.force_tangential is not None:
        _check_array(where, "force_tangential", frame.force_tangential, "f", (c, dim))
    if c == 0:
        return
    i, j = frame.contacts[:, 0], frame.contacts[:, 1]
    bad = np.flatnonzero((i < 0) | (j < 0) | (i >= n) | (j >= n))
    if bad.size:
        k = int(bad[0])
        _fail(where, f"contact {k} = ({int(i[k])}, {int(j[k])}): index out of range [0, {n})")
    bad = np.flatnonzero(i == j)
    if bad.size:
        _fail(where, f"contact {int(bad[0])} joins particle {int(i[bad[0]])} to itself (i == j)")
    bad = np.flatnonzero(i > j)
    if bad.size:
        k = int(bad[0])
        _fail(where, f"contact {k} = ({int(i[k])}, {int(j[k])}): expected i < j")
    key = i.astype(np.int64) * n + j
    uniq, first, counts = np.unique(key, return_index=True, return_counts=True)
    if np.any(counts > 1):
        k = int(np.flatnonzero(key == uniq[np.argmax(counts > 1)])[1])
        _fail(where, f"contact {k} = ({int(i[k])}, {int(j[k])}) is listed more than once")
    # branch = x_j - x_i + H n for an integer image vector n
    sep = frame.position[j] - frame.position[i]
    shift = image_shift(frame.branch, sep, frame.box_lengths, frame.box_tilt)
    off = np.abs(shift - np.round(shift)).max(axis=1)
    lattice_tolerance = max(LATTICE_TOLERANCE, PRECISION_MARGIN * frame.precision)
    bad = np.flatnonzero(off > lattice_tolerance)
    if bad.size:
        k = int(bad[0])
        _fail(where, f"contact {k} = ({int(i[k])}, {int(j[k])}): 'branch' {frame.branch[k].tolist()} is not "
                     f"x_j - x_i through any periodic (Lees-Edwards) image of the box "
                     f"(off by {off[k]:.3g} box lengths)")
    length = np.linalg.norm(frame.branch, axis=1)
    bad = np.flatnonzero(length == 0)
    if bad.size:
        k = int(bad[0])
        _fail(where, f"contact {k} = ({int(i[k])}, {int(j[k])}): 'branch' is zero (the two centres "
                     f"coincide): a contact needs a direction")
    reach = ((frame.radius[i] + frame.radius[j]) * (1 + gap)
             * (1 + max(CONTACT_TOLERANCE, PRECISION_MARGIN * frame.precision)))
    bad = np.flatnonzero(length > reach)
    if bad.size:
        k = int(bad[0])
        rule = (f"(r_i + r_j)(1 + contact_gap {gap:g}) = "
                f"{(frame.radius[i[k]] + frame.radius[j[k]]) * (1 + gap):.9g}" if gap
                else f"r_i + r_j = {frame.radius[i[k]] + frame.radius[j[k]]:.9g}")
        _fail(where, f"contact {k} = ({int(i[k])}, {int(j[k])}): |branch| = {length[k]:.9g} "
                     f"exceeds {rule}: not in contact")
    _check_forces(frame, where, length)


def _check_forces(frame, where, length):
    """f_n >= 0 (repulsive) and f_t perpendicular to the branch, to FORCE_TOLERANCE and
    PERPENDICULAR_TOLERANCE of the contact's force."""
    fn, ft = frame.force_normal, frame.force_tangential
    if fn is None and ft is None:
        return
    fn = np.zeros(frame.n_contacts) if fn is None else np.asarray(fn, float)
    ft = np.zeros_like(frame.branch) if ft is None else np.asarray(ft, float)
    size = np.abs(fn) + np.linalg.norm(ft, axis=1)
    bad = np.flatnonzero(fn < -FORCE_TOLERANCE * size)
    if bad.size:
        k = int(bad[0])
        _fail(where, f"contact {k}: 'force_normal' = {fn[k]:.6g} < 0; f_n is the repulsive normal "
                     f"force (>= 0; the force on i from j is -f_n n + f_t)")
    along = np.abs(np.einsum("cd,cd->c", ft, frame.branch)) / length
    bad = np.flatnonzero(along > PERPENDICULAR_TOLERANCE * size)
    if bad.size:
        k = int(bad[0])
        _fail(where, f"contact {k}: 'force_tangential' has a component {along[k]:.6g} along the "
                     f"branch; f_t must be perpendicular to it (|f_t . n| <= {PERPENDICULAR_TOLERANCE:g} |F_c|)")


def _check_strain_order(strains, where):
    strains = np.asarray(strains, float)
    back = np.flatnonzero(np.diff(strains) < 0)
    if back.size:
        k = int(back[0]) + 1
        _fail(where, f"/frames/{k}: strain {strains[k]} is smaller than the previous frame's "
                     f"({strains[k-1]}): frames must be in strain order")


def validate_network(net, where="network"):
    if net.dim not in (2, 3):
        _fail(where, f"attribute 'dim' = {net.dim!r}, expected 2 or 3")
    if not net.frames:
        _fail(where, "no frames")
    gap = contact_gap(net.attrs, where)
    for k, frame in enumerate(net.frames):
        validate_frame(frame, net.dim, f"{where}: /frames/{k}", gap)
    _check_strain_order([f.strain for f in net.frames], where)


_FRAME_DATASETS = ("position", "radius", "contacts", "branch")
_FRAME_OPTIONAL = ("force_normal", "force_tangential")
_FRAME_ATTRS = ("strain", "box_lengths", "box_tilt")


def _attr_value(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.dtype.kind in "SO":
        return [x.decode() if isinstance(x, bytes) else x for x in v.tolist()]
    if isinstance(v, np.generic):
        return v.item()
    return v


def _open(path):
    where = str(path)
    input_file(path)                # a FIFO would block the open
    try:
        return h5py.File(path, "r"), where
    except (OSError, ValueError, TypeError) as err:
        _fail(where, f"cannot open as HDF5 ({err})")


@contextlib.contextmanager
def _links(where):
    """An HDF5 link that leads nowhere (a dangling soft or external link, a cycle) raises
    KeyError or RuntimeError inside h5py: one line naming the file instead."""
    try:
        yield
    except (KeyError, RuntimeError) as err:
        _fail(where, f"cannot read it ({' '.join(str(err).split())[:160]}): an HDF5 link that "
                     f"leads nowhere? (docs/file_format.md)")


def _root(h5, where):
    """(root attrs, dim, number of frames) of an open network file, validated."""
    attrs = {k: _attr_value(v) for k, v in h5.attrs.items()}
    if attrs.get("format") != FORMAT:
        _fail(where, f"root attribute 'format' = {attrs.get('format')!r}, expected {FORMAT!r}")
    if attrs.get("version") != VERSION:
        _fail(where, f"root attribute 'version' = {attrs.get('version')!r}, expected {VERSION}")
    dim = attrs.get("dim")
    if dim not in (2, 3):
        _fail(where, f"root attribute 'dim' = {dim!r}, expected 2 or 3")
    if "frames" not in h5 or not isinstance(h5["frames"], h5py.Group):
        _fail(where, "missing group '/frames'")
    keys = list(h5["frames"].keys())
    if not keys:
        _fail(where, "group '/frames' holds no frame")
    if sorted(keys) != sorted(str(k) for k in range(len(keys))):       # '00' is not frame 0
        _fail(where, f"'/frames' must hold groups named 0, 1, ..., {len(keys)-1}; found {sorted(keys)[:6]}")
    for k in keys:
        if not isinstance(h5["frames"][k], h5py.Group):
            _fail(where, f"'/frames/{k}' is a dataset, expected a group (one per frame)")
    return attrs, int(dim), len(keys)


def read_strains(path):
    """(dim, root attrs, strain of every frame) from the file's attributes alone, without
    reading any dataset: what a command needs to choose frames before it reads them."""
    h5, where = _open(path)
    with h5, _links(where):
        attrs, dim, n = _root(h5, where)
        contact_gap(attrs, where)
        strains = []
        for k in range(n):
            value = _attr_value(h5[f"frames/{k}"].attrs.get("strain"))
            if not is_number(value):
                _fail(f"{where}: /frames/{k}", f"attribute 'strain' = {value!r}, expected a float")
            strains.append(float(value))
    _check_strain_order(strains, where)
    return dim, attrs, np.array(strains)


def read_network(path, frames=None):
    """Read and validate a network file; ``frames`` selects frame indices (default all):
    only those frames' datasets are read."""
    h5, where = _open(path)
    with h5, _links(where):
        attrs, dim, n = _root(h5, where)
    out = list(iter_network(path, frames))
    if frames is None:
        _check_strain_order([f.strain for f in out], where)
    return Network(dim=dim, frames=out, attrs=attrs)


def iter_network(path, frames=None):
    """The frames of ``read_network`` one at a time, each validated as it is read: a
    command that handles frames in turn holds one (the pebble game of 10^6 discs over
    hundreds of frames).  The strain order is ``read_strains``'s check."""
    h5, where = _open(path)
    with h5, _links(where):
        attrs, dim, n = _root(h5, where)
        gap = contact_gap(attrs, where)
        for k in range(n) if frames is None else frames:
            if not 0 <= k < n:
                _fail(where, f"frame {k} requested; the file has frames 0..{n-1}")
            frame = _read_frame(h5[f"frames/{k}"], f"{where}: /frames/{k}", dim)
            validate_frame(frame, dim, f"{where}: /frames/{k}", gap)
            yield frame


def _number_attr(attrs, name, where):
    """Pop one numeric frame attribute (energy may be absent: NaN)."""
    value = attrs.pop(name, float("nan"))
    array = np.asarray(value)
    if array.dtype.kind not in "fiu" or array.size != 1:     # "0.1" stored as text is refused
        _fail(where, f"attribute '{name}' = {value!r}, expected one number")
    return float(array.reshape(()))


def _read_frame(g, where, dim):
    for name in _FRAME_DATASETS:
        if name not in g:
            _fail(where, f"missing dataset '{name}'")
        if not isinstance(g[name], h5py.Dataset):
            _fail(where, f"'{name}' is a group, expected a dataset")
    for name in _FRAME_ATTRS:
        if name not in g.attrs:
            _fail(where, f"missing attribute '{name}'")
    data, raw = {}, []
    for name in _FRAME_DATASETS + _FRAME_OPTIONAL:
        if name in g:
            arr = g[name][()]
            raw.append(arr)
            if name == "contacts":
                if arr.dtype.kind not in "iu":
                    _fail(where, f"'contacts' has dtype {arr.dtype}, expected int64")
                arr = arr.astype(np.int64)
            elif arr.dtype.kind not in "fi":
                _fail(where, f"'{name}' has dtype {arr.dtype}, expected float64")
            else:
                arr = arr.astype(np.float64)
            data[name] = arr
    attrs = {k: _attr_value(v) for k, v in g.attrs.items()}
    strain, box_tilt, energy = (_number_attr(attrs, name, where) for name in ("strain", "box_tilt", "energy"))
    stored = _number_attr(attrs, "precision", where)        # absent: NaN
    if not (np.isnan(stored) or 0 < stored < 1e-3):
        _fail(where, f"attribute 'precision' = {stored!r}, expected a relative precision in (0, 1e-3)")
    try:
        box_lengths = np.asarray(attrs.pop("box_lengths"), dtype=float).reshape(-1)
    except (TypeError, ValueError):
        _fail(where, f"attribute 'box_lengths' = {g.attrs['box_lengths']!r}, expected {dim} positive floats")
    if data["contacts"].ndim == 1 and data["contacts"].size == 0:
        data["contacts"] = data["contacts"].reshape(0, 2)
    if data["branch"].ndim == 1 and data["branch"].size == 0:
        data["branch"] = data["branch"].reshape(0, dim)
    precision = max(precision_of(*raw), 0.0 if np.isnan(stored) else stored)
    frame = Frame(strain=strain, box_lengths=box_lengths, box_tilt=box_tilt, energy=energy,
                  attrs=attrs, precision=precision, **data)
    _wrap(frame, where, dim)
    return frame


def _wrap(frame, where, dim):
    """Positions into the cell (docs/file_format.md: any periodic image is accepted and
    wrapped on read); a box or position that cannot be wrapped is left to validate_frame."""
    lengths = np.asarray(frame.box_lengths, float)
    pos = frame.position
    if (pos.ndim == 2 and pos.shape[1] == dim and pos.dtype.kind == "f" and np.all(np.isfinite(pos))
            and lengths.shape == (dim,) and np.all(np.isfinite(lengths)) and np.all(lengths > 0)
            and np.isfinite(frame.box_tilt)):
        frame.position = wrap_positions(pos, lengths, frame.box_tilt)


def write_network(path, net):
    """Validate and write ``net``; the file appears only when complete."""
    write_network_frames(path, net.dim, net.attrs, net.frames)


def write_network_frames(path, dim, attrs, frames):
    """Write a network from an iterable of frames, each validated as it comes and written
    before the next is read (an importer's stream: the memory of one frame); the file
    appears only when every frame is in, and a bad frame leaves nothing at ``path``.
    Returns the number of frames."""
    where = str(path)
    if dim not in (2, 3):
        _fail(where, f"attribute 'dim' = {dim!r}, expected 2 or 3")
    gap = contact_gap(attrs, where)
    n = 0
    with hdf5_output(path) as out:
        h5 = out.file
        h5.attrs["format"] = FORMAT
        h5.attrs["version"] = VERSION
        h5.attrs["dim"] = dim
        for k, v in attrs.items():
            if k not in ("format", "version", "dim"):
                h5.attrs[k] = v
        group = h5.create_group("frames")
        previous = None
        for k, f in enumerate(frames):
            # validated as it will be read: wrapped into the cell (a position too far
            # from the box to wrap to the contact tolerance fails here, not on read)
            f = replace(f)           # the caller's frame keeps its positions
            _wrap(f, where, dim)
            validate_frame(f, dim, f"{where}: /frames/{k}", gap)
            if previous is not None and f.strain < previous:
                _fail(where, f"/frames/{k}: strain {f.strain} is smaller than the previous "
                             f"frame's ({previous}): frames must be in strain order")
            previous = f.strain
            _write_frame(group.create_group(str(k)), f, dim)
            out.check()              # a full disk stops here, not frames later
            n += 1
        if not n:
            _fail(where, "no frames")
    return n


def _write_frame(g, f, dim):
    g.attrs["strain"] = float(f.strain)
    g.attrs["box_lengths"] = np.asarray(f.box_lengths, float)
    g.attrs["box_tilt"] = float(f.box_tilt)
    g.attrs["energy"] = float(f.energy)
    if f.precision > FLOAT64_EPS:
        g.attrs["precision"] = float(f.precision)
    for a, v in f.attrs.items():
        g.attrs[a] = v
    g.create_dataset("position", data=np.asarray(f.position, np.float64))   # wrapped above
    g.create_dataset("radius", data=np.asarray(f.radius, np.float64))
    g.create_dataset("contacts", data=np.asarray(f.contacts, np.int64).reshape(-1, 2))
    g.create_dataset("branch", data=np.asarray(f.branch, np.float64).reshape(-1, dim))
    for name in _FRAME_OPTIONAL:
        value = getattr(f, name)
        if value is not None:
            g.create_dataset(name, data=np.asarray(value, np.float64))
