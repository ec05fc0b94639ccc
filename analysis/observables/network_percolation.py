"""Percolation over the configurations of one density and size -> eight tables
(``python -m analysis percolation``): the runs' rigidity files and series tables read
and checked against each other, :func:`percolation_statistics` over them, and the
tables written together (all of them, or none)."""

import json
import os
from pathlib import Path

import numpy as np

from analysis.io.atomic import atomic_files, atomic_path
from analysis.io.checks import OptionError
from analysis.io.network import NetworkFormatError, read_strains
from analysis.io.paths import check_inputs, check_outputs
from analysis.io.rigidity_file import read_rigidity
from analysis.io.table import read_table, write_rows
from analysis.observables.contacts import Z_CONVENTIONS
from analysis.rigidity.percolation_stats import percolation_by_convention, percolation_statistics

PERCOLATION_OUTPUTS = ("percolation_strain.csv", "percolation_z.csv", "cluster_sizes.csv",
                       "cluster_sizes_dz.csv", "critical_z.json", "thresholds.json",
                       "periodic_correction.json", "percolation_z_conventions.csv")
# P against Z in every Z convention of series.csv (which one the paper's Z_c match)
CONVENTION_FLAGS = ("percolates_rigid_all", "percolates_stressed_all")


def percolation_tables(rigidity_paths, series_paths, output_dir, z_column="z_all"):
    """Check the inputs (one series per rigidity file, each file once, one density and
    size, each series of the same run as its rigidity file), compute, write the eight
    tables into ``output_dir``; returns the PercolationStats and the number of runs."""
    if len(rigidity_paths) != len(series_paths):
        raise OptionError("--series", f"{len(series_paths)} files", f"one per rigidity file "
                          f"({len(rigidity_paths)})")
    check_inputs(*rigidity_paths, *series_paths)
    out = Path(output_dir)
    if out.exists() and not out.is_dir():
        raise OptionError("-o", str(out), "a directory (the eight tables are written into it)")
    check_outputs([out / name for name in PERCOLATION_OUTPUTS], [*rigidity_paths, *series_paths])
    _check_distinct("rigidity", rigidity_paths)
    _check_distinct("--series", series_paths)
    rigidity_files = [read_rigidity(p) for p in rigidity_paths]
    _check_one_ensemble(rigidity_files)
    runs, by_convention = [], {c: [] for c in Z_CONVENTIONS}
    for rigidity_file, rpath, spath in zip(rigidity_files, rigidity_paths, series_paths):
        series = read_table(spath)
        for c in Z_CONVENTIONS:
            if by_convention.get(c) is not None and c in series.columns:
                by_convention[c].append(series[c])
            else:
                by_convention[c] = None             # a series without it: left out
        runs.append((rigidity_file.frames, _series_z(series, z_column, rigidity_file.frames, rpath, spath)))
    st = percolation_statistics(runs)
    with atomic_files():           # the eight tables, or none of them
        _write_tables(out, st, z_column)
        write_conventions_table(out / "percolation_z_conventions.csv", [fr for fr, _ in runs],
                                {c: zs for c, zs in by_convention.items() if zs})
    return st, len(runs)


def _series_z(series, z_column, frames, rpath, spath):
    """The run's Z per network frame, checked to be of the rigidity file's run."""
    if z_column not in series.columns:
        raise NetworkFormatError(f"{spath}: no column {z_column!r}")
    z = series[z_column]
    if max(f.network_frame for f in frames) >= len(z):
        raise NetworkFormatError(f"{spath}: {len(z)} frames, fewer than {rpath} refers to")
    if "z_all" in series.columns:     # the same run: each frame's 2C/N agrees
        for f in frames:
            k = f.network_frame
            z_all = 2.0 * len(f.contacts) / f.n_sites
            if not np.isclose(series["z_all"][k], z_all, rtol=1e-9, atol=0):
                raise NetworkFormatError(
                    f"{spath}: frame {k} has Z_all = 2C/N = {series['z_all'][k]:.6g} but {rpath} "
                    f"has {z_all:.6g}: not the series of the same run")
    return z


