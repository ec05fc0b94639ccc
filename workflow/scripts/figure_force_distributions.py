# Snakemake script: steady-state P(f), small-force exponents, gamma_g and Table 1.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.forces import force_distributions_figure
from analysis.observables.stability import steady_state_statistics

ranges = snakemake.params.ranges
by_phi = steady_state_statistics([float(p) for p in snakemake.params.phis], snakemake.input.ensembles,
                                 snakemake.input.networks, ranges, snakemake.params.strain_min)
force_distributions_figure(by_phi, ranges, int(snakemake.wildcards.dim[0]), png=snakemake.output.png,
                           table=snakemake.output.csv, table1_md=snakemake.output.table1)
