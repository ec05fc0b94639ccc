"""What accuracy costs: one record per setting of a sweep, from the files the workflow wrote.

Every time comes from the workflow itself: Snakemake benchmark files (wall seconds of a
job) and the solvers' own timers (per-solution ``wall_time_s`` of force files, the
pebble game's stage timers in rigidity files).  Failures are counted, not dropped:
``n_unconverged`` minimiser steps (kept with allow_unconverged), and force-balance frames
whose status is neither solved nor unjammed.
"""

import csv
import json

import numpy as np

from analysis.forces.ensemble import mean_pairwise_angle
from analysis.io.force_file import read_forces
from analysis.io.rigidity_file import read_rigidity
from analysis.io.table import read_table
from analysis.observables.force_distribution import force_distribution, force_magnitudes
from analysis.observables.force_series import force_series
from analysis.observables.grouping import group_by_density
from analysis.observables.jamming import jamming_transition
from analysis.io.statuses import RESULTS, SOLVED, UNJAMMED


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
    frames = read_forces(forces_path).frames
    status = [f.status for f in frames]
    return {"n_frames_solved": status.count(SOLVED), "n_frames_unjammed": status.count(UNJAMMED),
            "n_frames_failed": sum(x not in RESULTS for x in status)}


def contacts_record(series_path, forces_path, strain_min):
    """Z of a contact definition and how many of its contacts carry load in the solutions."""
    s = read_table(series_path)
    frames = read_forces(forces_path).frames
    bearing = [float(np.mean(f.n_load_bearing)) / len(f.contacts)
               for f in frames if f.status == SOLVED and len(f.contacts)]
    return {"z_ss": steady(s, "z", strain_min), "z_all_ss": steady(s, "z_all", strain_min),
            "load_bearing_fraction": float(np.mean(bearing)) if bearing else float("nan"),
            **_force_status_counts(forces_path)}


def forces_record(forces_path, job_benchmark):
    """Time per solution (solver timers: the frame's set-up, e.g. the null-space SVD,
    shared over its solutions, plus each solve and polish) and residuals of one
    force-balance setting."""
    frames = read_forces(forces_path).frames
    times = np.array([(f.attrs.get("setup_time_s", 0.0) + np.sum(f.wall_time_s)) / len(f.wall_time_s)
                      for f in frames if len(f.wall_time_s)])
    solved = [f for f in frames if f.status == SOLVED]
    rel = [float(np.max(f.rel_residual)) for f in solved]
    unpol = [float(np.max(f.residual_unpolished / f.mean_force)) for f in solved]
    return {"seconds_per_solution": float(times.mean()) if times.size else float("nan"),
            "job_seconds": benchmark_seconds(job_benchmark),
            "rel_residual_max": max(rel) if rel else float("nan"),
            "rel_residual_unpolished_max": max(unpol) if unpol else float("nan"),
            **_force_status_counts(forces_path)}


def solutions_records(ensemble_paths, counts, theta_range, rng=None):
    """alpha_mean and theta with their statistical errors against the number S of
    solutions per frame, from the first S solutions of every frame of the ensembles;
    the time is S x the mean solver time per solution."""
    frames = [f for p in ensemble_paths for f in read_forces(p).frames if f.status == SOLVED]
    out = []
    for S in counts:
        use = [f for f in frames if len(f.normal) >= S]
        if not use:          # no solved frame (unjammed networks): say so, do not drop S
            out.append({"solutions": S, "n_frames": 0, "alpha_mean": np.nan, "alpha_error": np.nan,
                        "theta": np.nan, "theta_error": np.nan, "seconds_per_frame": np.nan})
            continue
        alphas = []
        for f in use:
            F = np.concatenate([f.normal[:S], f.tangential[:S].reshape(S, -1)], axis=1)
            alphas.append(mean_pairwise_angle(F))
        a = np.asarray(alphas, float)
        fd = force_distribution([m for f in use for m in force_magnitudes(f.normal[:S], f.tangential[:S])],
                                theta_range, (1e-4, 2e-2))
        t = np.mean([np.sum(f.wall_time_s[:S]) for f in use])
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
        for f in read_rigidity(p).frames:
            for k in per:
                per[k].append(f.attrs.get(k, np.nan))
    return {**{k: float(np.nanmean(v)) for k, v in per.items()},
            "job_seconds": float(np.mean([benchmark_seconds(b) for b in rigidity_benchmarks]))}


