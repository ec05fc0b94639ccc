# Snakemake script: force and gap exponents in strain windows, marginal strain (Fig. 4(b),(e),(f), S5-S7).
import sys

import numpy as np

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.common import group_by_density
from analysis.io.table import write_rows
from analysis.figures.thresholds import marginal_stability_figure
from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.observables.force_distribution import solved_magnitudes
from analysis.observables.force_series import force_series
from analysis.observables.jamming import (
    Transition,
    isostatic_transition,
    jamming_transition,
    summarize_transitions,
)
from analysis.observables.stability import TABLE_HEADER, marginal_strain, strain_windows, table_row, window_statistics, z_windows
from analysis.io.table import read_table

dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in snakemake.params.phis]
ranges = snakemake.params.ranges
z_column = snakemake.params.z_column
z_edges = list(snakemake.params.z_windows["edges"]) if snakemake.params.z_windows else []
MAX_GAP_FRAMES = 40
z_rows = []
runs = group_by_density(phis, zip(snakemake.input.forces, snakemake.input.networks, snakemake.input.series))
by_phi, thresholds = {}, {"BCM jamming, mu = inf": {}, f"Z = D + 1 = {dim + 1}": {}, "marginal": {}}
for phi, files in runs.items():
    solved = []     # (strain, load-bearing Z, magnitudes of the frame's solutions, network path, frame)
    jam, iso = [], []
    frame_z = []    # (Z, strain, network path, frame) of every network frame: the Z windows
    for forces_path, net_path, series_path in files:
        series = read_table(series_path)
        frame_z += [(z, g, net_path, k) for k, (z, g) in enumerate(zip(series[z_column], series["strain"]))]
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
        fd, gs, row = window_statistics(f"{phi:.3f}", [m for r in rows for m in r[2]], frames, ranges)
        strain = [r[0] for r in rows]
        z = [r[1] for r in rows]
        windows.append(dict(strain_lo=min(strain), strain_hi=max(strain), z_lo=min(z), z_hi=max(z),
                            forces=fd, gaps=gs, row=row))
    by_phi[phi] = windows
    if z_edges and abs(phi - snakemake.params.z_windows["phi"]) < 1e-9:
        # the paper's own windows: every frame whose Z lies in the window (g(r)), the
        # solved ones among them (P(f)); at most MAX_GAP_FRAMES frames each for g(r)
        mags = {(r[3], r[4]): r[2] for r in solved}
        for lo, hi, idx in zip(z_edges, z_edges[1:] + [float("inf")], z_windows([f[0] for f in frame_z], z_edges)):
            chosen = [frame_z[i] for i in idx]
            sample = [chosen[i] for i in np.unique(np.linspace(0, len(chosen) - 1, MAX_GAP_FRAMES).astype(int))] if chosen else []
            frames = []
            for path in sorted({c[2] for c in sample}):
                frames += read_network(path, frames=sorted(c[3] for c in sample if c[2] == path)).frames
            solved_here = [mags[(c[2], c[3])] for c in chosen if (c[2], c[3]) in mags]
            _, _, row = window_statistics(f"{phi:.3f}", [m for ms in solved_here for m in ms], frames, ranges)
            strain = [c[1] for c in chosen]
            z_rows.append([phi, lo, hi, min(strain, default=np.nan), max(strain, default=np.nan), len(chosen),
                           len(solved_here), *table_row(row)[1:]])
    g = marginal_strain([w["strain_lo"] for w in windows], [w["row"].stable for w in windows])
    thresholds["marginal"][phi] = summarize_transitions(
        [Transition(g, "found") if np.isfinite(g) else Transition(g, "never")])
# the showcase: the lowest density with at least two windows (closest to the transition)
candidates = [phi for phi, ws in by_phi.items() if len(ws) >= 2] or list(by_phi)
z_header = ["phi", "z_window_lo", "z_window_hi", "strain_lo", "strain_hi", "n_frames", "n_solved", *TABLE_HEADER[1:]]
z_drawn = [dict(zip(z_header, row), z_lo=row[1], z_hi=row[2]) for row in z_rows]
marginal_stability_figure(by_phi, min(candidates), thresholds, dim, snakemake.params.gamma_max,
                          png=snakemake.output.png, table=snakemake.output.csv, z_windows=z_drawn)
write_rows(snakemake.output.z_windows, z_header, z_rows)
