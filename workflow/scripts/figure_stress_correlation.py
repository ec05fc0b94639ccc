# Snakemake script: spatial correlation of the contact stress, steady state (SI Fig. S8).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.forces import stress_correlation_figure
from analysis.io.table import write_rows
from analysis.observables.stress_correlation import (
                                        FAR_FIELD_COLUMNS,
                                        correlations_by_run,
                                        far_field_rows,
                                        figure_panels,
                                        pooled_over_runs,
)

dim = int(snakemake.wildcards.dim[0])
by_run = correlations_by_run([float(p) for p in snakemake.params.phis], snakemake.input.ensembles,
                             snakemake.input.networks, dim)
stress_correlation_figure(*figure_panels(pooled_over_runs(by_run), dim), dim, png=snakemake.output.png,
                          table=snakemake.output.csv)
write_rows(snakemake.output.runs, FAR_FIELD_COLUMNS, far_field_rows(by_run))
