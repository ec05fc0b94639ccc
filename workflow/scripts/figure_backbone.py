# Snakemake script: the load-bearing backbone against strain and Z, its percolation strain
# beside the BCM jamming strain, and (2D) its overlap with the over-constrained discs.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.backbone import backbone_figure
from analysis.figures.common import group_by_density
from analysis.observables.backbone_series import (
    agreement_with_forces,
    backbone_series,
    overconstrained_overlap,
)
from analysis.observables.force_series import force_series
from analysis.observables.jamming import (
    jamming_transition,
    percolation_transition,
    summarize_transitions,
)
from analysis.io.table import read_table

dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in snakemake.params.phis]
n = len(phis)
z_series = [read_table(p) for p in snakemake.input.series]
paths, force_paths = list(snakemake.input.backbones), list(snakemake.input.forces)
backbones, overlaps, thresholds, agreement = {}, {}, {}, {}
for k, mu in enumerate(snakemake.params.mus):
    runs = paths[k * n:(k + 1) * n]
    backbones[mu] = [backbone_series(p) for p in runs]
    forces = [force_series(p) for p in force_paths[k * n:(k + 1) * n]]
    label = f"backbone percolates (all), mu = {mu}"
    by_phi = group_by_density(phis, [percolation_transition(s["strain"], s["percolates_all"])
                                     for s in backbones[mu]])
    thresholds[label] = {phi: summarize_transitions(ts) for phi, ts in by_phi.items()}
    thresholds[f"BCM jamming, mu = {mu}"] = {
        phi: summarize_transitions(ts) for phi, ts in
        group_by_density(phis, [jamming_transition(f["strain"], f["mean_force"]) for f in forces]).items()}
    for phi, pairs in group_by_density(phis, [agreement_with_forces(b, f)
                                              for b, f in zip(backbones[mu], forces)]).items():
        agreement[(label, phi)] = tuple(sum(x) for x in zip(*pairs))
    if snakemake.input.rigidity:
        overlaps[mu] = [overconstrained_overlap(b, r) for b, r in zip(runs, snakemake.input.rigidity)]
backbone_figure(backbones, z_series, overlaps, thresholds, agreement, phis, dim, snakemake.params.gamma_max,
                png=snakemake.output.png, table=snakemake.output.csv,
                thresholds_table=snakemake.output.thresholds, z_column=snakemake.params.z_column)
