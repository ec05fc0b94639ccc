"""The marginal-stability criteria of Table 1 and the strain where they start to hold.

Extended modes: theta > 1/gamma_g - 2.  Buckling (local) modes: theta_b > 1 - 2 gamma_g.
``strain_windows`` splits one density's frames, in strain order, into windows of equal
frame count (each labelled with its strain and Z range, as the paper's Fig. 4(e)); the
marginal strain is the lower end of the first window from which the extended-mode
criterion holds in every later window.  ``z_windows`` groups frames by their Z instead,
as the paper's own windows ([3, 4], [4, 4.3], [4.3, 5], [5, SS] at phi = 0.61, SI S5);
``window_statistics`` gives one window's force and gap exponents;
``steady_state_statistics`` the steady state's per density (Table 1) and
``marginal_stability_study`` the windows of every density (Fig. 4(b), (e), (f)).
"""

from dataclasses import dataclass

import numpy as np

from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.io.table import read_table
from analysis.observables.force_distribution import (
    force_distribution,
    solved_magnitudes,
)
from analysis.observables.force_series import bcm_jamming
from analysis.observables.grouping import group_by_density
from analysis.observables.jamming import (
    Transition,
    isostatic_transition,
    summarize_transitions,
)
from analysis.observables.pair_correlation import gap_statistics


@dataclass(frozen=True)
class StabilityRow:
    label: str
    gamma_g: float
    gamma_g_error: float
    theta: float
    theta_error: float
    theta_b: float
    theta_b_error: float

    @property
    def theta_bound(self):
        """1/gamma_g - 2: theta must exceed it (extended modes)."""
        return 1.0 / self.gamma_g - 2.0

    @property
    def theta_b_bound(self):
        """1 - 2 gamma_g: theta_b must exceed it (buckling modes)."""
        return 1.0 - 2.0 * self.gamma_g

    @property
    def stable(self):
        """Extended-mode criterion; NaN (unknown) when either exponent is missing."""
        if not (np.isfinite(self.theta) and np.isfinite(self.gamma_g)):
            return float("nan")
        return float(self.theta > self.theta_bound)

    @property
    def stable_b(self):
        if not (np.isfinite(self.theta_b) and np.isfinite(self.gamma_g)):
            return float("nan")
        return float(self.theta_b > self.theta_b_bound)


TABLE_HEADER = ("label", "gamma_g", "gamma_g_error", "1/gamma_g-2", "theta", "theta_error",
                "stable", "1-2gamma_g", "theta_b", "theta_b_error", "stable_b")


def table_row(row):
    return (row.label, row.gamma_g, row.gamma_g_error, row.theta_bound, row.theta,
            row.theta_error, row.stable, row.theta_b_bound, row.theta_b, row.theta_b_error,
            row.stable_b)


def strain_windows(strain, n_windows):
    """Index arrays of ``n_windows`` consecutive groups of frames of equal count, by strain."""
    order = np.argsort(np.asarray(strain, float), kind="stable")
    n_windows = max(1, min(int(n_windows), order.size))
    return [w for w in np.array_split(order, n_windows) if w.size]


def marginal_strain(window_start, stable):
    """Lower strain of the first window after which every window is stable (NaN: never;
    windows of unknown stability, NaN, break the run)."""
    start = np.asarray(window_start, float)
    ok = np.asarray(stable, float) == 1.0
    for k in range(start.size):
        if ok[k:].all():
            return float(start[k])
    return float("nan")


def z_windows(z, edges):
    """Index arrays of the frames with edges[k] <= Z < edges[k + 1], and last of those with
    Z >= edges[-1] (the paper's steady-state window "SS")."""
    z = np.asarray(z, float)
    bounds = list(edges) + [np.inf]
    return [np.flatnonzero((z >= lo) & (z < hi)) for lo, hi in zip(bounds[:-1], bounds[1:])]


def window_statistics(label, magnitudes, frames, ranges):
    """(ForceDistribution of the solutions' force magnitudes, GapStatistics of the network
    frames, their StabilityRow) of one window; ``ranges``: theta, theta_b, gap fit ranges."""
    fd = force_distribution(magnitudes, ranges["theta"], ranges["theta_b"])
    gs = gap_statistics(frames, ranges["gap"])
    return fd, gs, StabilityRow(label, gs.gamma_g, gs.gamma_g_error, fd.theta.exponent, fd.theta.error,
                                fd.theta_b.exponent, fd.theta_b.error)


def steady_state_statistics(phis, ensembles, networks, ranges, strain_min):
    """{phi: window_statistics of the density's steady state}: every solution of its runs'
    ensemble files, the network frames at strain >= strain_min (Table 1)."""
    out = {}
    for phi, files in group_by_density(phis, zip(ensembles, networks)).items():
        magnitudes, frames = [], []
        for ens, net in files:
            magnitudes += solved_magnitudes(read_forces(ens).frames)
            frames += [f for f in read_network(net).frames if f.strain >= strain_min]
        out[phi] = window_statistics(f"{phi:.3f}", magnitudes, frames, ranges)
    return out


MAX_GAP_FRAMES = 40      # frames per Z window for g(r): spread evenly over the window's frames
# The marginal-stability figure's tables (MarginalStudy.window_rows and z_rows; the figure
# writes them, the claims table reads them): one row per strain window, one per Z window.
WINDOW_HEADER = ("phi", "strain_lo", "strain_hi", "z_lo", "z_hi", *TABLE_HEADER[1:])
Z_WINDOW_HEADER = ("phi", "z_window_lo", "z_window_hi", "strain_lo", "strain_hi", "n_frames", "n_solved",
                   "n_configurations", *TABLE_HEADER[1:])


