# Snakemake script: force and gap exponents in strain windows, marginal strain (Fig. 4(b),(e),(f), S5-S7).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.thresholds import marginal_stability_figure
from analysis.io.table import write_rows
from analysis.observables.stability import Z_WINDOW_HEADER, marginal_stability_study

par, inp = snakemake.params, snakemake.input
dim = int(snakemake.wildcards.dim[0])
study = marginal_stability_study([float(p) for p in par.phis], inp.forces, inp.networks, inp.series, dim,
                                 par.windows, par.ranges, par.z_column, par.z_windows or None,
                                 jamming=inp.jamming)
marginal_stability_figure(study.by_phi, study.showcase_phi, study.thresholds, dim, par.gamma_max,
                          png=snakemake.output.png, table=snakemake.output.csv, rows=study.window_rows,
                          z_windows=study.z_window_dicts)
write_rows(snakemake.output.z_windows, Z_WINDOW_HEADER, study.z_rows)
