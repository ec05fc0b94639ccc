# Snakemake script: alpha_mean and the null-space dimension against density (Fig. 3(a), S3).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.forces import ensemble_figure
from analysis.observables.ensemble_stats import ensemble_rows, ensembles_by_density

dim = int(snakemake.wildcards.dim[0])
by_phi, null_fit = ensembles_by_density([float(p) for p in snakemake.params.phis], snakemake.input.ensembles,
                                        dim, snakemake.params.N)
ensemble_figure(ensemble_rows(by_phi, null_fit), null_fit, dim, png=snakemake.output.png, table=snakemake.output.csv)
