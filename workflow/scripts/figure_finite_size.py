# Snakemake script: finite size of 2D rigidity percolation (S11, Fig. 5(b)): P against strain per N, Z_c against N.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.rigidity import finite_size_figure
from analysis.observables.claims_table import read_percolation
from analysis.observables.finite_size import nearest_density, size_thresholds

percolation = read_percolation(snakemake.params.entries, snakemake.input.tables)
finite_size_figure(percolation, size_thresholds(percolation), nearest_density(percolation, snakemake.params.phi),
                   png=snakemake.output.png, table=snakemake.output.csv)
