"""How many force-balance solutions per frame a force curve needs: the spread of a
per-solution observable (<f_c>, the shear stress, ...) split into the spread between the
solutions of one frame and the spread between configurations.

A force curve is the mean over n configurations of each configuration's mean over S
solutions.  With w the variance between the solutions of one frame and b the variance
between configurations of a frame's exact mean (over all its solutions), its variance is

    var = (b + w / S) / n,

a one-way random-effects model.  From a frame solved S0 times on each of n0 configurations
(``values``, shape (n0, S0)) the unbiased estimates are w = the mean over configurations of
the sample variance over solutions, and b = the sample variance of the configurations'
means minus w / S0 (which can come out negative when b is small: it is kept as measured,
and clipped at 0 only where a standard error is formed).  The error of the curve at S
solutions against its error at S_ref is then sqrt((b + w/S) / (b + w/S_ref)), whatever n.
"""

from dataclasses import dataclass

import numpy as np

from analysis.io.force_file import read_forces
from analysis.io.statuses import SOLVED


@dataclass(frozen=True)
class SpreadComponents:
    """Variance between solutions (``within``) and between configurations (``between``)
    of one observable, from ``n_configs`` configurations x ``n_solutions`` solutions each
    (pooled over ``n_frames`` frames: the mean of the frames' estimates)."""

    within: float
    between: float
    mean: float
    n_configs: int
    n_solutions: int
    n_frames: int = 1

    def standard_error(self, n_configs, n_solutions):
        """Standard error of the mean over ``n_configs`` configurations of ``n_solutions``
        solutions each."""
        return float(np.sqrt((max(self.between, 0.0) + self.within / n_solutions) / n_configs))

    def error_ratio(self, n_solutions, reference):
        """Standard error at ``n_solutions`` over that at ``reference`` solutions, at any
        equal number of configurations (NaN when both variances vanish)."""
        b = max(self.between, 0.0)
        den = b + self.within / reference
        return float(np.sqrt((b + self.within / n_solutions) / den)) if den > 0 else float("nan")

    @property
    def within_fraction(self):
        """w / (b + w): the share of one solution's variance that is between solutions."""
        total = max(self.between, 0.0) + self.within
        return self.within / total if total > 0 else float("nan")


def spread_components(values):
    """SpreadComponents of one frame: ``values`` (configurations, solutions), every entry
    finite, at least 2 of each."""
    v = np.asarray(values, float)
    if v.ndim != 2 or v.shape[0] < 2 or v.shape[1] < 2:
        raise ValueError(f"values: expected (configurations >= 2, solutions >= 2), got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("values: every entry must be finite (drop unsolved frames first)")
    n, S = v.shape
    within = float(np.mean(np.var(v, axis=1, ddof=1)))
    between = float(np.var(v.mean(axis=1), ddof=1) - within / S)
    return SpreadComponents(within, between, float(v.mean()), n, S)


def pooled(components):
    """The mean of several frames' estimates (each unbiased, so the mean is too)."""
    c = list(components)
    if not c:
        raise ValueError("no frames to pool")
    return SpreadComponents(float(np.mean([x.within for x in c])), float(np.mean([x.between for x in c])),
                            float(np.mean([x.mean for x in c])), min(x.n_configs for x in c),
                            min(x.n_solutions for x in c), len(c))


def frame_values(paths, quantity):
    """{strain: array (configurations, solutions)} of ``quantity`` (a per-solution array of
    the force files, e.g. mean_force, shear_stress) over the force files of one system's
    configurations, at the strains where every file has a solved frame with the same number
    of solutions (unjammed frames have no spread: F = 0 is the only solution)."""
    per_file = []
    for p in paths:
        rows = {}
        for f in read_forces(p).frames:
            if f.status == SOLVED:
                rows[round(float(f.strain), 9)] = np.asarray(getattr(f, quantity), float)
        per_file.append(rows)
    common = set.intersection(*(set(r) for r in per_file)) if per_file else set()
    out = {}
    for strain in sorted(common):
        rows = [r[strain] for r in per_file]
        S = min(len(x) for x in rows)
        if S >= 2 and all(np.all(np.isfinite(x[:S])) for x in rows):
            out[strain] = np.stack([x[:S] for x in rows])
    return out
