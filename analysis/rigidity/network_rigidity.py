"""The pebble game on a 2D network file, frame by frame -> a rigidity file
(``python -m analysis rigidity``).  One frame is held at a time, its result written
before the next is read: 10^6 discs over hundreds of frames fit in memory."""

import numpy as np

from analysis.io.checks import OptionError
from analysis.io.force_file import read_forces
from analysis.io.frame_analysis import FrameAnalysis
from analysis.io.network import NetworkFormatError
from analysis.io.rigidity_file import write_rigidity
from analysis.rigidity.clusters import load_compiled, rigidity, sliding_contacts


class NetworkRigidity(FrameAnalysis):
    """``forces``: a force file of the network, whose contacts at the Coulomb limit count
    as one bond; ``mu``: its friction (default the one it records; if given, that one)."""

    read_first = False

    def __init__(self, network, frames="all", *, forces=None, mu=None, progress=None, report=None):
        if mu is not None and not forces:
            raise OptionError("--mu", mu, "--forces with it: it is the force file's friction "
                              "(sliding contacts count as one bond)")
        super().__init__(network, frames, progress=progress, report=report, inputs=[forces])
        if self.dim != 2:
            raise NetworkFormatError(f"{network}: dim = {self.dim}; the (3,3) pebble game is for 2D networks")
        self.forces_path, self.mu, self.forces = forces, mu, {}
        if forces:
            force_file = read_forces(forces)
            recorded = float(force_file.attrs.get("mu", float("nan")))
            if force_file.attrs.get("dim", self.dim) != self.dim:
                raise NetworkFormatError(f"{forces}: dim = {force_file.attrs.get('dim')}, "
                                         f"but {network} is {self.dim}D")
            if mu is None:
                self.mu = recorded
            elif mu != recorded:
                raise OptionError("--mu", mu, f"the mu the force file was solved at, {recorded:g} "
                                  f"({forces}); leave --mu out to use it")
            self.forces = {f.network_frame: f for f in force_file.frames}
        self.load_compiled_s = float("nan")

    def prepare(self, net):
        self.load_compiled_s = load_compiled()          # apart from the per-frame timers

    def single_frame(self, index, frame):
        sliding = np.zeros(frame.n_contacts, bool)
        if self.forces_path:
            f = self.forces.get(index)
            if f is None:
                raise NetworkFormatError(f"{self.forces_path}: no force solution for network frame {index}")
            if len(f.contacts) != frame.n_contacts or np.any(f.contacts != frame.contacts):
                raise NetworkFormatError(f"{self.forces_path}: frame {index}: contacts differ from {self.network}")
            if len(f.normal):
                sliding = sliding_contacts(f.normal[0], f.tangential[0], self.mu)
        r = rigidity(frame, sliding)
        flags = r.flags()
        self.report(f"  frame {index:>4} strain {frame.strain:<9.5g} independent {r.n_independent:>8} "
                    f"redundant {r.n_redundant:>7} clusters {r.n_clusters:>6} largest "
                    f"{int(r.cluster_sizes.max()) if r.n_clusters else 0:>7} percolates rigid/stressed (all): "
                    f"{flags['percolates_rigid_all']}/{flags['percolates_stressed_all']}")
        return index, frame.strain, frame.contacts, r, sliding

    def write(self, output, items):
        return write_rigidity(output, items, {
            "network": str(self.network), "forces": str(self.forces_path or ""),
            "mu": float(self.mu) if self.mu is not None else float("nan"),
            "load_compiled_s": self.load_compiled_s})
