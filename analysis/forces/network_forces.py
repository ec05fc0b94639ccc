"""Force balance of a network file, frame by frame -> a force file
(``python -m analysis forces``): :func:`frame_forces` on each selected frame."""

import os

from analysis.forces.ensemble import frame_forces
from analysis.forces.equilibrium import ForceInputError
from analysis.io.checks import OptionError
from analysis.io.force_file import write_forces
from analysis.io.frame_analysis import FrameAnalysis
from analysis.io.network import NetworkFormatError
from analysis.io.statuses import RESULTS, SOLVED


class NetworkForces(FrameAnalysis):
    """frame_forces' options for every selected frame; the seed of frame k is [seed, k],
    so a frame's solutions do not depend on which other frames are selected.  Counts
    ``n_failed`` (neither solved nor unjammed) and ``n_unsolved`` (not solved)."""

    def __init__(self, network, frames="all", strain_min=None, *, mu=float("inf"), method="dual",
                 solutions=1, seed=1, coulomb="exact", guess="random", tol=1e-10, null_space_dim=False,
                 progress=None, report=None):
        super().__init__(network, frames, strain_min, progress, report)
        self.options = {"mu": mu, "method": method, "coulomb": coulomb, "solutions": solutions,
                        "seed": seed, "guess": guess}
        self.tol, self.null_space_dim = tol, null_space_dim
        self.n_failed = self.n_unsolved = 0

    def prepare(self, net):
        """The solutions are held until the file is written: refuse a request that cannot
        fit (f_n and f_t of every solution, 8 bytes each) in half of this machine's memory."""
        solutions = self.options["solutions"]
        need = 8 * solutions * (net.dim + 1) * sum(f.n_contacts for f in net.frames)
        have = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
        if need > have / 2:
            raise OptionError("--solutions", solutions, "solutions that fit in memory",
                              f"--solutions {solutions} over {len(net.frames)} frames holds "
                              f"{need / 2**30:.1f} GiB of forces; this machine has {have / 2**30:.1f} GiB: "
                              f"select fewer frames (--frames) or solutions")

    def single_frame(self, index, frame):
        o = self.options
        try:
            ff = frame_forces(frame, mu=o["mu"], method=o["method"], solutions=o["solutions"],
                              seed=[o["seed"], index], coulomb=o["coulomb"], guess=o["guess"], tol=self.tol,
                              with_null_space_dim=self.null_space_dim, where=self.where(index))
        except OptionError:
            raise
        except (ForceInputError, ValueError) as err:   # a bad frame, or guess network without forces
            raise NetworkFormatError(str(err)) from None
        self.n_failed += ff.status not in RESULTS
        self.n_unsolved += ff.status != SOLVED
        per = ff.per_solution
        fc = per["mean_force"].mean() if per["mean_force"].size else float("nan")
        rel = per["rel_residual"].max() if per["rel_residual"].size else float("nan")
        self.report(f"  frame {index:>4} strain {frame.strain:<9.5g} {ff.status:<17} "
                    f"<f_c> {fc:<10.4g} max rel residual {rel:.2e}  ({ff.message})")
        return index, frame.strain, frame.contacts, ff

    def write(self, output, items):
        return write_forces(output, self.dim, items,
                            {"network": str(self.network), **self.options, "tol": self.tol, **self.file_attrs()})

    def file_attrs(self):
        """More root attributes of the force file (a subclass's)."""
        return {}
