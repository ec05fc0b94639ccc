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

from analysis.io.atomic import atomic_path
from analysis.io.network import NetworkFormatError


def write_frames_file(path, fmt, version, attrs, frames, group, fill):
    """Write ``frames`` (items (network_frame_index, strain, *rest); any iterable, read
    once: a generator's frames are written as they come) under a temporary name: root
    attrs, then per frame its group, filled by ``fill(h5_group, *rest)``.  Returns the
    number of frames."""
    n = 0
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            h5.attrs.update({"format": fmt, "version": version, **attrs})
            frames_group = h5.create_group("frames")
            for k, (index, strain, *rest) in enumerate(frames):
                g = frames_group.create_group(str(k))
                g.attrs["strain"] = float(strain)
                g.attrs["network_frame"] = int(index)
                fill(g.create_group(group), *rest)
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
        if "frames" not in h5:
            raise NetworkFormatError(f"{where}: missing group '/frames'")
        out = []
        for k in range(len(h5["frames"])):
            g = h5[f"frames/{k}"]
            if group not in g:
                raise NetworkFormatError(f"{where}: /frames/{k}: missing group '{group}'")
            f = g[group]
            data = {name: f[name][()] for name in f}
            out.append(frame_class(float(g.attrs["strain"]), int(g.attrs["network_frame"]),
                                   {a: _value(v) for a, v in f.attrs.items()}, data))
    return ResultFile(where, attrs, out)
