# Snakemake script: BCM vs DEM forces for every DEM run of the scene.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.strain import dem_figure
from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.observables.dem_compare import compare_dem

comparisons = []
for net_path, forces_path in zip(snakemake.input.networks, snakemake.input.forces):
    frame = read_network(net_path).frames[-1]
    _, frames = read_forces(forces_path)
    comparisons.append(compare_dem(frame, frames[-1]))
dem_figure(comparisons, snakemake.params.labels, snakemake.output.png, snakemake.output.csv)
