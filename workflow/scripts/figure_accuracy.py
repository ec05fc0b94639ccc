# Snakemake script: the accuracy figure from the sweep's files (benchmarks, solver timers).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.accuracy import accuracy_figure
from analysis.observables.accuracy import accuracy_study

par = snakemake.params
aqs, contacts, forces, solutions, sizes = accuracy_study(
    par.runs, dict(snakemake.input.items()), par.aqs, par.gamma_max, par.strain_min, par.contacts, par.forces,
    par.mus, par.solutions, par.theta_range, par.sizes, par.n_2d, par.scene_settings["aqs"])
accuracy_figure(aqs, contacts, forces, solutions, sizes, png=snakemake.output.png,
                table=snakemake.output.csv, summary_md=snakemake.output.md)
