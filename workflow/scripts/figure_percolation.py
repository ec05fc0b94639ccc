# Snakemake script: 2D rigidity percolation against strain and Z, cluster sizes, and P
# against Z in every Z convention (Fig. 5(b),(d), S11-S13).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.rigidity import percolation_figure
from analysis.io.table import read_table

inp = snakemake.input
by_phi = {float(phi): dict(strain=read_table(s), z=read_table(z), sizes=read_table(n), sizes_dz=read_table(d),
                           conventions=read_table(c))
          for phi, s, z, n, d, c in zip(snakemake.params.phis, inp.strain, inp.z, inp.sizes, inp.sizes_dz,
                                        inp.conventions)}
percolation_figure(by_phi, snakemake.params.showcase, png=snakemake.output.png, table=snakemake.output.csv)
