# Snakemake script: BCM vs DEM forces for every DEM run of the scene.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.strain import dem_figure
from analysis.observables.dem_compare import dem_comparisons

dem_figure(dem_comparisons(snakemake.input.networks, snakemake.input.forces), snakemake.params.labels,
           snakemake.output.png, snakemake.output.csv)
