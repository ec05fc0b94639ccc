# Snakemake script: the 3D force network of one run before, at and after the jamming strain.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.forces import force_network_figure
from analysis.observables.force_network import showcase_records

records, labels = showcase_records(snakemake.input.forces, snakemake.input.backbone, snakemake.input.network)
force_network_figure(records, labels, png=snakemake.output.png, table=snakemake.output.csv)
