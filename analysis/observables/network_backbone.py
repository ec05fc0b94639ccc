"""The load-bearing backbone of a network file, frame by frame, with its percolation
through the periodic images -> a backbone file (``python -m analysis backbone``)."""

from analysis.forces.backbone import backbone
from analysis.forces.equilibrium import ForceInputError
from analysis.io.backbone_file import write_backbone
from analysis.io.frame_analysis import FrameAnalysis
from analysis.io.network import NetworkFormatError
from analysis.rigidity.percolation import flat_flags, set_percolation
from analysis.io.statuses import NUMERICAL_FAILURE


class NetworkBackbone(FrameAnalysis):
    """:func:`backbone` at ``mu`` on every selected frame; counts ``n_failed``
    (numerical failures)."""

    def __init__(self, network, frames="all", *, mu=float("inf"), coulomb="exact", progress=None, report=None):
        super().__init__(network, frames, progress=progress, report=report)
        self.mu, self.coulomb, self.n_failed = mu, coulomb, 0

    def single_frame(self, index, frame):
        try:
            bb = backbone(frame, mu=self.mu, coulomb=self.coulomb, where=self.where(index))
        except ForceInputError as err:
            raise NetworkFormatError(str(err)) from None
        flags = flat_flags(set_percolation(frame, bb.particle, bb.contact))
        self.n_failed += bb.status == NUMERICAL_FAILURE
        self.report(f"  frame {index:>4} strain {frame.strain:<9.5g} {bb.status:<17} contacts {bb.n_contacts:>7} of "
                    f"{frame.n_contacts:<7} particles {bb.n_particles:>7} of {frame.n_particles:<7} Z_b {bb.z:.4f}"
                    f"  percolates (all): {flags['percolates_all']}")
        return index, frame.strain, frame.contacts, bb, flags

    def write(self, output, items):
        return write_backbone(output, self.dim, items, {"network": str(self.network), "mu": self.mu,
                                                        "coulomb": self.coulomb})
