# Snakemake script: threshold strains against density (Fig. 1(d), 5(a), S10(a)).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.thresholds import phase_diagram_figure
from analysis.observables.grouping import split_runs
from analysis.observables.phase_diagram import threshold_summaries

par, inp = snakemake.params, snakemake.input
dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in par.phis]                  # of the series (every run)
summaries = threshold_summaries(dim, phis, inp.series, par.z_column,
                                force_phis=[float(p) for p in par.force_phis],
                                forces=split_runs(inp.forces, par.mus),
                                jamming=split_runs(inp.jamming, par.mus) if inp.jamming else None,
                                dem_phis=[float(p) for p in par.dem_phis], dem=inp.dem, erate=par.erate,
                                thresholds=list(zip(par.threshold_phis, inp.thresholds)))
phase_diagram_figure(summaries, sorted(set(phis)), dim, par.gamma_max,
                     png=snakemake.output.png, table=snakemake.output.csv)
