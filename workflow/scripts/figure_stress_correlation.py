# Snakemake script: spatial correlation of the contact stress, steady state (SI Fig. S8).
import sys

import numpy as np

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.common import group_by_density
from analysis.figures.forces import stress_correlation_figure
from analysis.forces.equilibrium import contact_basis, force_on_i, from_lab
from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.observables.stress_correlation import (
    PLANES,
    StressCorrelation,
    bond_stress,
    contact_points,
    stress_correlation,
)

dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in snakemake.params.phis]
planes = [p for p in PLANES if dim == 3 or p == "xy"]
shear = "xz" if dim == 3 else "xy"
bins = 15


def pooled(parts):
    """Pair-weighted mean of correlations over frames and solutions."""
    n = np.sum([c.n_pairs for c in parts], axis=0)
    total = np.nansum([c.correlation * c.n_pairs for c in parts], axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return StressCorrelation(parts[0].distance, np.where(n > 0, total / n, np.nan), n)


by_phi_planes = {}
for phi, files in group_by_density(phis, zip(snakemake.input.ensembles, snakemake.input.networks)).items():
    parts = {p: [] for p in planes}
    for ens, net in files:
        frames = read_forces(ens)[1]
        network = read_network(net, frames=[f["network_frame"] for f in frames])
        for f, frame in zip(frames, network.frames):
            if f["attrs"]["status"] != "solved":
                continue
            basis = contact_basis(frame)
            points = contact_points(frame.position, frame.contacts, frame.branch, frame.radius)
            r_max = 0.45 * min(frame.box_lengths)
            for fn, ft in zip(f["normal"], f["tangential"]):
                fi = force_on_i(from_lab(fn, ft, basis), basis)
                for p in planes:
                    parts[p].append(stress_correlation(points, bond_stress(frame.branch, fi, p),
                                                       frame.box_lengths, frame.box_tilt, r_max, bins))
    if parts[shear]:
        by_phi_planes[phi] = {p: pooled(c) for p, c in parts.items()}
# the planes panel at the lowest density that carries forces (the paper shows 0.61)
planes_phi = min(by_phi_planes) if by_phi_planes else float("nan")
stress_correlation_figure({phi: v[shear] for phi, v in by_phi_planes.items()}, planes_phi,
                          by_phi_planes.get(planes_phi, {}), dim,
                          png=snakemake.output.png, table=snakemake.output.csv)
