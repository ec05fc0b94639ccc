# Snakemake script: the protocol study's figure and tables (analysis.observables.protocol_study).
import sys

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.protocol import protocol_figure
from analysis.observables.force_series import force_series
from analysis.observables.jamming import jamming_transition, summarize_transitions
from analysis.observables.protocol_study import run_record, summarize

runs = snakemake.params.runs
bench = list(snakemake.input.bench)
records = []
for k, (label, dim, N, phi, seed) in enumerate(runs):
    records.append(run_record(label, int(dim[0]), float(phi), int(seed), snakemake.input.series[k],
                              snakemake.input.forces[k], bench[4 * k:4 * k + 4],
                              snakemake.params.steady_min))
rows = summarize(records)
# the frictional (mu = 1) jamming strain of the scene's own settings, beside mu = inf
mu1 = iter(snakemake.input.forces_mu1)
by_key = {}
for label, dim, N, phi, seed in runs:
    if label == "scene":
        f = force_series(next(mu1))
        by_key.setdefault((int(dim[0]), float(phi)), []).append(
            jamming_transition(f["strain"], f["mean_force"]))
for row in rows:
    ts = by_key.get((row["dim"], row["phi"])) if row["setting"] == "scene" else None
    s = summarize_transitions(ts) if ts else None
    row["gamma_J_mu1"] = s.mean if s else float("nan")
    row["n_found_mu1"] = s.n_found if s else 0
protocol_figure(records, rows, snakemake.params.settings, "scene", snakemake.params.curve_phi,
                snakemake.params.gamma_max, snakemake.output.png, snakemake.output.csv,
                snakemake.output.md)
