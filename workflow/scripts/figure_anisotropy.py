# Snakemake script: stress anisotropy (BCM, mu = inf) and fabric anisotropy vs strain (Fig. 3(b), S14).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.common import group_by_density, mean_by_density
from analysis.figures.forces import anisotropy_figure
from analysis.observables.force_series import force_series
from analysis.observables.jamming import isostatic_transition, summarize_transitions
from analysis.io.table import read_table

dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in snakemake.params.phis]
series = [read_table(p) for p in snakemake.input.series]
forces = [force_series(p) for p in snakemake.input.forces]
iso = group_by_density(phis, [isostatic_transition(s["strain"], s["z"], dim) for s in series])
anisotropy_figure(mean_by_density(forces, phis, "stress_anisotropy"),
                  mean_by_density(series, phis, "fabric_anisotropy"),
                  {phi: summarize_transitions(t).mean for phi, t in iso.items()}, dim,
                  png=snakemake.output.png, table=snakemake.output.csv)
