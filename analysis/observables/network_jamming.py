"""The BCM jamming strain of one run to one AQS step (``python -m analysis jamming``):
a bisection between the two frames of its force file where <f_c> jumps.

The force file (``python -m analysis forces`` on a grid of frames, every k-th) brackets
the jump: the last grid frame below the threshold (``jamming_bracket``: 0.1 x the
large-strain plateau) and the first at or above it.  The frame halfway between them is
solved with the grid's own solver options, and the half that still holds the jump is
kept, until the two frames are neighbours: log2(k) solves instead of the k - 1 of every
frame in between.  A frame's solution does not depend on which frames are solved (its
seed is [seed, frame]), so each bisection frame is the one a full run would hold, and
the answer is the full run's wherever <f_c> crosses the threshold once inside the
bracket.  The output is a force file of the bisection's frames, in strain order; its
root attributes name the grid file, the threshold and the bracket.
"""

import numpy as np

from analysis.forces.network_forces import NetworkForces
from analysis.io.checks import OptionError
from analysis.io.force_file import read_forces
from analysis.io.network import NetworkFormatError, iter_network
from analysis.io.paths import check_outputs
from analysis.io.statuses import SOLVED, UNJAMMED
from analysis.observables.force_series import force_series
from analysis.observables.jamming import JUMP_FRACTION, jamming_bracket


def frame_mean_force(ff):
    """<f_c> of one frame's force balance as force_series counts it (unjammed: 0; failed: NaN)."""
    if ff.status == UNJAMMED:
        return 0.0
    per = ff.per_solution["mean_force"]
    return float(np.nanmean(per)) if ff.status == SOLVED and per.size else float("nan")


class NetworkJamming(NetworkForces):
    """Bisect the jump of <f_c> of ``forces`` (a force file of ``network``) down to
    neighbouring frames.  Solver options (mu, method, coulomb, solutions, seed, guess,
    tol) are the force file's; ``tol`` for a file that does not record it (written before
    it did), and if it does, it must be that one.  ``bracket``: the grid's
    JammingBracket (None: nothing to bisect, and the output holds no frame);
    ``n_solved``: the frames solved."""

    read_first = False

    def __init__(self, network, forces, *, tol=None, fraction=JUMP_FRACTION, progress=None, report=None):
        a = dict(read_forces(forces).attrs)
        if tol is not None and a.setdefault("tol", tol) != tol:
            raise OptionError("--tol", tol, f"the tolerance {forces} was solved at ({a['tol']:g})")
        missing = [k for k in ("mu", "method", "coulomb", "solutions", "seed", "guess", "tol") if k not in a]
        if missing:
            raise NetworkFormatError(f"{forces}: root attribute(s) {', '.join(missing)} missing: the "
                                     f"solver options of its frames (a force file of python -m analysis forces"
                                     + ("; give --tol, the one it was solved at" if missing == ["tol"] else "") + ")")
        super().__init__(network, "all", None, mu=float(a["mu"]), method=a["method"],
                         solutions=int(a["solutions"]), seed=int(a["seed"]), coulomb=a["coulomb"],
                         guess=a["guess"], tol=float(a["tol"]), progress=progress, report=report)
        self.forces, self.fraction = forces, fraction
        self.inputs.append(forces)
        grid = force_series(forces)
        for k, g in zip(grid["network_frame"].astype(int), grid["strain"]):
            if not (0 <= k < len(self.strains) and self.strains[k] == g):
                raise NetworkFormatError(f"{forces}: frame {k} at strain {g:.6g} is not a frame of {network} "
                                         f"(the force file of another network?)")
        self.bracket = jamming_bracket(grid["strain"], grid["mean_force"], grid["network_frame"], fraction)
        self.n_solved = 0

    def _bisect(self):
        lo, hi = self.bracket.lo_frame, self.bracket.hi_frame
        while hi - lo > 1:
            mid = (lo + hi) // 2
            item = self.single_frame(mid, next(iter(iter_network(self.network, [mid]))))
            self.n_solved += 1
            yield item
            if np.nan_to_num(frame_mean_force(item[3]), nan=0.0) >= self.bracket.threshold:
                hi = mid
            else:
                lo = mid

    def run(self, output):
        check_outputs([output], self.inputs)
        items = sorted(self._bisect(), key=lambda item: item[0]) if self.bracket else []
        self.n_written = self.write(output, items)
        return self

    def file_attrs(self):
        b = self.bracket
        return {"grid": str(self.forces), "fraction": self.fraction,
                "threshold": b.threshold if b else float("nan"),
                "bracket": [b.lo_frame, b.hi_frame] if b else [-1, -1]}
