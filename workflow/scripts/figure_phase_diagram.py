# Snakemake script: threshold strains against density (Fig. 1(d), 5(a), S10(a)).
import json
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.common import Z_LABELS, group_by_density
from analysis.figures.thresholds import phase_diagram_figure
from analysis.observables.force_series import force_series
from analysis.observables.jamming import (
    Transition,
    dem_inertial_number,
    isostatic_transition,
    jamming_transition,
    quasistatic_transition,
    summarize_transitions,
)
from analysis.io.table import read_table

dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in snakemake.params.phis]                  # of the series (every run)
force_phis = [float(p) for p in snakemake.params.force_phis]      # of the force files (forces.seeds)
dem_phis = [float(p) for p in snakemake.params.dem_phis]          # of the DEM shear runs


def summary(transitions, of=phis):
    return {phi: summarize_transitions(ts) for phi, ts in group_by_density(of, transitions).items()}


series = [read_table(p) for p in snakemake.input.series]
z_column = snakemake.params.z_column            # the scene's headline Z convention
summaries = {f"{Z_LABELS[z_column].split(':')[0]} = D + 1 = {dim + 1}":
             summary([isostatic_transition(s["strain"], s[z_column], dim) for s in series])}
n = len(force_phis)
paths = list(snakemake.input.forces)
for k, mu in enumerate(snakemake.params.mus):
    fs = [force_series(p) for p in paths[k * n:(k + 1) * n]]
    summaries[f"BCM jamming, mu = {mu}"] = summary([jamming_transition(f["strain"], f["mean_force"]) for f in fs],
                                                   force_phis)
if snakemake.input.dem:
    dem = [read_table(p) for p in snakemake.input.dem]
    # quasistatic (inertial number < 1e-3): rate-made collisional forces are not jamming
    summaries["DEM jamming, mu = 1"] = summary([
        quasistatic_transition(s["strain"], dem_inertial_number(s, dim, snakemake.params.erate))
        for s in dem], dem_phis)
# 2D: rigid and rigid+stress percolation ("all" = x and y) at P = 1/2, over the seeds
for label, key in (("rigid percolation", "percolates_rigid_all"),
                   ("rigid + stress percolation", "percolates_stressed_all")):
    by_phi = {}
    for phi, path in zip(snakemake.params.threshold_phis, snakemake.input.thresholds):
        g = json.load(open(path))[key]["strain"]
        t = (Transition(float("nan"), "never") if g is None or g != g else
             Transition(float("nan"), "from-start") if g == 0 else Transition(float(g), "found"))
        by_phi[float(phi)] = summarize_transitions([t])
    if by_phi:
        summaries[label] = by_phi
phase_diagram_figure(summaries, sorted(set(phis)), dim, snakemake.params.gamma_max,
                     png=snakemake.output.png, table=snakemake.output.csv)
