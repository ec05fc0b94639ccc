# Snakemake script: force and gap exponents in strain windows, marginal strain (Fig. 4(b),(e),(f), S5-S7).
import sys

import numpy as np

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.common import group_by_density
from analysis.figures.thresholds import marginal_stability_figure
from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.observables.force_distribution import (
    force_distribution,
    solved_magnitudes,
)
from analysis.observables.force_series import force_series
from analysis.observables.jamming import (
    Transition,
    isostatic_transition,
    jamming_transition,
    summarize_transitions,
)
from analysis.observables.pair_correlation import gap_statistics
from analysis.observables.stability import StabilityRow, marginal_strain, strain_windows
from analysis.observables.strain_series import read_series_csv

dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in snakemake.params.phis]
ranges = snakemake.params.ranges
runs = group_by_density(phis, zip(snakemake.input.forces, snakemake.input.networks, snakemake.input.series))
by_phi, thresholds = {}, {"BCM jamming, mu = inf": {}, f"Z = D + 1 = {dim + 1}": {}, "marginal": {}}
for phi, files in runs.items():
    solved = []     # (strain, load-bearing Z, magnitudes of the frame's solutions, network path, frame)
    jam, iso = [], []
    for forces_path, net_path, series_path in files:
        series = read_series_csv(series_path)
        fs = force_series(forces_path)
        jam.append(jamming_transition(fs["strain"], fs["mean_force"]))
        iso.append(isostatic_transition(series["strain"], series["z"], dim))
        for f in read_forces(forces_path)[1]:
            mags = solved_magnitudes([f])
            if mags and np.mean(mags[0]) > 0:
                k = f["network_frame"]
                solved.append((f["strain"], float(np.mean(f["z_load_bearing"])), mags, net_path, k))
    thresholds["BCM jamming, mu = inf"][phi] = summarize_transitions(jam)
    thresholds[f"Z = D + 1 = {dim + 1}"][phi] = summarize_transitions(iso)
    windows = []
    for idx in strain_windows([s[0] for s in solved], snakemake.params.windows) if solved else []:
        rows = [solved[i] for i in idx]
        frames = []
        for path in sorted({r[3] for r in rows}):
            frames += read_network(path, frames=sorted(r[4] for r in rows if r[3] == path)).frames
        fd = force_distribution([m for r in rows for m in r[2]], ranges["theta"], ranges["theta_b"])
        gs = gap_statistics(frames, ranges["gap"])
        strain = [r[0] for r in rows]
        z = [r[1] for r in rows]
        windows.append(dict(strain_lo=min(strain), strain_hi=max(strain), z_lo=min(z), z_hi=max(z),
                            forces=fd, gaps=gs,
                            row=StabilityRow(f"{phi:.3f}", gs.gamma_g, gs.gamma_g_error, fd.theta.exponent,
                                             fd.theta.error, fd.theta_b.exponent, fd.theta_b.error)))
    by_phi[phi] = windows
    g = marginal_strain([w["strain_lo"] for w in windows], [w["row"].stable for w in windows])
    thresholds["marginal"][phi] = summarize_transitions(
        [Transition(g, "found") if np.isfinite(g) else Transition(g, "never")])
# the showcase: the lowest density with at least two windows (closest to the transition)
candidates = [phi for phi, ws in by_phi.items() if len(ws) >= 2] or list(by_phi)
marginal_stability_figure(by_phi, min(candidates), thresholds, dim, snakemake.params.gamma_max,
                          png=snakemake.output.png, table=snakemake.output.csv)
