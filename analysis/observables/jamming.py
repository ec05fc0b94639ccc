"""Shear-jamming thresholds along the strain of one run.

``jamming_transition``: the strain of the discontinuous jump of the mean contact force
<f_c> (the paper's jamming strain), on a grid of frames and, given the frames that a
bisection solved between two of them (``jamming_bracket``), to one AQS step.
``isostatic_transition``: the first strain where Z reaches D + 1.  Each returns a ``Transition`` that says whether the threshold was
found, or the run was above it from the first frame, or never reached it: a phase
diagram must show those cases, not drop them.  ``quasistatic_transition``: the DEM shear
protocol's jamming strain, where the inertial number falls below the quasistatic limit.
``percolation_transition``: the first strain where a percolation flag is set (the
backbone's).
"""

from dataclasses import dataclass

import numpy as np

JUMP_FRACTION = 0.1
JUMP_FACTOR = 1e3

# A sheared frictional packing is jammed when its stress is elastic, not made by the
# shear rate.  The inertial number I = gamma_dot d / sqrt(P / rho) (GDR MiDi 2004; da Cruz
# et al. 2005) says which: a flowing, unjammed packing sheared at fixed volume has
# Bagnold stresses P ~ rho (gamma_dot d)^2, so I is rate-independent and of order
# 1e-2 .. 1; a jammed one keeps a rate-independent elastic P, so I ~ gamma_dot -> 0.
# I < 1e-3 is the quasistatic regime of dense granular flow.
QUASISTATIC_I = 1e-3


@dataclass(frozen=True)
class Transition:
    strain: float     # NaN unless kind == "found"
    kind: str         # "found" | "from-start" | "never"


@dataclass(frozen=True)
class JammingBracket:
    """Where a force file's <f_c> crosses the jamming threshold: the grid frames
    ``lo_frame`` (the last below the threshold before the first above) and ``hi_frame``
    (the first at or above it), as network frame indices; ``threshold`` = fraction x the
    large-strain plateau."""

    threshold: float
    lo_frame: int
    hi_frame: int


def _jump(strain, mean_force, fraction):
    """(Transition on these frames, threshold, index of the first frame at or above it)."""
    strain = np.asarray(strain, float)
    f = np.nan_to_num(np.asarray(mean_force, float), nan=0.0)
    if f.size < 3:
        return Transition(float("nan"), "never"), float("nan"), -1
    plateau = float(np.median(f[-max(1, f.size // 3):]))
    if not plateau > 0:
        return Transition(float("nan"), "never"), float("nan"), -1
    if not plateau > JUMP_FACTOR * max(f[0], 1e-300):
        return Transition(float("nan"), "from-start"), float("nan"), -1
    first = int(np.flatnonzero(f >= fraction * plateau)[0])
    return Transition(float(strain[first]), "found"), fraction * plateau, first


def jamming_transition(strain, mean_force, fraction=JUMP_FRACTION, refinement=None):
    """First strain where <f_c> reaches ``fraction`` of its large-strain plateau (the
    median over the last third of the frames), provided the plateau exceeds the first
    frame's value JUMP_FACTOR times.  Unsolved frames (NaN) count as no force.

    ``refinement``: (strain, mean_force) of frames solved between the grid's frames
    (``python -m analysis jamming``, a bisection): the plateau and the bracket stay the
    grid's; the strain is that of the first refinement frame at or above the threshold
    inside the bracket (the bisection's last upper bound), else the grid's."""
    t, threshold, first = _jump(strain, mean_force, fraction)
    if refinement is None or t.kind != "found" or first == 0:
        return t
    s = np.asarray(strain, float)
    rs, rf = (np.asarray(a, float) for a in refinement)
    inside = (rs > s[first - 1]) & (rs < s[first]) & (np.nan_to_num(rf, nan=0.0) >= threshold)
    return Transition(float(rs[inside].min()), "found") if inside.any() else t


def jamming_bracket(strain, mean_force, network_frame, fraction=JUMP_FRACTION):
    """The JammingBracket of a grid of frames, or None where there is nothing to bisect
    (no jump, jammed from the first frame, or the bracket's frames are neighbours)."""
    t, threshold, first = _jump(strain, mean_force, fraction)
    if t.kind != "found" or first == 0:
        return None
    lo, hi = int(network_frame[first - 1]), int(network_frame[first])
    return JammingBracket(threshold, lo, hi) if hi - lo > 1 else None


def _first_strain(strain, mask):
    """The first strain where ``mask`` holds ("from-start" at the first frame, "never")."""
    hits = np.flatnonzero(mask)
    if hits.size == 0:
        return Transition(float("nan"), "never")
    if hits[0] == 0:
        return Transition(float("nan"), "from-start")
    return Transition(float(np.asarray(strain, float)[hits[0]]), "found")


def isostatic_transition(strain, z, dim):
    """First strain where Z >= D + 1 (kind "from-start" if at the first frame)."""
    return _first_strain(strain, np.asarray(z, float) >= dim + 1)


def percolation_transition(strain, percolates):
    """First strain where a percolation flag (1 / 0; NaN: not known, counted as not) is set."""
    return _first_strain(strain, np.nan_to_num(np.asarray(percolates, float), nan=0.0) > 0)


def inertial_number(shear_rate, pressure, diameter, density):
    """I = shear_rate * diameter / sqrt(P / density) per frame (inf where P <= 0).
    ``density``: mass per volume (3D) or per area (2D) of the particles; ``pressure`` in
    force per area (3D) or per length (2D), so that P / density is a velocity squared."""
    rate, P = np.broadcast_arrays(np.asarray(shear_rate, float), np.asarray(pressure, float))
    out = np.full(P.shape, np.inf)
    positive = P > 0
    out[positive] = rate[positive] * diameter / np.sqrt(P[positive] / density)
    return out


def quasistatic_transition(strain, inertial, threshold=QUASISTATIC_I):
    """First strain where the inertial number is below ``threshold`` (the DEM shear
    protocol's jamming strain; kind "from-start" if at the first frame)."""
    return _first_strain(strain, np.asarray(inertial, float) < threshold)


def dem_inertial_number(series, dim, shear_rate, diam_ratio=1.4):
    """Inertial number of each frame of a DEM shear series (dem_contacts.lmp: particle
    mass density 6/pi in 3D, 4/pi per area in 2D; mean diameter 1 in 3D, (1 + ratio)/2
    for the 50:50 discs)."""
    density = 6.0 / np.pi if dim == 3 else 4.0 / np.pi
    diameter = 1.0 if dim == 3 else 0.5 * (1.0 + diam_ratio)
    return inertial_number(shear_rate, series["pressure"], diameter, density)


@dataclass(frozen=True)
class TransitionSummary:
    """One threshold over the runs (seeds) of a density."""

    mean: float          # over the runs where it was found (NaN if none)
    std: float
    n_found: int
    n_from_start: int
    n_never: int

    @property
    def n_runs(self):
        return self.n_found + self.n_from_start + self.n_never


def summarize_transitions(transitions):
    found = np.array([t.strain for t in transitions if t.kind == "found"], float)
    return TransitionSummary(float(found.mean()) if found.size else float("nan"),
                             float(found.std()) if found.size else float("nan"),
                             int(found.size),
                             sum(t.kind == "from-start" for t in transitions),
                             sum(t.kind == "never" for t in transitions))
