# Snakemake script: stress anisotropy (BCM, mu = inf) and fabric anisotropy vs strain (Fig. 3(b), S14).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.forces import anisotropy_figure
from analysis.observables.force_series import anisotropy_by_density

dim = int(snakemake.wildcards.dim[0])
stress, fabric, z_strain = anisotropy_by_density([float(p) for p in snakemake.params.phis],
                                                 snakemake.input.series, snakemake.input.forces, dim)
anisotropy_figure(stress, fabric, z_strain, dim, png=snakemake.output.png, table=snakemake.output.csv)
