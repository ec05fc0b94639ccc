# Snakemake script: the paper's null-space method vs direct minimisation (SI Fig. S1(b)).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.forces import methods_figure
from analysis.observables.accuracy import method_residuals

by_method = method_residuals([float(p) for p in snakemake.params.phis], snakemake.input.forces,
                             snakemake.params.methods)
methods_figure(by_method, 3, png=snakemake.output.png, table=snakemake.output.csv)
