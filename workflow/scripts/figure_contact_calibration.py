# Snakemake script: the pre-registered calibration of the contact gap (docs/claims.md).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.contact_scan import calibration_report
from analysis.io.table import read_table
from analysis.observables.paper_values import PAPER

p = snakemake.params
calibration_report([read_table(f) for f in snakemake.input.scans], p.seeds, PAPER["s5_steady_z"],
                   3, p.N, p.phi, snakemake.output.md, snakemake.output.csv, points=PAPER["s5_points"])
