"""Reading the per-frame result files (forces, rigidity): one reader for both layouts.

Both files keep the network's frame layout: ``/frames/<k>/`` with attrs ``strain`` and
``network_frame``, and one group of results per frame (``forces`` or ``rigidity``).
"""

import h5py
import numpy as np

from analysis.io.network import NetworkFormatError


def _value(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v


def read_frames_file(path, fmt, version, group):
    """(root attrs, list of per-frame dicts: strain, network_frame, attrs, datasets)."""
    where = str(path)
    try:
        h5 = h5py.File(path, "r")
    except (OSError, ValueError) as err:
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
            out.append({"strain": float(g.attrs["strain"]),
                        "network_frame": int(g.attrs["network_frame"]),
                        "attrs": {a: _value(v) for a, v in f.attrs.items()}, **data})
    return attrs, out
