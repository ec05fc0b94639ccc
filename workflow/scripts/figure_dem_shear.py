# Snakemake script: Z and <f_c> vs strain under the DEM shear protocol, per density.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.strain import dem_shear_figure
from analysis.io.table import read_table

series = [read_table(p) for p in snakemake.input.series]
dem_shear_figure(series, [float(p) for p in snakemake.params.phis],
                 dim=int(snakemake.wildcards.dim[0]),
                 png=snakemake.output.png, table=snakemake.output.csv,
                 shear_rate=snakemake.params.erate)
