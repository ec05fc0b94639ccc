"""Per-frame backbone observables of one backbone file, along the strain, and the overlap
of the backbone with the pebble game's over-constrained discs (2D).

``backbone_series(path)``: per frame the fraction of particles and of contacts in the
backbone, its Z, and whether it percolates (the extended-system definition of the
rigidity analysis: "all" and "one").  A ``numerical-failure`` frame is NaN everywhere;
an ``unjammed`` frame has an empty backbone (0, and does not percolate).

``overconstrained_overlap(backbone_path, rigidity_path)``: on the network frames both
files hold, the Jaccard index |B & O| / |B | O| of the backbone's particles B and the
over-constrained (rigid + stressed) discs O; NaN where both are empty.

``backbone_study``: all of it over the runs of a scene, per mu (the backbone figure).
"""

from dataclasses import dataclass

import numpy as np

from analysis.io.backbone_file import read_backbone
from analysis.io.rigidity_file import read_rigidity
from analysis.io.table import table_of
from analysis.observables.force_series import bcm_jamming, force_series
from analysis.observables.grouping import group_by_density, split_runs
from analysis.observables.jamming import (
    percolation_transition,
    summarize_transitions,
)
from analysis.io.statuses import NUMERICAL_FAILURE, SOLVED

BACKBONE_COLUMNS = ("strain", "network_frame", "solved", "particle_fraction", "contact_fraction",
                    "z_backbone", "percolates_all", "percolates_one")
OVERLAP_COLUMNS = ("strain", "network_frame", "jaccard", "backbone_fraction", "overconstrained_fraction")


def backbone_series(path):
    frames = read_backbone(path).frames
    rows = {c: [] for c in BACKBONE_COLUMNS}
    for f in frames:
        a = f.attrs
        ok = f.status != NUMERICAL_FAILURE
        nan = np.nan
        rows["strain"].append(f.strain)
        rows["network_frame"].append(f.network_frame)
        rows["solved"].append(1.0 if f.status == SOLVED else 0.0)
        rows["particle_fraction"].append(float(np.mean(f.particle)) if ok and len(f.particle) else nan)
        rows["contact_fraction"].append(float(np.mean(f.contact)) if ok and len(f.contact) else nan)
        rows["z_backbone"].append(float(a["z"]) if ok else nan)
        for which in ("all", "one"):
            rows[f"percolates_{which}"].append(float(bool(a[f"percolates_{which}"])) if ok else nan)
    return table_of(rows)


def jaccard(a, b):
    """|a & b| / |a | b| of two boolean masks (NaN when both are empty)."""
    a, b = np.asarray(a, bool), np.asarray(b, bool)
    union = int(np.sum(a | b))
    return float(np.sum(a & b)) / union if union else float("nan")


def overconstrained_overlap(backbone_path, rigidity_path):
    bframes = read_backbone(backbone_path).frames
    rframes = read_rigidity(rigidity_path).frames
    rigid = {f.network_frame: f for f in rframes}
    rows = {c: [] for c in OVERLAP_COLUMNS}
    for f in bframes:
        r = rigid.get(f.network_frame)
        if r is None:
            continue
        failed = f.status == NUMERICAL_FAILURE
        bb = np.asarray(f.particle, bool)
        over = np.asarray(r.overconstrained, bool)
        if bb.shape != over.shape:
            raise ValueError(f"{backbone_path} and {rigidity_path}: network frame {f.network_frame} has "
                             f"{bb.size} backbone particles but {over.size} rigidity sites (not the same network?)")
        rows["strain"].append(f.strain)
        rows["network_frame"].append(f.network_frame)
        rows["jaccard"].append(np.nan if failed else jaccard(bb, over))
        rows["backbone_fraction"].append(np.nan if failed else float(np.mean(bb)))
        rows["overconstrained_fraction"].append(float(np.mean(over)))
    return table_of(rows)


def agreement_with_forces(backbone, forces):
    """(frames compared, frames that agree) of a backbone series and a force series
    (``analysis.observables.force_series``) of the same run and mu: an empty backbone
    and an ``unjammed`` force solution are the same statement (only F = 0 balances),
    reached by two different solvers.  Frames where either failed are not compared."""
    fmap = {int(k): (s, f) for k, s, f in zip(forces["network_frame"], forces["solved"], forces["mean_force"])}
    compared = agree = 0
    for k, fraction in zip(backbone["network_frame"], backbone["particle_fraction"]):
        solved, mean_force = fmap.get(int(k), (np.nan, np.nan))
        if np.isnan(fraction) or np.isnan(mean_force):
            continue
        compared += 1
        agree += (fraction > 0) == (solved > 0)
    return compared, agree


@dataclass(frozen=True)
class BackboneStudy:
    """The backbone figure's numbers over a scene's runs.

    ``series``: {mu: [backbone series of each run]}; ``overlaps``: {mu: [overlap series of
    each run]} (2D, with the pebble game; else empty); ``thresholds``: {label: {phi:
    TransitionSummary}} of backbone percolation and the BCM jamming strain, per mu;
    ``agreement``: {(label, phi): (frames compared, frames where the backbone is
    non-empty exactly where BCM has a solved frame: ``agreement_with_forces``)}."""

    series: dict
    overlaps: dict
    thresholds: dict
    agreement: dict


def backbone_study(phis, mus, backbones, forces, rigidity=(), jamming=()):
    """The backbone figure's numbers over the runs (densities ``phis``), per mu: ``backbones``
    and ``forces`` hold, for each mu in turn, one file per run; ``rigidity`` (2D) one per run;
    ``jamming`` the bisection file beside each force file (empty: the jamming strain on
    the force files' grid).

    Returns a BackboneStudy."""
    series, overlaps, thresholds, agreement = {}, {}, {}, {}
    refined = split_runs(list(jamming) or [None] * len(forces), mus)
    backbones, forces = split_runs(backbones, mus), split_runs(forces, mus)
    for mu in mus:
        runs = backbones[mu]
        series[mu] = [backbone_series(p) for p in runs]
        fs = [force_series(p) for p in forces[mu]]
        label = f"backbone percolates (all), mu = {mu}"
        thresholds[label] = {phi: summarize_transitions(ts) for phi, ts in group_by_density(
            phis, [percolation_transition(s["strain"], s["percolates_all"]) for s in series[mu]]).items()}
        thresholds[f"BCM jamming, mu = {mu}"] = {phi: summarize_transitions(ts) for phi, ts in group_by_density(
            phis, [bcm_jamming(p, r) for p, r in zip(forces[mu], refined[mu])]).items()}
        for phi, pairs in group_by_density(phis, [agreement_with_forces(b, f)
                                                  for b, f in zip(series[mu], fs)]).items():
            agreement[(label, phi)] = tuple(sum(x) for x in zip(*pairs))
        if rigidity:
            overlaps[mu] = [overconstrained_overlap(b, r) for b, r in zip(runs, rigidity)]
    return BackboneStudy(series, overlaps, thresholds, agreement)
