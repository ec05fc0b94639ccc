"""What accuracy costs: one record per setting of a sweep, from the files the workflow wrote.

Every time comes from the workflow itself: Snakemake benchmark files (wall seconds of a
job) and the solvers' own timers (per-solution ``wall_time_s`` of force files, the
pebble game's stage timers in rigidity files).  Failures are counted, not dropped:
``n_unconverged`` minimiser steps (kept with allow_unconverged), and force-balance frames
whose status is neither solved nor unjammed.
"""

import csv

import numpy as np

from analysis.forces.ensemble import mean_pairwise_angle
from analysis.io.force_file import read_forces
from analysis.io.rigidity_file import read_rigidity
from analysis.observables.force_distribution import force_distribution, force_magnitudes
from analysis.observables.force_series import force_series
from analysis.observables.jamming import jamming_transition
from analysis.io.table import read_table


def benchmark_seconds(path):
    """Wall seconds of a job from its Snakemake benchmark file."""
    with open(path) as fh:
        return float(next(csv.DictReader(fh, delimiter="\t"))["s"])


def steady(series, column, strain_min):
    v = np.asarray(series[column], float)[np.asarray(series["strain"]) >= strain_min]
    return float(np.nanmean(v)) if v.size else float("nan")


def aqs_record(series_path, aqs_benchmark, forces_path, gamma_max, strain_min):
    """Cost and outcome of one AQS run: seconds per unit strain, steady-state Z, the
    minimiser's residual |F|, unconverged steps, and the jamming strain found downstream."""
    s = read_table(series_path)
    fs = force_series(forces_path)
    t = jamming_transition(fs["strain"], fs["mean_force"])
    retry = np.asarray(s["min_retry"], float)
    return {"seconds_per_strain": benchmark_seconds(aqs_benchmark) / gamma_max,
            "z_ss": steady(s, "z", strain_min), "z_all_ss": steady(s, "z_all", strain_min),
            "fnorm_median": float(np.nanmedian(s["fnorm"])), "fnorm_max": float(np.nanmax(s["fnorm"])),
            "n_steps": int(retry.size), "n_fire_retry": int(np.sum(retry == 1)),
            "n_unconverged": int(np.sum(retry == 2)),
            "jamming_strain": t.strain, "jamming_kind": t.kind,
            **_force_status_counts(forces_path)}


def _force_status_counts(forces_path):
    _, frames = read_forces(forces_path)
    status = [f["attrs"]["status"] for f in frames]
    return {"n_frames_solved": status.count("solved"), "n_frames_unjammed": status.count("unjammed"),
            "n_frames_failed": sum(x not in ("solved", "unjammed") for x in status)}


def contacts_record(series_path, forces_path, strain_min):
    """Z of a contact definition and how many of its contacts carry load in the solutions."""
    s = read_table(series_path)
    _, frames = read_forces(forces_path)
    bearing = [float(np.mean(f["n_load_bearing"])) / len(f["contacts"])
               for f in frames if f["attrs"]["status"] == "solved" and len(f["contacts"])]
    return {"z_ss": steady(s, "z", strain_min), "z_all_ss": steady(s, "z_all", strain_min),
            "load_bearing_fraction": float(np.mean(bearing)) if bearing else float("nan"),
            **_force_status_counts(forces_path)}


def forces_record(forces_path, job_benchmark):
    """Time per solution (solver timers: the frame's set-up, e.g. the null-space SVD,
    shared over its solutions, plus each solve and polish) and residuals of one
    force-balance setting."""
    _, frames = read_forces(forces_path)
    times = np.array([(f["attrs"].get("setup_time_s", 0.0) + np.sum(f["wall_time_s"])) / len(f["wall_time_s"])
                      for f in frames if len(f["wall_time_s"])])
    solved = [f for f in frames if f["attrs"]["status"] == "solved"]
    rel = [float(np.max(f["rel_residual"])) for f in solved]
    unpol = [float(np.max(f["residual_unpolished"] / f["mean_force"])) for f in solved]
    return {"seconds_per_solution": float(times.mean()) if times.size else float("nan"),
            "job_seconds": benchmark_seconds(job_benchmark),
            "rel_residual_max": max(rel) if rel else float("nan"),
            "rel_residual_unpolished_max": max(unpol) if unpol else float("nan"),
            **_force_status_counts(forces_path)}


def solutions_records(ensemble_paths, counts, theta_range, rng=None):
    """alpha_mean and theta with their statistical errors against the number S of
    solutions per frame, from the first S solutions of every frame of the ensembles;
    the time is S x the mean solver time per solution."""
    frames = [f for p in ensemble_paths for f in read_forces(p)[1] if f["attrs"]["status"] == "solved"]
    out = []
    for S in counts:
        use = [f for f in frames if len(f["normal"]) >= S]
        if not use:          # no solved frame (unjammed networks): say so, do not drop S
            out.append({"solutions": S, "n_frames": 0, "alpha_mean": np.nan, "alpha_error": np.nan,
                        "theta": np.nan, "theta_error": np.nan, "seconds_per_frame": np.nan})
            continue
        alphas = []
        for f in use:
            F = np.concatenate([f["normal"][:S], f["tangential"][:S].reshape(S, -1)], axis=1)
            alphas.append(mean_pairwise_angle(F))
        a = np.asarray(alphas, float)
        fd = force_distribution([m for f in use for m in force_magnitudes(f["normal"][:S], f["tangential"][:S])],
                                theta_range, (1e-4, 2e-2))
        t = np.mean([np.sum(f["wall_time_s"][:S]) for f in use])
        out.append({"solutions": S, "n_frames": len(use), "alpha_mean": float(np.nanmean(a)) if S > 1 else np.nan,
                    "alpha_error": float(np.nanstd(a) / np.sqrt(a.size)) if S > 1 else np.nan,
                    "theta": fd.theta.exponent, "theta_error": fd.theta.error,
                    "seconds_per_frame": float(t)})
    return out


def rigidity_record(rigidity_paths, rigidity_benchmarks):
    """Pebble game, clusters and percolation seconds per frame (their own timers) and the
    job's wall time, over the runs of one size."""
    per = {"time_game_s": [], "time_clusters_s": [], "time_percolation_s": []}
    for p in rigidity_paths:
        for f in read_rigidity(p)[1]:
            for k in per:
                per[k].append(f["attrs"].get(k, np.nan))
    return {**{k: float(np.nanmean(v)) for k, v in per.items()},
            "job_seconds": float(np.mean([benchmark_seconds(b) for b in rigidity_benchmarks]))}