def method_residuals(phis, paths, methods):
    """The paper's methods side by side (SI Fig. S1(b)): {method: {phi: dict(mean_force,
    rel_unpolished (residual before the polish / <f_c>), rel_polished, status)}} over every
    solution of the runs' files ``forces_<method>.h5`` (densities ``phis``)."""
    by_method = {}
    for method in methods:
        files = [p for p in paths if str(p).endswith(f"forces_{method}.h5")]
        by_phi = {}
        for phi, group in group_by_density(phis, files).items():
            d = {"mean_force": [], "rel_unpolished": [], "rel_polished": [], "status": []}
            for path in group:
                for f in read_forces(path).frames:
                    d["status"] += f.statuses
                    for fc, unpol, rel in zip(f.mean_force, f.residual_unpolished, f.rel_residual):
                        d["mean_force"].append(fc)
                        d["rel_unpolished"].append(unpol / fc if fc > 0 else float("nan"))
                        d["rel_polished"].append(rel)
            by_phi[phi] = d
        by_method[method] = by_phi
    return by_method


def accuracy_study(runs, files, aqs, gamma_max, strain_min, contacts, forces, mus, solutions, theta_range,
                   sizes, n_2d, scene_aqs):
    """The accuracy figure's records from the sweep's files.

    ``runs``: the 3D runs (one label each); ``files``: {name: list of paths}, where the
    per-variant lists hold one file per run for each variant in turn (aqs_series,
    aqs_bench, aqs_forces per ``aqs`` variant; contacts_series, contacts_forces per
    ``contacts`` variant; forces, forces_bench per (``forces`` variant, mu)), ensembles
    the solution-count sweep, and sizes_* one file per 2D run for each of ``sizes`` in
    turn (``n_2d`` runs per size; sizes_thresholds one per size).  ``gamma_max``: {aqs
    variant: its gamma_max}; ``scene_aqs``: the scene's aqs section (the label of the
    "scene" variant).  Returns (aqs, contacts, forces, solutions, sizes) records."""
    n = len(runs)

    def chunk(name, k):
        return list(files[name])[k * n:(k + 1) * n]

    aqs_records = {}
    for k, v in enumerate(aqs):
        aqs_records[v] = [dict(aqs_record(s, b, f, gamma_max[v], strain_min), system=r)
                          for s, b, f, r in zip(chunk("aqs_series", k), chunk("aqs_bench", k),
                                                chunk("aqs_forces", k), runs)]
    contacts_records = {v: [dict(contacts_record(s, f, strain_min), system=r)
                            for s, f, r in zip(chunk("contacts_series", k), chunk("contacts_forces", k), runs)]
                        for k, v in enumerate(contacts)}
    forces_records, k = {}, 0
    for v in forces:
        for mu in mus:
            forces_records[(v, mu)] = [dict(forces_record(f, b), system=r)
                                       for f, b, r in zip(chunk("forces", k), chunk("forces_bench", k), runs)]
            k += 1
    size_records = {}
    for j, N in enumerate(sizes):
        sl = slice(j * n_2d, (j + 1) * n_2d)
        with open(list(files["sizes_thresholds"])[j]) as fh:     # one 2D density: one file per N
            th = json.load(fh)
        size_records[N] = {
            **rigidity_record(list(files["sizes_rigidity"])[sl], list(files["sizes_rigidity_bench"])[sl]),
            "aqs_seconds": float(np.mean([benchmark_seconds(b) for b in list(files["sizes_aqs_bench"])[sl]])),
            "forces_seconds": float(np.mean([benchmark_seconds(b) for b in list(files["sizes_forces_bench"])[sl]])),
            "z_rigid": th["percolates_rigid_all"]["z"], "z_stressed": th["percolates_stressed_all"]["z"]}
    label = f"scene: dgamma={scene_aqs['dgamma']:g}, ftol={scene_aqs['ftol']:g}, epp_tol={scene_aqs['epp_tol']:g}"
    aqs_records = {(label if v == "scene" else v): r for v, r in aqs_records.items()}
    return (aqs_records, contacts_records, forces_records,
            solutions_records(files["ensembles"], solutions, theta_range), size_records)
