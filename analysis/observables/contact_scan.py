"""How the contact count depends on the contact rule: Z_all at every gap h of a grid,
rebuilt from a network's stored positions, and the one-number calibration of the gap
(docs/claims.md, "The contact convention").

The gap rule counts a pair as a contact when |r_ij| < (R_i + R_j)(1 + h), i.e. when its
relative gap h_ij = |r_ij| / (R_i + R_j) - 1 is below h (h_ij < 0: the pair overlaps).
One neighbour search at the grid's largest gap gives every pair's h_ij; the count at each
h of the grid is then a cumulative count, so Z_all(h) = 2 C(h) / N is the integrated gap
distribution and the contacts gained between two gaps are its histogram.
"""

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from analysis.io.neighbours import pair_vectors
from analysis.io.network import iter_network, read_strains
from analysis.io.paths import check_inputs, check_outputs
from analysis.io.table import table_of
from analysis.observables.claims import steady_state, steady_window
from analysis.observables.verdicts import Estimate

# 0 (overlapping pairs only), then 1, 2, 3, 5 x 10^k for k = -6 .. -3, and 1e-2
SCAN_GAPS = (0.0,) + tuple(m * 10.0 ** k for k in range(-6, -2) for m in (1, 2, 3, 5)) + (1e-2,)


def column_name(gap):
    """The scan table's column of Z_all at ``gap`` (``z_all_h1e-05``)."""
    return f"z_all_h{gap:g}"


def gaps_of(table):
    """The gaps of a scan table, from its column names, in table order."""
    return [float(name[len("z_all_h"):]) for name in table.names if name.startswith("z_all_h")]


def relative_gaps(frame, max_gap):
    """h_ij = |r_ij| / (R_i + R_j) - 1 of every pair closer than (R_i + R_j)(1 + max_gap),
    over the periodic (Lees-Edwards) images; sorted ascending."""
    radius = np.asarray(frame.radius, float)
    if radius.size < 2:
        return np.zeros(0)
    cutoff = 2.0 * radius.max() * (1.0 + max_gap)
    pairs, delta = pair_vectors(frame.position, frame.box_lengths, frame.box_tilt, cutoff)
    h = np.linalg.norm(delta, axis=1) / (radius[pairs[:, 0]] + radius[pairs[:, 1]]) - 1.0
    return np.sort(h[h < max_gap])


def contact_counts(sorted_gaps, gaps):
    """C(h) for each h of ``gaps``: the pairs with h_ij < h (the gap rule's strict <)."""
    return np.searchsorted(sorted_gaps, np.asarray(gaps, float), side="left")


def contact_scan(frames, gaps=SCAN_GAPS):
    """Per frame: strain and Z_all at each gap (a ``Table``: ``strain``, ``n_particles``,
    then one ``column_name(h)`` per gap, in the order given)."""
    gaps = [float(h) for h in gaps]
    if not gaps or any(not math.isfinite(h) or h < 0 for h in gaps):
        raise ValueError(f"contact scan gaps {gaps}: expected finite gaps >= 0")
    rows = {"strain": [], "n_particles": [], **{column_name(h): [] for h in gaps}}
    for f in frames:
        counts = contact_counts(relative_gaps(f, max(gaps)), gaps)
        rows["strain"].append(f.strain)
        rows["n_particles"].append(f.n_particles)
        for h, c in zip(gaps, counts):
            rows[column_name(h)].append(2.0 * c / f.n_particles)
    return table_of(rows)


def steady_z(table):
    """Z_all(h) averaged over the claims table's steady window (the last third of the
    strain) of one run: (gaps, values)."""
    gaps = gaps_of(table)
    window = steady_window(table["strain"])
    return np.array(gaps), np.array([table[column_name(h)][window].mean() for h in gaps])


@dataclass(frozen=True)
class GapCalibration:
    """h_c* from the calibration observable (docs/claims.md): the gap at which each seed's
    steady Z_all reaches ``target``, and their geometric mean.

    ``per_seed`` holds NaN where a seed's scan does not bracket the target; ``ok`` is
    False then (the calibration failed, and that is the result)."""

    target: float
    per_seed: tuple           # h_s per seed
    h_star: float             # 10 ** mean(log10 h_s)
    log10_error: float        # standard error of log10 h_s (NaN for one seed)
    h_used: float             # h_star to 2 significant digits: what the predictions use
    ok: bool

    @property
    def factor(self):
        """The uncertainty of h_star as a factor (10 ** standard error)."""
        return 10.0 ** self.log10_error


