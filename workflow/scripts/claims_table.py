# Snakemake script: the claims table (analysis.observables.claims): reads the runs' series
# and force files and the figure tables, calls all_claims, writes CSV and Markdown.
import csv
import json
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.io.table import write_rows
from analysis.io.atomic import atomic_path
from analysis.observables.claims import COLUMNS, Run, all_claims, as_rows, markdown
from analysis.observables.force_series import force_series
from analysis.io.table import read_table


def table(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


par, inp = snakemake.params, snakemake.input
runs = [Run(dim, N, phi, seed, read_table(series), {mu: force_series(p) for mu, p in forces.items()})
        for dim, N, phi, seed, series, forces in par.runs]
dims = [int(d[0]) for d in par.dims]
percolation, files = {}, iter(inp.percolation)
for N, entries in par.percolation.items():
    percolation[int(N)] = {float(phi): (read_table(next(files)), read_table(next(files)), n)
                           for phi, n in entries}
ensemble = {d: table(p) for d, p in zip(dims, inp.ensemble)}
# configurations behind each Table 1 density: the ensemble's steady-state frames
n_conf = {round(float(r["phi"]), 3): int(float(r["n_frames"])) for r in ensemble.get(3, [])}
claims = all_claims(
    runs, list(par.mus), ensemble=ensemble,
    table1=table(inp.table1[0]) if inp.table1 else [], n_configurations=n_conf,
    stress_correlation=table(inp.stress_correlation[0]) if inp.stress_correlation else [],
    dem={d: table(p) for d, p in zip(dims, inp.dem)},
    windows=table(inp.windows[0]) if inp.windows else [],
    z_windows=table(inp.z_windows[0]) if inp.z_windows else [],
    percolation=percolation,
    critical_z=json.loads(open(inp.critical_z[0]).read()) if inp.critical_z else None,
    cluster_sizes_dz=read_table(inp.cluster_sizes_dz[0]) if inp.cluster_sizes_dz else None,
    z_curve_phi=par.z_curve_phi, cluster_phi=par.cluster_phi, rigidity_step=par.rigidity_step)
write_rows(snakemake.output.csv, COLUMNS, as_rows(claims))
with atomic_path(snakemake.output.md) as tmp:
    with open(tmp, "w") as fh:
        fh.write(markdown(claims, f"Claims of the paper against scene {snakemake.wildcards.scene}"))