def _numbers(path, header, *columns):
    write_rows(path, header, ([f"{x:.10g}" for x in row] for row in np.column_stack(columns)))


def _write_tables(out, st, z_column):
    _numbers(out / "percolation_strain.csv", ["strain", "z"] + st.flags, st.strain, st.z_strain, st.p_strain)
    _numbers(out / "percolation_z.csv", ["z", "frames"] + st.flags, st.z_bins, st.count_z, st.p_z)
    _numbers(out / "cluster_sizes.csv", ["s_low", "s_high", "n_s_rigid", "n_s_stressed"],
             st.sizes[:-1], st.sizes[1:], st.n_s_rigid, st.n_s_stressed)
    _numbers(out / "cluster_sizes_dz.csv", ["s_low", "s_high"] + [f"n_s_dz{d:g}" for d in st.dz],
             st.sizes[:-1], st.sizes[1:], *st.n_s_dz)
    found = st.z_c[np.isfinite(st.z_c)]
    _json(out / "critical_z.json", {
        "flag": "percolates_stressed_one", "z_column": z_column,
        "per_configuration": [None if not np.isfinite(x) else float(x) for x in st.z_c],
        "mean": float(found.mean()) if found.size else None,
        "std": float(found.std(ddof=1)) if found.size > 1 else None,
        "n_found": int(found.size), "dz": list(st.dz)})
    _json(out / "thresholds.json", st.thresholds)
    _json(out / "periodic_correction.json", st.periodic_changes)


def _json(path, value):
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(value, indent=1))


def write_conventions_table(path, frames_per_run, z_per_run):
    """P(rigid, all) and P(rigid + stress, all) against Z in each convention: for each
    convention c the columns c, c_frames, c_p_rigid_all, c_p_stressed_all (bins of its
    own; shorter columns padded with NaN)."""
    per = percolation_by_convention(frames_per_run, z_per_run, CONVENTION_FLAGS)
    header, cols = [], []
    for c, (centres, count, p_z, _) in per.items():
        header += [c, f"{c}_frames", f"{c}_p_rigid_all", f"{c}_p_stressed_all"]
        cols += [centres, count, p_z[:, 0], p_z[:, 1]]
    n = max(len(v) for v in cols)
    padded = [np.concatenate([np.asarray(v, float), np.full(n - len(v), np.nan)]) for v in cols]
    write_rows(path, header, ([f"{x:.10g}" for x in row] for row in zip(*padded)))


def _check_distinct(name, paths):
    """No file given twice (a configuration counted twice biases every probability)."""
    for k, a in enumerate(paths):
        for b in paths[:k]:
            if os.path.samefile(a, b):
                raise OptionError(name, str(a), "one file per configuration",
                                  f"{name}: {a} is given twice (also as {b}): each configuration once")


def _check_one_ensemble(rigidity_files):
    """The rigidity files are of distinct runs of one density and size: read from the
    network each was computed on (its root attributes phi and N) where it is at hand,
    else from the rigidity file's own disc count."""
    first, networks = None, []
    for rf in rigidity_files:
        key = {"N": rf.frames[0].n_sites if rf.frames else None}
        network = rf.attrs.get("network", "")
        if network and os.path.isfile(network):
            twin = next((p for p, n in networks if os.path.samefile(n, network)), None)
            if twin is not None:
                raise OptionError("rigidity", rf.path, "one file per configuration",
                                  f"{rf.path} and {twin} are of the same run ({network}): "
                                  f"each configuration once")
            networks.append((rf.path, network))
            _, attrs, _ = read_strains(network)
            key.update({k: attrs[k] for k in ("phi", "N") if k in attrs})
        if first is None:
            first = (rf.path, key)
        elif any(key[k] != first[1][k] for k in key.keys() & first[1].keys()):
            raise OptionError("rigidity", rf.path, "configurations of one density and size",
                              f"{rf.path} is {_ensemble(key)}, {first[0]} is {_ensemble(first[1])}: "
                              f"percolation pools one density and size")


def _ensemble(key):
    return ", ".join(f"{k} = {v:g}" for k, v in sorted(key.items()) if v is not None)
