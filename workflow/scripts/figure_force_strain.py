# Snakemake script: Z, BCM shear stress and <f_c> vs strain, every density, every mu.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.strain import force_strain_figure
from analysis.io.table import read_table
from analysis.observables.force_series import force_series
from analysis.observables.grouping import split_runs

forces = {mu: [force_series(p) for p in paths]
          for mu, paths in split_runs(snakemake.input.forces, snakemake.params.mus).items()}
force_strain_figure([read_table(p) for p in snakemake.input.series], forces,
                    [float(p) for p in snakemake.params.phis], dim=int(snakemake.wildcards.dim[0]),
                    png=snakemake.output.png, table=snakemake.output.csv, z_column=snakemake.params.z_column)
