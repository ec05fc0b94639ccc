# Snakemake script: Z and shear stress vs strain for every density of one system.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.strain import z_stress_figure
from analysis.io.table import read_table

series = [read_table(p) for p in snakemake.input.series]
z_stress_figure(series, [float(p) for p in snakemake.params.phis],
                dim=int(snakemake.wildcards.dim[0]),
                png=snakemake.output.png, table=snakemake.output.csv,
                z_column=snakemake.params.z_column)
