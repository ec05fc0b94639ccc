# Snakemake script: the accuracy figure from the sweep's files (benchmarks, solver timers).
import json
import sys

import numpy as np

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.accuracy import accuracy_figure
from analysis.observables.accuracy import (
    aqs_record,
    benchmark_seconds,
    contacts_record,
    forces_record,
    rigidity_record,
    solutions_records,
)

inp, par = snakemake.input, snakemake.params
runs = par.runs
n = len(runs)


def chunks(files, k):
    return files[k * n:(k + 1) * n]


aqs = {}
for k, v in enumerate(par.aqs):
    aqs[v] = [dict(aqs_record(s, b, f, par.gamma_max[v], par.strain_min), system=r)
              for s, b, f, r in zip(chunks(inp.aqs_series, k), chunks(inp.aqs_bench, k),
                                    chunks(inp.aqs_forces, k), runs)]
contacts = {v: [dict(contacts_record(s, f, par.strain_min), system=r)
                for s, f, r in zip(chunks(inp.contacts_series, k), chunks(inp.contacts_forces, k), runs)]
            for k, v in enumerate(par.contacts)}
forces, k = {}, 0
for v in par.forces:
    for mu in par.mus:
        forces[(v, mu)] = [dict(forces_record(f, b), system=r)
                           for f, b, r in zip(chunks(inp.forces, k), chunks(inp.forces_bench, k), runs)]
        k += 1
solutions = solutions_records(inp.ensembles, par.solutions, par.theta_range)
m = par.n_2d
sizes = {}
for j, N in enumerate(par.sizes):
    sl = slice(j * m, (j + 1) * m)
    th = json.load(open(inp.sizes_thresholds[j]))   # one 2D density: one thresholds file per N
    sizes[N] = {**rigidity_record(inp.sizes_rigidity[sl], inp.sizes_rigidity_bench[sl]),
                "aqs_seconds": float(np.mean([benchmark_seconds(b) for b in inp.sizes_aqs_bench[sl]])),
                "forces_seconds": float(np.mean([benchmark_seconds(b) for b in inp.sizes_forces_bench[sl]])),
                "z_rigid": th["percolates_rigid_all"]["z"], "z_stressed": th["percolates_stressed_all"]["z"]}
a = par.scene_settings["aqs"]
scene_label = f"scene: dgamma={a['dgamma']:g}, ftol={a['ftol']:g}, epp_tol={a['epp_tol']:g}"
aqs = {(scene_label if v == "scene" else v): r for v, r in aqs.items()}
accuracy_figure(aqs, contacts, forces, solutions, sizes, png=snakemake.output.png,
                table=snakemake.output.csv, summary_md=snakemake.output.md)
