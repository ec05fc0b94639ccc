"""Per-frame force-balance observables of one force file, along the strain.

``force_series(path)`` reads a file of ``python -m analysis forces`` and returns, per
solved frame, the means over its solutions of <f_c>, the shear stress and the stress
anisotropy, alpha_mean, and the Z of load-bearing contacts; an ``unjammed`` frame has
<f_c> = 0 and stress 0 (only F = 0 balances); frames that failed are NaN.
"""

import numpy as np

from analysis.io.force_file import read_forces
from analysis.io.table import read_table, table_of
from analysis.observables.grouping import group_by_density, mean_by_density
from analysis.observables.jamming import isostatic_transition, jamming_transition, summarize_transitions
from analysis.io.statuses import SOLVED, UNJAMMED

FORCE_COLUMNS = ("strain", "network_frame", "solved", "mean_force", "shear_stress",
                 "stress_anisotropy", "alpha_mean", "z_load_bearing")


def force_series(path):
    frames = read_forces(path).frames
    rows = {c: [] for c in FORCE_COLUMNS}
    for f in frames:
        status = f.status
        rows["strain"].append(f.strain)
        rows["network_frame"].append(f.network_frame)
        rows["solved"].append(1.0 if status == SOLVED else 0.0)
        for name in ("mean_force", "shear_stress", "stress_anisotropy", "z_load_bearing"):
            if status == UNJAMMED:
                rows[name].append(0.0 if name != "stress_anisotropy" else np.nan)
            elif status == SOLVED and len(getattr(f, name)):
                rows[name].append(float(np.nanmean(getattr(f, name))))
            else:
                rows[name].append(np.nan)
        rows["alpha_mean"].append(float(f.attrs["alpha_mean"]))
    return table_of(rows)


def bcm_jamming(forces_path, refinement_path=None):
    """The BCM jamming Transition of one run: its force file's grid of frames, refined by
    the bisection frames of ``python -m analysis jamming`` (``refinement_path``) if given."""
    grid = force_series(forces_path)
    refined = force_series(refinement_path) if refinement_path else None
    return jamming_transition(grid["strain"], grid["mean_force"],
                              refinement=(refined["strain"], refined["mean_force"]) if refined is not None else None)


def anisotropy_by_density(phis, series, forces, dim):
    """Fig. 3(b), S14: per density the seed-mean stress anisotropy of the force files
    (mean_by_density), the fabric anisotropy of series.csv, and the mean strain where
    Z = D + 1 (the marker of the saturation)."""
    tables = [read_table(p) for p in series]
    iso = group_by_density(phis, [isostatic_transition(s["strain"], s["z"], dim) for s in tables])
    return (mean_by_density([force_series(p) for p in forces], phis, "stress_anisotropy"),
            mean_by_density(tables, phis, "fabric_anisotropy"),
            {phi: summarize_transitions(t).mean for phi, t in iso.items()})
