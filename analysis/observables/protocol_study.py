"""The protocol study: how the contact rule, the initial state, the strain step and the
stopping rule decide where shear jamming is found.

One record per run and setting (``run_record``), from the files the workflow wrote: the
strain series (every Z convention), the mu = inf force file (the BCM jamming strain and
the load-bearing Z) and the Snakemake benchmark files (wall seconds).  ``summarize``
pools the records of one setting and density over seeds.  Nothing here is tuned to the
paper: the paper's numbers are drawn beside ours by the figure, never used to choose.
"""

from dataclasses import dataclass

import numpy as np

from analysis.io.table import read_table
from analysis.observables.accuracy import benchmark_seconds
from analysis.observables.contacts import (
    Z_CONVENTIONS,  # compared with the load-bearing Z of the solution
)
from analysis.observables.force_series import force_series
from analysis.observables.jamming import (
    isostatic_transition,
    jamming_transition,
    summarize_transitions,
)

# The paper's SI Fig. S5 (3D, phi = 0.61): Z windows against strain windows, drawn for
# reference only: (strain_lo, strain_hi, z_lo, z_hi); steady-state Z 5.175.
PAPER_S5_WINDOWS = ((0.055, 0.088, 3.0, 4.0), (0.088, 0.101, 4.0, 4.3), (0.101, 0.175, 4.3, 5.0))
PAPER_S5_STEADY_Z = 5.175


@dataclass(frozen=True)
class RunRecord:
    setting: str
    dim: int
    phi: float
    seed: int
    jamming: object                 # jamming.Transition of <f_c> at mu = inf
    isostatic: dict                 # {convention: Transition of Z >= D + 1}
    z_start: dict                   # {convention: Z at strain 0}
    z_steady: dict                  # {convention: mean Z over strain >= steady_min}
    z_at_jamming: dict              # {convention: Z at the jamming strain} (NaN if none)
    z_load_bearing_at_jamming: float
    z_load_bearing_steady: float
    solved_steady: float            # fraction of steady-state force frames solved
    seconds: float                  # wall seconds of the run's jobs (init .. forces)
    strain: np.ndarray              # series strain (for the curves)
    z_curve: np.ndarray             # headline-candidate curves: z_all along the strain
    force_strain: np.ndarray
    mean_force: np.ndarray


def _value_at(strain, values, where):
    if not np.isfinite(where):
        return float("nan")
    k = int(np.argmin(np.abs(np.asarray(strain) - where)))
    return float(np.asarray(values)[k])


def run_record(setting, dim, phi, seed, series_path, forces_path, benchmarks, steady_min):
    """Everything the study reports about one run of one setting."""
    s = read_table(series_path)
    f = force_series(forces_path)
    strain = np.asarray(s["strain"], float)
    jam = jamming_transition(f["strain"], f["mean_force"])
    ss = strain >= steady_min
    fss = np.asarray(f["strain"]) >= steady_min
    z_lb = np.asarray(f["z_load_bearing"], float)
    return RunRecord(
        setting=setting, dim=dim, phi=float(phi), seed=int(seed), jamming=jam,
        isostatic={c: isostatic_transition(strain, s[c], dim) for c in Z_CONVENTIONS},
        z_start={c: float(s[c][0]) for c in Z_CONVENTIONS},
        z_steady={c: float(np.mean(s[c][ss])) if ss.any() else float("nan") for c in Z_CONVENTIONS},
        z_at_jamming={c: _value_at(strain, s[c], jam.strain) for c in Z_CONVENTIONS},
        z_load_bearing_at_jamming=_value_at(f["strain"], z_lb, jam.strain),
        z_load_bearing_steady=float(np.nanmean(z_lb[fss])) if fss.any() else float("nan"),
        solved_steady=float(np.mean(np.asarray(f["solved"])[fss])) if fss.any() else float("nan"),
        seconds=float(sum(benchmark_seconds(p) for p in benchmarks)),
        strain=strain, z_curve=np.asarray(s["z_all"], float),
        force_strain=np.asarray(f["strain"], float), mean_force=np.asarray(f["mean_force"], float))


def _mean_std(values):
    v = np.asarray([x for x in values if np.isfinite(x)], float)
    return (float(v.mean()), float(v.std())) if v.size else (float("nan"), float("nan"))


def summarize(records):
    """One row per (setting, dim, phi): means over seeds (std as the spread)."""
    groups = {}
    for r in records:
        groups.setdefault((r.setting, r.dim, r.phi), []).append(r)
    rows = []
    for (setting, dim, phi), rs in groups.items():
        jam = summarize_transitions([r.jamming for r in rs])
        row = {"setting": setting, "dim": dim, "phi": phi, "n_seeds": len(rs),
               "gamma_J": jam.mean, "gamma_J_std": jam.std, "n_found": jam.n_found,
               "n_from_start": jam.n_from_start, "n_never": jam.n_never}
        for c in Z_CONVENTIONS:
            iso = summarize_transitions([r.isostatic[c] for r in rs])
            row[f"gamma_iso_{c}"], row[f"gamma_iso_{c}_std"] = iso.mean, iso.std
            row[f"n_iso_found_{c}"] = iso.n_found
            row[f"{c}_start"] = _mean_std([r.z_start[c] for r in rs])[0]
            row[f"{c}_steady"] = _mean_std([r.z_steady[c] for r in rs])[0]
            row[f"{c}_at_jamming"] = _mean_std([r.z_at_jamming[c] for r in rs])[0]
            # how far the convention's Z = D + 1 strain lies from the jamming strain
            row[f"iso_minus_J_{c}"] = _mean_std([r.isostatic[c].strain - r.jamming.strain
                                                 for r in rs])[0]
        row["z_load_bearing_at_jamming"] = _mean_std([r.z_load_bearing_at_jamming for r in rs])[0]
        row["z_load_bearing_steady"] = _mean_std([r.z_load_bearing_steady for r in rs])[0]
        row["solved_steady"] = _mean_std([r.solved_steady for r in rs])[0]
        row["seconds_per_run"] = _mean_std([r.seconds for r in rs])[0]
        rows.append(row)
    return rows


def protocol_study(runs, series, forces, benchmarks, forces_mu1, steady_min):
    """(records, rows) of the protocol study: a RunRecord per run ``(label, dim text, N,
    phi, seed)`` (its series, mu = inf force file and its 4 stage benchmarks in turn),
    their ``summarize`` rows, and for the scene's own setting the frictional (mu = 1)
    jamming strain beside mu = inf (``forces_mu1``: one file per run labelled "scene")."""
    benchmarks = list(benchmarks)
    records = [run_record(label, int(dim[0]), float(phi), int(seed), series[k], forces[k],
                          benchmarks[4 * k:4 * k + 4], steady_min)
               for k, (label, dim, N, phi, seed) in enumerate(runs)]
    rows = summarize(records)
    mu1 = iter(forces_mu1)
    by_key = {}
    for label, dim, N, phi, seed in runs:
        if label == "scene":
            f = force_series(next(mu1))
            by_key.setdefault((int(dim[0]), float(phi)), []).append(jamming_transition(f["strain"], f["mean_force"]))
    for row in rows:
        ts = by_key.get((row["dim"], row["phi"])) if row["setting"] == "scene" else None
        s = summarize_transitions(ts) if ts else None
        row["gamma_J_mu1"] = s.mean if s else float("nan")
        row["n_found_mu1"] = s.n_found if s else 0
    return records, rows
