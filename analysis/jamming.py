"""Shear-jamming thresholds along the strain of one run.

``jamming_transition``: the strain of the discontinuous jump of the mean contact force
<f_c> (the paper's jamming strain).  ``isostatic_transition``: the first strain where
Z reaches D + 1.  Each returns a ``Transition`` that says whether the threshold was
found, or the run was above it from the first frame, or never reached it: a phase
diagram must show those cases, not drop them.
"""

from dataclasses import dataclass

import numpy as np

JUMP_FRACTION = 0.1
JUMP_FACTOR = 1e3


@dataclass(frozen=True)
class Transition:
    strain: float     # NaN unless kind == "found"
    kind: str         # "found" | "from-start" | "never"


def jamming_transition(strain, mean_force, fraction=JUMP_FRACTION):
    """First strain where <f_c> reaches ``fraction`` of its large-strain plateau (the
    median over the last third of the frames), provided the plateau exceeds the first
    frame's value JUMP_FACTOR times.  Unsolved frames (NaN) count as no force."""
    strain = np.asarray(strain, float)
    f = np.nan_to_num(np.asarray(mean_force, float), nan=0.0)
    if f.size < 3:
        return Transition(float("nan"), "never")
    plateau = float(np.median(f[-max(1, f.size // 3):]))
    if not plateau > 0:
        return Transition(float("nan"), "never")
    if not plateau > JUMP_FACTOR * max(f[0], 1e-300):
        return Transition(float("nan"), "from-start")
    above = np.flatnonzero(f >= fraction * plateau)
    return Transition(float(strain[above[0]]), "found")


def jamming_strain(strain, mean_force, fraction=JUMP_FRACTION):
    """The jump's strain, NaN when there is none to locate (see jamming_transition)."""
    return jamming_transition(strain, mean_force, fraction).strain


def isostatic_transition(strain, z, dim):
    """First strain where Z >= D + 1 (kind "from-start" if at the first frame)."""
    strain = np.asarray(strain, float)
    above = np.flatnonzero(np.asarray(z, float) >= dim + 1)
    if above.size == 0:
        return Transition(float("nan"), "never")
    if above[0] == 0:
        return Transition(float("nan"), "from-start")
    return Transition(float(strain[above[0]]), "found")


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
