"""The force-solution file (HDF5): the network's frame layout with a ``forces`` group.

```
/                      attrs: format="shearjam-forces", version=1, dim, network (source
                              path), mu (inf allowed), method, coulomb, solutions, seed
/frames/<k>/           attrs: strain, network_frame (index in the network file)
/frames/<k>/forces/    attrs: mu, method, coulomb, status, message, max_residual,
                              rel_residual, wall_time_s, alpha_mean, null_space_dim
                              (-1: not computed), setup_time_s
    contacts           int64   (C, 2)       the network frame's contacts
    normal             float64 (S, C)       f_n of each stored solution
    tangential         float64 (S, C, dim)  f_t, lab frame, perpendicular to n
    status             str     (S_tried,)   every attempted solution's status
    <per solution>     float64 (S,)         residual, rel_residual, violation,
                                            residual_unpolished, wall_time_s, scale,
                                            mean_force, mean_normal, mean_tangential,
                                            n_load_bearing, z_load_bearing, pressure,
                                            shear_stress, stress_anisotropy
    pressure_tensor    float64 (S, dim, dim) contact pressure tensor (compression > 0)
```
"""

import h5py
import numpy as np

from analysis.atomic import atomic_path
from analysis.network import NetworkFormatError

FORMAT = "shearjam-forces"
VERSION = 1


def write_forces(path, dim, frames, attrs):
    """``frames``: list of (network_frame_index, strain, contacts, FrameForces)."""
    with atomic_path(path) as tmp:
        with h5py.File(tmp, "w") as h5:
            h5.attrs["format"] = FORMAT
            h5.attrs["version"] = VERSION
            h5.attrs["dim"] = dim
            for k, v in attrs.items():
                h5.attrs[k] = v
            group = h5.create_group("frames")
            for k, (index, strain, contacts, ff) in enumerate(frames):
                g = group.create_group(str(k))
                g.attrs["strain"] = float(strain)
                g.attrs["network_frame"] = int(index)
                f = g.create_group("forces")
                per = ff.per_solution
                f.attrs.update({
                    "mu": ff.mu, "method": ff.method, "coulomb": ff.coulomb,
                    "status": ff.status, "message": ff.message,
                    "max_residual": float(np.max(per["residual"])) if per["residual"].size else float("nan"),
                    "rel_residual": float(np.max(per["rel_residual"])) if per["rel_residual"].size else float("nan"),
                    "wall_time_s": float(np.sum(per["wall_time_s"])),
                    "alpha_mean": ff.alpha_mean, "null_space_dim": ff.null_space_dim,
                    **ff.attrs})
                f.create_dataset("contacts", data=np.asarray(contacts, np.int64).reshape(-1, 2))
                f.create_dataset("normal", data=ff.normal)
                f.create_dataset("tangential", data=ff.tangential)
                f.create_dataset("status", data=np.array(ff.statuses, dtype=h5py.string_dtype()))
                for name, value in per.items():
                    f.create_dataset(name, data=value)


def _value(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v


def read_forces(path):
    """(root attrs, list of per-frame dicts: strain, network_frame, attrs, datasets)."""
    where = str(path)
    try:
        h5 = h5py.File(path, "r")
    except (OSError, ValueError) as err:
        raise NetworkFormatError(f"{where}: cannot open as HDF5 ({err})") from None
    with h5:
        attrs = {k: _value(v) for k, v in h5.attrs.items()}
        if attrs.get("format") != FORMAT:
            raise NetworkFormatError(f"{where}: root attribute 'format' = {attrs.get('format')!r}, "
                                     f"expected {FORMAT!r}")
        if attrs.get("version") != VERSION:
            raise NetworkFormatError(f"{where}: root attribute 'version' = {attrs.get('version')!r}, "
                                     f"expected {VERSION}")
        out = []
        for k in range(len(h5["frames"])):
            g = h5[f"frames/{k}"]
            f = g["forces"]
            data = {name: f[name][()] for name in f}
            data["status"] = [_value(s) for s in data["status"]]
            out.append({"strain": float(g.attrs["strain"]),
                        "network_frame": int(g.attrs["network_frame"]),
                        "attrs": {a: _value(v) for a, v in f.attrs.items()}, **data})
    return attrs, out
