"""The threshold strains of every density from the runs' files (Fig. 1(d), 5(a), S10(a)):
Z = D + 1 in the headline convention, the BCM jamming strain per mu, the quasistatic DEM
jamming strain, and (2D) rigid and rigid + stress percolation at P = 1/2."""

import json

from analysis.io.table import read_table
from analysis.observables.contacts import Z_CONVENTIONS
from analysis.observables.force_series import bcm_jamming
from analysis.observables.grouping import group_by_density
from analysis.observables.jamming import (
    Transition,
    dem_inertial_number,
    isostatic_transition,
    quasistatic_transition,
    summarize_transitions,
)

PERCOLATION = (("rigid percolation", "percolates_rigid_all"),          # "all" = x and y
               ("rigid + stress percolation", "percolates_stressed_all"))


def _by_density(transitions, phis):
    return {phi: summarize_transitions(ts) for phi, ts in group_by_density(phis, transitions).items()}


def _percolation_transition(strain):
    """A pooled threshold strain of thresholds.json as a Transition."""
    if strain is None or strain != strain:
        return Transition(float("nan"), "never")
    if strain == 0:
        return Transition(float("nan"), "from-start")
    return Transition(float(strain), "found")


def threshold_summaries(dim, phis, series, z_column, force_phis=(), forces=None, dem_phis=(), dem=(),
                        erate=None, thresholds=(), jamming=None):
    """{label: {phi: TransitionSummary}}.

    ``series``: series.csv of every run (densities ``phis``); ``forces``: {mu text: force
    files of the densities ``force_phis``}; ``jamming``: {mu text: the bisection files
    beside them} (absent: the force files' grid); ``dem``: DEM shear series (``dem_phis``) at
    shear rate ``erate`` (quasistatic: inertial number < 1e-3, so rate-made collisional
    forces are not jamming); ``thresholds``: (phi, thresholds.json) of 2D percolation."""
    tables = [read_table(p) for p in series]
    label = f"{Z_CONVENTIONS[z_column].split(':')[0]} = D + 1 = {dim + 1}"
    out = {label: _by_density([isostatic_transition(s["strain"], s[z_column], dim) for s in tables], phis)}
    for mu, paths in (forces or {}).items():
        refined = (jamming or {}).get(mu) or [None] * len(paths)
        out[f"BCM jamming, mu = {mu}"] = _by_density([bcm_jamming(p, r) for p, r in zip(paths, refined)],
                                                     force_phis)
    if dem:
        out["DEM jamming, mu = 1"] = _by_density([
            quasistatic_transition(s["strain"], dem_inertial_number(s, dim, erate))
            for s in (read_table(p) for p in dem)], dem_phis)
    for name, key in PERCOLATION:
        by_phi = {}
        for phi, path in thresholds:
            with open(path) as fh:
                by_phi[float(phi)] = summarize_transitions([_percolation_transition(json.load(fh)[key]["strain"])])
        if by_phi:
            out[name] = by_phi
    return out
