# Snakemake script: spatial correlation of the contact stress, steady state (SI Fig. S8).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.forces import stress_correlation_figure
from analysis.observables.stress_correlation import (
                                        correlations_by_density,
                                        figure_panels,
)

dim = int(snakemake.wildcards.dim[0])
by_phi_planes = correlations_by_density([float(p) for p in snakemake.params.phis], snakemake.input.ensembles,
                                        snakemake.input.networks, dim)
stress_correlation_figure(*figure_panels(by_phi_planes, dim), dim, png=snakemake.output.png,
                          table=snakemake.output.csv)
