"""Shear-jamming strain from the jump of the mean contact force along the strain."""

import numpy as np

JUMP_FRACTION = 0.1


def jamming_strain(strain, mean_force, fraction=JUMP_FRACTION):
    """First strain where <f_c> reaches ``fraction`` of its large-strain plateau (the
    median over the last third of the frames); NaN when the plateau is not above the
    first frame's value by 10^3 (no jump: the packing never jams, or starts jammed at
    the first frame, where the jump cannot be located)."""
    strain = np.asarray(strain, float)
    f = np.nan_to_num(np.asarray(mean_force, float), nan=0.0)
    if f.size < 3:
        return float("nan")
    plateau = float(np.median(f[-max(1, f.size // 3):]))
    if not plateau > 1e3 * max(f[0], 1e-300):
        return float("nan")
    above = np.flatnonzero(f >= fraction * plateau)
    return float(strain[above[0]]) if above.size else float("nan")
