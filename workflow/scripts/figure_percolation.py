# Snakemake script: 2D rigidity percolation against strain and Z, cluster sizes (Fig. 5(b),(d), S11-S13).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.rigidity import percolation_figure
from analysis.observables.strain_series import read_series_csv

phis = [float(p) for p in snakemake.params.phis]
by_phi = {phi: dict(strain=read_series_csv(s), z=read_series_csv(z), sizes=read_series_csv(n),
                   sizes_dz=read_series_csv(d))
          for phi, s, z, n, d in zip(phis, snakemake.input.strain, snakemake.input.z, snakemake.input.sizes,
                                     snakemake.input.sizes_dz)}
showcase = snakemake.params.showcase if snakemake.params.showcase in by_phi else sorted(by_phi)[len(by_phi) // 2]
percolation_figure(by_phi, showcase, png=snakemake.output.png, table=snakemake.output.csv)
