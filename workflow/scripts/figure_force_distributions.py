# Snakemake script: steady-state P(f), small-force exponents, gamma_g and Table 1.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.common import group_by_density
from analysis.figures.forces import force_distributions_figure
from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.observables.force_distribution import (
    force_distribution,
    solved_magnitudes,
)
from analysis.observables.pair_correlation import gap_statistics
from analysis.observables.stability import StabilityRow

dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in snakemake.params.phis]
ranges = snakemake.params.ranges
runs = group_by_density(phis, zip(snakemake.input.ensembles, snakemake.input.networks))
by_phi = {}
for phi, files in runs.items():
    magnitudes, frames = [], []
    for ens, net in files:
        magnitudes += solved_magnitudes(read_forces(ens)[1])
        frames += [f for f in read_network(net).frames if f.strain >= snakemake.params.strain_min]
    fd = force_distribution(magnitudes, ranges["theta"], ranges["theta_b"])
    gs = gap_statistics(frames, ranges["gap"])
    by_phi[phi] = (fd, gs, StabilityRow(f"{phi:.3f}", gs.gamma_g, gs.gamma_g_error, fd.theta.exponent,
                                        fd.theta.error, fd.theta_b.exponent, fd.theta_b.error))
force_distributions_figure(by_phi, ranges, dim, png=snakemake.output.png, table=snakemake.output.csv,
                           table1_md=snakemake.output.table1)
