"""The per-frame result files (forces, rigidity, backbone): one writer and one reader
for their common layout, and the typed result they read into.

Each keeps the network's frame layout: ``/frames/<k>/`` with attrs ``strain`` and
``network_frame``, and one group of results per frame (``forces``, ``rigidity`` or
``backbone``).  A file reads into a :class:`ResultFile` (its root attributes and its
frames); each frame is a :class:`ResultFrame` subclass of its kind
(``analysis.io.force_file.ForceFrame``, ...) whose datasets are attributes.
"""

from dataclasses import dataclass

import h5py
import numpy as np

from analysis.io.hdf5_output import hdf5_output
from analysis.io.network import NetworkFormatError
from analysis.io.paths import input_file


def write_frames_file(path, fmt, version, attrs, frames, group, fill):
    """Write ``frames`` (items (network_frame_index, strain, *rest); any iterable, read
    once: a generator's frames are written as they come) under a temporary name: root
    attrs, then per frame its group, filled by ``fill(h5_group, *rest)``.  Returns the
    number of frames."""
    n = 0
    with hdf5_output(path) as out:
        h5 = out.file
        h5.attrs.update({"format": fmt, "version": version, **attrs})
        frames_group = h5.create_group("frames")
        for k, (index, strain, *rest) in enumerate(frames):
            g = frames_group.create_group(str(k))
            g.attrs["strain"] = float(strain)
            g.attrs["network_frame"] = int(index)
            fill(g.create_group(group), *rest)
            out.check()
            n = k + 1
    return n


def _value(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v


@dataclass(frozen=True)
class ResultFrame:
    """One frame of a result file: its strain, the index of the network frame it was
    computed on, its result attributes (``attrs``) and datasets (``data``; the kinds'
    subclasses name each of them)."""

    strain: float
    network_frame: int
    attrs: dict
    data: dict

    # the datasets every frame of the kind holds, each with its shape in the symbols C
    # (contacts), N (particles), S (stored solutions), K (clusters), dim; checked on read
    REQUIRED = {"contacts": ("C", 2)}
    # the attributes every frame of the kind holds
    REQUIRED_ATTRS = ()

    @property
    def status(self):
        """The frame's status attribute (forces, backbone), None where the kind has none."""
        return self.attrs.get("status")

    @property
    def contacts(self):
        """(C, 2) the network frame's contacts."""
        return self.data["contacts"]


def dataset(name, doc=""):
    """A read-only attribute of a ResultFrame subclass for the dataset ``name``."""
    return property(lambda self: self.data[name], doc=doc or name)


@dataclass(frozen=True)
class ResultFile:
    """A result file read: its path, root attributes and frames (in file order)."""

    path: str
    attrs: dict
    frames: list


def read_frames_file(path, fmt, version, group, frame_class=ResultFrame):
    """The file as a ResultFile of ``frame_class`` frames; a file that is not of format
    ``fmt`` version ``version`` raises NetworkFormatError naming the file."""
    where = str(path)
    input_file(path)
    try:
        h5 = h5py.File(path, "r")
    except (OSError, ValueError, TypeError) as err:
        raise NetworkFormatError(f"{where}: cannot open as HDF5 ({err})") from None
    with h5:
        attrs = {k: _value(v) for k, v in h5.attrs.items()}
        if attrs.get("format") != fmt:
            raise NetworkFormatError(f"{where}: root attribute 'format' = {attrs.get('format')!r}, "
                                     f"expected {fmt!r}")
        if attrs.get("version") != version:
            raise NetworkFormatError(f"{where}: root attribute 'version' = {attrs.get('version')!r}, "
                                     f"expected {version}")
        try:
            out = _read_frames(h5, where, group, frame_class, attrs.get("dim"))
        except (KeyError, RuntimeError) as err:   # a dangling or external link, a cycle
            raise NetworkFormatError(f"{where}: cannot read it ({_one_line(err)}): an HDF5 link that "
                                     f"leads nowhere? (docs/file_format.md)") from None
    return ResultFile(where, attrs, out)


def _one_line(err):
    return " ".join(str(err).split())[:160]


def _read_frames(h5, where, group, frame_class, dim):
    if "frames" not in h5 or not isinstance(h5["frames"], h5py.Group):
        raise NetworkFormatError(f"{where}: missing group '/frames'")
    keys = list(h5["frames"].keys())
    if sorted(keys) != sorted(str(k) for k in range(len(keys))):
        raise NetworkFormatError(f"{where}: '/frames' must hold groups named 0, 1, ..., "
                                 f"{len(keys) - 1}; found {sorted(keys)[:6]}")
    out = []
    for k in range(len(keys)):
        here = f"{where}: /frames/{k}"
        g = h5[f"frames/{k}"]
        if not isinstance(g, h5py.Group) or group not in g or not isinstance(g[group], h5py.Group):
            raise NetworkFormatError(f"{here}: missing group '{group}'")
        f = g[group]
        values = []
        for name, kind in (("strain", float), ("network_frame", int)):
            v = _value(g.attrs.get(name))
            if isinstance(v, bool) or not isinstance(v, (int, float)) or (kind is int and v != int(v)):
                raise NetworkFormatError(f"{here}: attribute '{name}' = {v!r}, expected a number")
            values.append(kind(v))
        data = {}
        for name in f:
            if not isinstance(f[name], h5py.Dataset):
                raise NetworkFormatError(f"{here}/{group}: '{name}' is a group, expected a dataset")
            data[name] = f[name][()]
        frame_attrs = {a: _value(v) for a, v in f.attrs.items()}
        _check_frame(here + "/" + group, data, frame_attrs, frame_class, dim)
        out.append(frame_class(*values, frame_attrs, data))
    return out


def _check_frame(where, data, attrs, frame_class, dim):
    """Every dataset and attribute the kind requires, with consistent shapes."""
    missing = [n for n in frame_class.REQUIRED if n not in data]
    if missing:
        raise NetworkFormatError(f"{where}: missing dataset '{missing[0]}'")
    missing = [n for n in frame_class.REQUIRED_ATTRS if n not in attrs]
    if missing:
        raise NetworkFormatError(f"{where}: missing attribute '{missing[0]}'")
    sizes = {"dim": dim}
    for name, shape in frame_class.REQUIRED.items():
        actual = np.shape(data[name])
        if len(actual) != len(shape) and not (np.size(data[name]) == 0 and len(actual) == 1):
            raise NetworkFormatError(f"{where}: '{name}' has shape {actual}, expected {len(shape)} axes "
                                     f"({', '.join(map(str, shape))})")
        for axis, symbol in zip(actual, shape):
            if isinstance(symbol, int):
                expected = symbol
            else:
                expected = sizes.setdefault(symbol, axis)
            if expected is not None and axis != expected and np.size(data[name]):
                raise NetworkFormatError(f"{where}: '{name}' has shape {actual}, expected "
                                         f"({', '.join(str(sizes.get(s, s)) for s in shape)})")