@dataclass(frozen=True)
class MarginalStudy:
    """The marginal-stability windows of every density.

    ``by_phi``: {phi: [dict(strain_lo, strain_hi, z_lo, z_hi, forces, gaps, row)]} (equal-
    count strain windows of the frames with solutions); ``thresholds``: {label: {phi:
    TransitionSummary}} for the BCM jamming strain, Z = D + 1 and the marginal strain;
    ``showcase_phi``: the lowest density with at least two windows (closest to the
    transition); ``z_rows``: rows of Z_WINDOW_HEADER, the paper's Z windows at one density."""

    by_phi: dict
    thresholds: dict
    showcase_phi: float
    z_rows: list

    @property
    def window_rows(self):
        """The strain windows as rows of WINDOW_HEADER, density by density."""
        return [[phi, w["strain_lo"], w["strain_hi"], w["z_lo"], w["z_hi"], *table_row(w["row"])[1:]]
                for phi, ws in sorted(self.by_phi.items()) for w in ws]

    @property
    def z_window_dicts(self):
        """The Z-window rows as dicts (with z_lo, z_hi: the window, as the strain windows)."""
        return [dict(zip(Z_WINDOW_HEADER, row), z_lo=row[1], z_hi=row[2]) for row in self.z_rows]


def _frames(entries):
    """The network frames of (path, frame index) entries, read one file at a time."""
    frames = []
    for path in sorted({p for p, _ in entries}):
        frames += read_network(path, frames=sorted(k for p, k in entries if p == path)).frames
    return frames


def marginal_stability_study(phis, forces, networks, series, dim, n_windows, ranges, z_column,
                             z_windows_at=None, max_gap_frames=MAX_GAP_FRAMES, jamming=()):
    """The windows of Fig. 4(e) per density and the marginal strain (Fig. 4(b)); with
    ``z_windows_at`` = dict(phi, edges), also the paper's own Z windows at that density
    (every frame whose ``z_column`` lies in the window for g(r), at most max_gap_frames of
    them; the solved ones among them for P(f)); ``jamming``: the bisection file beside
    each force file (empty: the jamming strain on the force files' grid)."""
    z_edges = list(z_windows_at["edges"]) if z_windows_at else []
    by_phi, z_rows = {}, []
    thresholds = {"BCM jamming, mu = inf": {}, f"Z = D + 1 = {dim + 1}": {}, "marginal": {}}
    refined = list(jamming) or [None] * len(forces)
    for phi, files in group_by_density(phis, zip(forces, networks, series, refined)).items():
        solved = []     # (strain, load-bearing Z, magnitudes of the frame's solutions, network path, frame)
        jam, iso = [], []
        frame_z = []    # (Z, strain, network path, frame) of every network frame: the Z windows
        for forces_path, net_path, series_path, jamming_path in files:
            s = read_table(series_path)
            frame_z += [(z, g, net_path, k) for k, (z, g) in enumerate(zip(s[z_column], s["strain"]))]
            jam.append(bcm_jamming(forces_path, jamming_path))
            iso.append(isostatic_transition(s["strain"], s["z"], dim))
            for f in read_forces(forces_path).frames:
                mags = solved_magnitudes([f])
                if mags and np.mean(mags[0]) > 0:
                    solved.append((f.strain, float(np.mean(f.z_load_bearing)), mags, net_path,
                                   f.network_frame))
        thresholds["BCM jamming, mu = inf"][phi] = summarize_transitions(jam)
        thresholds[f"Z = D + 1 = {dim + 1}"][phi] = summarize_transitions(iso)
        windows = []
        for idx in strain_windows([r[0] for r in solved], n_windows) if solved else []:
            rows = [solved[i] for i in idx]
            fd, gs, row = window_statistics(f"{phi:.3f}", [m for r in rows for m in r[2]],
                                            _frames([(r[3], r[4]) for r in rows]), ranges)
            strain = [r[0] for r in rows]
            z = [r[1] for r in rows]
            windows.append(dict(strain_lo=min(strain), strain_hi=max(strain), z_lo=min(z), z_hi=max(z),
                                forces=fd, gaps=gs, row=row))
        by_phi[phi] = windows
        if z_edges and abs(phi - z_windows_at["phi"]) < 1e-9:
            mags = {(r[3], r[4]): r[2] for r in solved}
            for lo, hi, idx in zip(z_edges, z_edges[1:] + [float("inf")],
                                   z_windows([f[0] for f in frame_z], z_edges)):
                chosen = [frame_z[i] for i in idx]
                sample = ([chosen[i] for i in np.unique(np.linspace(0, len(chosen) - 1, max_gap_frames).astype(int))]
                          if chosen else [])
                solved_here = [mags[(c[2], c[3])] for c in chosen if (c[2], c[3]) in mags]
                # the runs (network files) with a solved frame in the window: its configurations
                configurations = len({c[2] for c in chosen if (c[2], c[3]) in mags})
                _, _, row = window_statistics(f"{phi:.3f}", [m for ms in solved_here for m in ms],
                                              _frames([(c[2], c[3]) for c in sample]), ranges)
                strain = [c[1] for c in chosen]
                z_rows.append([phi, lo, hi, min(strain, default=np.nan), max(strain, default=np.nan),
                               len(chosen), len(solved_here), configurations, *table_row(row)[1:]])
        g = marginal_strain([w["strain_lo"] for w in windows], [w["row"].stable for w in windows])
        thresholds["marginal"][phi] = summarize_transitions(
            [Transition(g, "found") if np.isfinite(g) else Transition(g, "never")])
    candidates = [phi for phi, ws in by_phi.items() if len(ws) >= 2] or list(by_phi)
    return MarginalStudy(by_phi, thresholds, min(candidates), z_rows)
