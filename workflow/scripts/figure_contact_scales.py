# Snakemake script: the physical scales of the contact rule (DEM overlaps, near-contact load).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.contact_scan import contact_scales_report

p = snakemake.params
contact_scales_report(p.dem, p.forces, p.band[0], p.band[1], snakemake.output.md, snakemake.output.csv)
