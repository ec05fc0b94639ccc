# Snakemake script: the protocol study's figure and tables (analysis.observables.protocol_study).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.protocol import protocol_figure
from analysis.observables.protocol_study import protocol_study

par, inp = snakemake.params, snakemake.input
records, rows = protocol_study(par.runs, inp.series, inp.forces, inp.bench, inp.forces_mu1, par.steady_min)
protocol_figure(records, rows, par.settings, "scene", par.curve_phi, par.gamma_max, snakemake.output.png,
                snakemake.output.csv, snakemake.output.md)
