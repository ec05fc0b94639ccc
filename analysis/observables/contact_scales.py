"""Physical scales to hold a contact gap h_c against (issue 35), measured, never fitted:

* the overlap delta / (R_i + R_j) = 1 - |r_ij| / (R_i + R_j) of the contacts of the DEM
  validation (Hertz-Mindlin, mu = 1) under its own load: the gap that closes when the
  packing carries the DEM's forces;
* which near contacts, relative gap h_ij in (low, high], carry force in a force-balance
  solution, and what share of the total normal force they carry.
"""

from dataclasses import dataclass

import numpy as np

from analysis.forces.ensemble import LOAD_BEARING


def relative_contact_gaps(frame):
    """h_ij = |r_ij| / (R_i + R_j) - 1 of each contact of a network frame (< 0: overlap)."""
    i, j = frame.contacts[:, 0], frame.contacts[:, 1]
    return np.linalg.norm(frame.branch, axis=1) / (frame.radius[i] + frame.radius[j]) - 1.0


@dataclass(frozen=True)
class OverlapScale:
    """The distribution of delta / (R_i + R_j) over a frame's overlapping contacts."""

    n_contacts: int
    median: float
    p10: float
    p90: float
    mean: float


def overlap_scale(frame):
    """Overlaps of the contacts that overlap (a DEM network's contacts all do)."""
    delta = -relative_contact_gaps(frame)
    delta = delta[delta > 0]
    if delta.size == 0:
        return OverlapScale(0, *(float("nan"),) * 4)
    p10, median, p90 = np.percentile(delta, [10, 50, 90])
    return OverlapScale(int(delta.size), float(median), float(p10), float(p90), float(delta.mean()))


@dataclass(frozen=True)
class NearContactLoad:
    """A frame's contacts with gap in (low, high] in one balanced solution: how many, how
    many carry load (f_n > LOAD_BEARING x the solution's scale), their share of sum f_n."""

    n_contacts: int
    n_near: int
    n_near_loaded: int
    force_share: float


def near_contact_load(frame, normal, scale, low, high):
    """``normal``: f_n of one solution on ``frame``'s contacts; ``scale``: its scale."""
    h = relative_contact_gaps(frame)
    near = (h > low) & (h <= high)
    normal = np.asarray(normal, float)
    total = normal.sum()
    loaded = near & (normal > LOAD_BEARING * scale)
    share = float(normal[near].sum() / total) if total > 0 else float("nan")
    return NearContactLoad(int(h.size), int(near.sum()), int(loaded.sum()), share)
