# Snakemake script: 2D rigidity percolation against strain and Z, cluster sizes (Fig. 5(b),(d), S11-S13).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.rigidity import percolation_figure
from analysis.io.table import read_table

inp = snakemake.input
by_phi = {float(phi): dict(strain=read_table(s), z=read_table(z), sizes=read_table(n), sizes_dz=read_table(d))
          for phi, s, z, n, d in zip(snakemake.params.phis, inp.strain, inp.z, inp.sizes, inp.sizes_dz)}
percolation_figure(by_phi, snakemake.params.showcase, png=snakemake.output.png, table=snakemake.output.csv)
