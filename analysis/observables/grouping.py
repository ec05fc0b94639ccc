"""Runs grouped by density: the figures' and studies' one way to pool seeds."""

import numpy as np


def group_by_density(phis, items):
    """{phi: [items of the runs at that density]} (runs listed in the scene's order)."""
    out = {}
    for phi, item in zip(phis, items):
        out.setdefault(float(phi), []).append(item)
    return dict(sorted(out.items()))


def split_runs(paths, groups):
    """{group: its paths} of a flat list that holds one file per run for each group in turn
    (how the workflow passes, e.g., the force files of every mu)."""
    paths, groups = list(paths), list(groups)
    if groups and len(paths) % len(groups):
        raise ValueError(f"{len(paths)} files do not split into {len(groups)} equal groups")
    n = len(paths) // len(groups) if groups else 0
    return {g: paths[k * n:(k + 1) * n] for k, g in enumerate(groups)}


def mean_by_density(series, phis, column):
    """Average one column over the seeds of each density, on the common strain grid:
    {phi: (strain, mean, std, number of runs)}."""
    out = {}
    for phi in sorted(set(phis)):
        rows = [s for s, p in zip(series, phis) if p == phi]
        n = min(len(s["strain"]) for s in rows)
        strain = rows[0]["strain"][:n]
        values = np.array([s[column][:n] for s in rows])
        out[phi] = (strain, values.mean(axis=0), values.std(axis=0), len(rows))
    return out
