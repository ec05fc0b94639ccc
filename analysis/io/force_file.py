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

from analysis.io.result_files import (
    ResultFrame,
    dataset,
    read_frames_file,
    write_frames_file,
)

FORMAT = "shearjam-forces"
VERSION = 1
# the per-solution datasets, (S,) each
PER_SOLUTION = ("residual", "rel_residual", "violation", "residual_unpolished", "wall_time_s", "scale",
                "mean_force", "mean_normal", "mean_tangential", "n_load_bearing", "z_load_bearing",
                "pressure", "shear_stress", "stress_anisotropy")


class ForceFrame(ResultFrame):
    """One frame of a force file: ``normal`` (S, C), ``tangential`` (S, C, dim) of the S
    stored solutions, ``statuses`` of every attempted one, ``pressure_tensor`` (S, dim,
    dim) and the per-solution arrays of PER_SOLUTION (``frame.mean_force``, ...); its
    attributes (status, message, alpha_mean, null_space_dim, ...) in ``attrs``."""

    REQUIRED = {"contacts": ("C", 2), "normal": ("S", "C"), "tangential": ("S", "C", "dim"),
                "status": ("A",), "scale": ("S",), "mean_force": ("S",), "rel_residual": ("S",)}
    REQUIRED_ATTRS = ("status", "rel_residual")

    normal = dataset("normal", "(S, C) f_n of each stored solution")
    tangential = dataset("tangential", "(S, C, dim) f_t, lab frame")
    pressure_tensor = dataset("pressure_tensor", "(S, dim, dim) contact pressure tensor")

    @property
    def statuses(self):
        """The status of every attempted solution (str)."""
        return [s.decode() if isinstance(s, bytes) else str(s) for s in self.data["status"]]


for _name in PER_SOLUTION:
    setattr(ForceFrame, _name, dataset(_name, f"(S,) {_name} of each stored solution"))


def write_forces(path, dim, frames, attrs):
    """``frames``: iterable of (network_frame_index, strain, contacts, FrameForces); returns
    the number written."""
    return write_frames_file(path, FORMAT, VERSION, {"dim": dim, **attrs}, frames, "forces", _fill)


def _fill(f, contacts, ff):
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


def read_forces(path):
    """A ResultFile of ForceFrame (``.attrs``: mu, method, ...; ``.frames``)."""
    return read_frames_file(path, FORMAT, VERSION, "forces", ForceFrame)
