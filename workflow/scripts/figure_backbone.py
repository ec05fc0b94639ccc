# Snakemake script: the load-bearing backbone against strain and Z, its percolation strain
# beside the BCM jamming strain, and (2D) its overlap with the over-constrained discs.
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.backbone import backbone_figure
from analysis.io.table import read_table
from analysis.observables.backbone_series import backbone_study

par, inp = snakemake.params, snakemake.input
phis = [float(p) for p in par.phis]
study = backbone_study(phis, par.mus, inp.backbones, inp.forces, inp.rigidity, jamming=inp.jamming)
backbone_figure(study.series, [read_table(p) for p in inp.series], study.overlaps, study.thresholds,
                study.agreement, phis, int(snakemake.wildcards.dim[0]), par.gamma_max, png=snakemake.output.png,
                table=snakemake.output.csv, thresholds_table=snakemake.output.thresholds,
                z_column=par.z_column)
