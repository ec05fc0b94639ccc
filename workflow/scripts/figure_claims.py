# Snakemake script: the claims table (analysis.observables.claims): reads the runs' series
# and force files and the figure tables, calls all_claims, writes CSV and Markdown.
import json
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.io.atomic import atomic_path
from analysis.io.table import read_rows, read_table, write_rows
from analysis.observables.claims import Run, all_claims
from analysis.observables.claims_table import COLUMNS, as_rows, markdown, read_percolation
from analysis.observables.dem_compare import DEM_COLUMNS
from analysis.observables.ensemble_stats import ENSEMBLE_COLUMNS
from analysis.observables.force_series import force_series
from analysis.observables.stability import TABLE_HEADER, WINDOW_HEADER, Z_WINDOW_HEADER
from analysis.observables.stress_correlation import FAR_FIELD_COLUMNS

par, inp = snakemake.params, snakemake.input
runs = [Run(dim, N, phi, seed, read_table(series), {mu: force_series(p) for mu, p in forces.items()},
            {mu: force_series(p) for mu, p in jamming.items()}, read_table(dem) if dem else None)
        for dim, N, phi, seed, series, forces, jamming, dem in par.runs]
dims = [int(d[0]) for d in par.dims]
ensemble = {d: read_rows(p, ENSEMBLE_COLUMNS) for d, p in zip(dims, inp.ensemble)}
claims = all_claims(
    runs, list(par.mus), ensemble=ensemble,
    table1=read_rows(inp.table1[0], TABLE_HEADER) if inp.table1 else [],
    stress_correlation=read_rows(inp.stress_correlation[0], FAR_FIELD_COLUMNS) if inp.stress_correlation else [],
    dem={d: read_rows(p, DEM_COLUMNS) for d, p in zip(dims, inp.dem)},
    windows=read_rows(inp.windows[0], WINDOW_HEADER) if inp.windows else [],
    z_windows=read_rows(inp.z_windows[0], Z_WINDOW_HEADER) if inp.z_windows else [],
    percolation=read_percolation(par.percolation, inp.percolation),
    critical_z=json.loads(open(inp.critical_z[0]).read()) if inp.critical_z else None,
    cluster_sizes_dz=read_table(inp.cluster_sizes_dz[0]) if inp.cluster_sizes_dz else None,
    z_curve_phi=par.z_curve_phi, cluster_phi=par.cluster_phi, rigidity_step=par.rigidity_step,
    dem_erate=par.dem_erate)
write_rows(snakemake.output.csv, COLUMNS, as_rows(claims))
with atomic_path(snakemake.output.md) as tmp:
    with open(tmp, "w") as fh:
        fh.write(markdown(claims, f"Claims of the paper against scene {snakemake.wildcards.scene}"))
