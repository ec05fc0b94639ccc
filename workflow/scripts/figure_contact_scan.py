# Snakemake script: the contact-rule scan of one system (analysis.figures.contact_scan).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.contact_scan import contact_scan_figure
from analysis.io.table import read_table
from analysis.observables.paper_values import PAPER

dim = int(snakemake.wildcards.dim[0])
points = PAPER["s5_points"] if dim == 3 else (PAPER["fig5c_z"][0],)
contact_scan_figure(snakemake.params.groups, [read_table(f) for f in snakemake.input.scans], dim,
                    snakemake.output.png, snakemake.output.csv, snakemake.params.curve_phi,
                    paper_points=points, paper_steady=PAPER["s5_steady_z"] if dim == 3 else None)
