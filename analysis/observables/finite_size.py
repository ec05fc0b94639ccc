"""Finite size of 2D rigidity percolation (the paper's S11 and Fig. 5(b) system-size
analysis): the pooled thresholds of rigid and rigid + stress percolation per N and
density, in strain and in Z, each with its binomial error (`pooled_threshold`)."""

from dataclasses import dataclass

from analysis.observables.claims import pooled_threshold
from analysis.observables.verdicts import Estimate

KINDS = (("rigid", "percolates_rigid_all"), ("rigid + stress", "percolates_stressed_all"))


@dataclass
class SizeThreshold:
    """P = 1/2 of one kind of percolation ("all": x and y) at one N and density."""
    N: int
    phi: float
    kind: str
    configurations: int
    strain: Estimate
    z: Estimate

    def row(self):
        return [self.N, self.phi, self.kind, self.configurations, self.strain.value, self.strain.error,
                self.z.value, self.z.error]


ROW_HEADER = ["N", "phi", "kind", "configurations", "strain", "strain_error", "z", "z_error"]


def size_thresholds(percolation):
    """[SizeThreshold] of every N, density and kind.  ``percolation``: {N: {phi: (P vs
    strain, P vs Z, configurations)}} (`claims.read_percolation`)."""
    out = []
    for N, by_phi in sorted(percolation.items()):
        for phi, (by_strain, by_z, n) in sorted(by_phi.items()):
            for kind, column in KINDS:
                out.append(SizeThreshold(N, phi, kind, n, pooled_threshold(by_strain["strain"], by_strain[column], n),
                                         pooled_threshold(by_z["z"], by_z[column], n)))
    return out


def nearest_density(percolation, phi):
    """The density of the scene's grid nearest ``phi`` (every N shares the grid)."""
    return min({p for by_phi in percolation.values() for p in by_phi}, key=lambda p: abs(p - phi))
