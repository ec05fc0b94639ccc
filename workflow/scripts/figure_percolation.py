# Snakemake script: 2D rigidity percolation against strain and Z, cluster sizes (Fig. 5(b),(d), S11-S13).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.rigidity import percolation_figure
from analysis.io.table import read_table

phis = [float(p) for p in snakemake.params.phis]
by_phi = {phi: dict(strain=read_table(s), z=read_table(z), sizes=read_table(n),
                   sizes_dz=read_table(d))
          for phi, s, z, n, d in zip(phis, snakemake.input.strain, snakemake.input.z, snakemake.input.sizes,
                                     snakemake.input.sizes_dz)}
showcase = snakemake.params.showcase if snakemake.params.showcase in by_phi else sorted(by_phi)[len(by_phi) // 2]
percolation_figure(by_phi, showcase, png=snakemake.output.png, table=snakemake.output.csv)