def crossing_gap(gaps, z, target):
    """The gap where z(h) = target by linear interpolation in (log10 h, z) between the two
    adjacent positive grid gaps that bracket it; NaN when the positive grid does not."""
    gaps, z = np.asarray(gaps, float), np.asarray(z, float)
    keep = gaps > 0
    gaps, z = gaps[keep], z[keep]
    order = np.argsort(gaps)
    gaps, z = gaps[order], z[order]
    if gaps.size < 2 or not (z[0] <= target <= z[-1]):
        return float("nan")
    k = int(np.searchsorted(z, target, side="left"))
    if k == 0:
        return float(gaps[0])
    lo, hi = np.log10(gaps[k - 1]), np.log10(gaps[k])
    t = (target - z[k - 1]) / (z[k] - z[k - 1])
    return float(10.0 ** (lo + t * (hi - lo)))


def calibrate_gap(tables, target):
    """The pre-registered rule (docs/claims.md): one seed's scan table per entry."""
    per_seed = tuple(crossing_gap(*steady_z(t), target) for t in tables)
    logs = np.log10([h for h in per_seed if np.isfinite(h)])
    ok = bool(per_seed) and logs.size == len(per_seed)
    if not ok:
        return GapCalibration(target, per_seed, float("nan"), float("nan"), float("nan"), False)
    h_star = float(10.0 ** logs.mean())
    err = float(logs.std(ddof=1) / math.sqrt(logs.size)) if logs.size > 1 else float("nan")
    return GapCalibration(target, per_seed, h_star, err, float(f"{h_star:.2g}"), True)


def gap_needed(tables, strain, z):
    """Per seed, the gap at which Z_all at ``strain`` reaches ``z`` (crossing_gap on the
    scan's grid; NaN where the grid does not reach it): what one more point would need."""
    out = []
    for t in tables:
        gaps = gaps_of(t)
        out.append(crossing_gap(gaps, [float(np.interp(strain, t["strain"], t[column_name(h)])) for h in gaps], z))
    return out


def local_exponent(gaps, z, z0):
    """d log(Z(h) - Z(0)) / d log h between adjacent positive gaps: a constant is a power
    law (no plateau: then any h_c is a convention), 0 a plateau.  (midpoints, slopes)"""
    gaps, z = np.asarray(gaps, float), np.asarray(z, float) - z0
    keep = (gaps > 0) & (z > 0)
    g, y = np.log10(gaps[keep]), np.log10(z[keep])
    if g.size < 2:
        return np.zeros(0), np.zeros(0)
    return 10.0 ** (0.5 * (g[1:] + g[:-1])), np.diff(y) / np.diff(g)


def z_at_gap(table, gap):
    """Z_all per frame at any gap in the scan's range: linear in log10 h between the two
    grid gaps that bracket it (exactly the column at a grid gap)."""
    gaps = np.array(sorted(gaps_of(table)))
    if not gaps[0] <= gap <= gaps[-1]:
        raise ValueError(f"gap {gap:g} lies outside the scan's gaps {gaps[0]:g} .. {gaps[-1]:g}")
    if gap in gaps:
        return np.asarray(table[column_name(float(gap))], float)
    k = int(np.searchsorted(gaps, gap))
    lo, hi = gaps[k - 1], gaps[k]
    if lo == 0:
        raise ValueError(f"gap {gap:g} lies between 0 and the smallest positive gap {hi:g}: "
                         f"no log interpolation there")
    t = (np.log10(gap) - np.log10(lo)) / (np.log10(hi) - np.log10(lo))
    return (1 - t) * table[column_name(float(lo))] + t * table[column_name(float(hi))]


def steady_by_gap(tables):
    """(gaps, [Estimate over the runs of the steady Z_all at each gap])."""
    per_run = [steady_z(t) for t in tables]
    gaps = per_run[0][0]
    return gaps, [Estimate.of([z[k] for _, z in per_run]) for k in range(gaps.size)]


def strain_points_by_gap(tables, strains):
    """{strain: [Estimate over the runs of Z_all at that strain, per gap]} (linear in
    strain between frames; the gaps are ``gaps_of`` the first table)."""
    gaps = gaps_of(tables[0])
    return {s: [Estimate.of([float(np.interp(s, t["strain"], t[column_name(h)])) for t in tables])
                for h in gaps] for s in strains}


def steady_at_gap(tables, gap):
    """The claims table's steady state (per-seed mean and drift rule) of Z_all at ``gap``."""
    return steady_state([SimpleNamespace(series={"strain": np.asarray(t["strain"], float),
                                                 "z_all": z_at_gap(t, gap)}) for t in tables])


def scan_file(network, output, gaps=SCAN_GAPS):
    """``python -m analysis contact-scan``: the scan of a network file, its frames read
    one at a time, written to ``output``; returns it."""
    check_inputs(network)
    check_outputs([output], [network])
    read_strains(network)                      # the root and the strain order first
    scan = contact_scan(iter_network(network), gaps)
    scan.write_csv(output)
    return scan
