"""The verdict rules of the claims table (docs/claims.md, written before any number was
in), in one place:

* ``value_verdict``: a measured value agrees with the paper's when they differ by at most
  two standard errors plus the measurement's resolution (the grid step of the strain or
  density it was read on); it differs otherwise; it is *not decidable at this size* when
  it rests on fewer than ``N_MIN`` configurations or was found in fewer than half of them
  (a mean over the runs that happened to jam would be biased).
* ``order_verdict``: "A precedes B" agrees when B - A exceeds two standard errors plus the
  resolution, differs when A - B does, and is not decidable in between (a gap the paper
  predicts and the error excludes differs).
* ``claim_verdict``: a distinct claim of the paper (``distinct_claim``: its rows' source
  and statement without size and density) differs where one of its rows differs.

``Estimate`` is a measured value with its standard error and the configurations behind
it; ``Claim`` one row of the table (``make_claim`` builds it from an Estimate).
"""

import math
import re
from dataclasses import dataclass

import numpy as np

AGREES, DIFFERS, UNDECIDED = "agrees", "differs", "not decidable at this size"
EXPLORATION = "exploration (no verdict)"   # a measurement beside a claim, not a claim of the paper
N_MIN = 3            # configurations below which no verdict is given
SIGMAS = 2.0         # a difference counts beyond two standard errors


@dataclass(frozen=True)
class Estimate:
    """A measured value, its standard error (NaN: none), the configurations behind it and
    how many of those found it at all."""

    value: float
    error: float
    n: int
    n_runs: int = -1          # -1: same as n

    @classmethod
    def of(cls, samples, n_runs=None):
        v = np.asarray([x for x in samples if x is not None and np.isfinite(x)], float)
        n_runs = len(samples) if n_runs is None else n_runs
        if v.size == 0:
            return cls(float("nan"), float("nan"), 0, n_runs)
        err = float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else float("nan")
        return cls(float(v.mean()), err, int(v.size), n_runs)

    @property
    def found_fraction(self):
        runs = self.n if self.n_runs < 0 else self.n_runs
        return self.n / runs if runs else 0.0

    def text(self, digits=3):
        if not np.isfinite(self.value):
            return f"none (0 of {max(self.n_runs, 0)})"
        runs = "" if self.n_runs in (-1, self.n) else f" of {self.n_runs}"
        err = f" +- {self.error:.{digits}g}" if np.isfinite(self.error) else ""
        return f"{self.value:.{digits}g}{err} (n = {self.n}{runs})"


def difference(a, b):
    """b - a for two independent estimates."""
    err = math.sqrt(np.nan_to_num(a.error) ** 2 + np.nan_to_num(b.error) ** 2)
    n = min(a.n, b.n)
    # found in as large a share of its runs as the rarer of the two: a pooled threshold
    # over 30 configurations and a jamming strain of 10 force-balance runs found in all 10
    # are both found everywhere
    found = min(a.found_fraction, b.found_fraction)
    return Estimate(b.value - a.value, err, n, int(round(n / found)) if found > 0 else max(a.n_runs, b.n_runs, n))


def decidable(est, n_min):
    return np.isfinite(est.value) and est.n >= n_min and est.found_fraction >= 0.5


def value_verdict(est, paper, resolution=0.0, n_min=N_MIN):
    if not decidable(est, n_min):
        return UNDECIDED
    err = est.error if np.isfinite(est.error) else 0.0
    return AGREES if abs(est.value - paper) <= SIGMAS * err + resolution else DIFFERS


def order_verdict(difference, resolution=0.0, n_min=N_MIN, predicted_gap=None):
    """Verdict on "A precedes B" from the estimate of B - A. Within the error the order is
    undecided, unless the paper predicts a gap of a size (``predicted_gap`` > 0) that the
    error excludes: a gap predicted and absent differs."""
    if not decidable(difference, n_min):
        return UNDECIDED
    margin = SIGMAS * np.nan_to_num(difference.error) + resolution
    if difference.value > margin:
        return AGREES
    if difference.value < -margin:
        return DIFFERS
    if predicted_gap is not None and difference.value + margin < predicted_gap:
        return DIFFERS
    return UNDECIDED


@dataclass(frozen=True)
class Claim:
    key: str          # claim family (one per paper statement)
    source: str       # where the paper says it
    statement: str    # what is compared, at which system
    paper: str
    ours: str
    verdict: str
    rule: str
    note: str = ""
    value: float = float("nan")
    error: float = float("nan")
    n: int = 0
    n_runs: int = -1
    paper_value: float = float("nan")     # value rows: what the verdict compared with
    resolution: float = 0.0               # value and order rows: the r of the rule

    @property
    def claim(self):
        """The distinct claim of the paper this row measures (``distinct_claim``)."""
        return distinct_claim(self.source, self.statement)[1]


_SIZE = re.compile(r" N = \d+")
_DENSITY = re.compile(r"(,| at)? phi = [0-9.]+")


def distinct_claim(source, statement):
    """The distinct claim of the paper a row measures: its source and statement with the
    system size and the density taken out ("Z_all at the BCM jamming strain, 3D, mu = inf"):
    the sizes and densities of a scene are measurements of one claim."""
    return source, _DENSITY.sub("", _SIZE.sub("", statement))


NO_ROW = "(no row)"       # a claim a table has no row for


def claim_verdict(verdicts):
    """A distinct claim's verdict over its rows: differs when any row differs (a claim
    made for every density fails where one fails), agrees when one agrees and none
    differs, not decidable otherwise."""
    verdicts = list(verdicts)
    if not verdicts:
        return NO_ROW
    if DIFFERS in verdicts:
        return DIFFERS
    return AGREES if AGREES in verdicts else UNDECIDED


def by_distinct_claim(claims):
    """{(source, claim): [its rows]} in the table's order, exploration rows left out."""
    out = {}
    for c in claims:
        if c.verdict != EXPLORATION:
            out.setdefault(distinct_claim(c.source, c.statement), []).append(c)
    return out


def make_claim(key, source, statement, paper, est, verdict, rule, note="", resolution=0.0):
    number = float(paper) if isinstance(paper, (int, float)) else float("nan")
    return Claim(key, source, statement, f"{paper}", est.text(), verdict, rule, note,
                 est.value, est.error, est.n, est.n_runs, number, float(resolution))
