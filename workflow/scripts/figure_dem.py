# Snakemake script: BCM vs DEM forces for every DEM run of the scene.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.dem_compare import compare_dem
from analysis.figures import dem_figure
from analysis.forces_io import read_forces
from analysis.network import read_network

comparisons = []
for net_path, forces_path in zip(snakemake.input.networks, snakemake.input.forces):
    frame = read_network(net_path).frames[-1]
    _, frames = read_forces(forces_path)
    comparisons.append(compare_dem(frame, frames[-1]))
dem_figure(comparisons, snakemake.params.labels, snakemake.output.png, snakemake.output.csv)
