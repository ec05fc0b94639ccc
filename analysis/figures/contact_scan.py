"""The contact-rule scan (issue 35): steady Z_all against the gap h per density, Z_all
along the strain at several h beside the paper's points, the gap distribution
dZ/dlog10 h; and the pre-registered calibration of h_c* (docs/claims.md)."""

import numpy as np

from analysis.figures.common import pyplot, save_figure
from analysis.io.atomic import atomic_path
from analysis.io.table import write_rows
from analysis.observables.contact_scan import (
    calibrate_gap,
    gap_needed,
    local_exponent,
    steady_at_gap,
    steady_by_gap,
    strain_points_by_gap,
    z_at_gap,
)
from analysis.io.statuses import SOLVED

CURVE_GAPS = (0.0, 1e-5, 1e-4, 3e-4, 1e-3)   # the Z(strain) panel's gaps
ZERO_AT = 3e-7                              # where h = 0 is drawn on the log axis
COLUMNS = ("N", "phi", "gap", "at", "z_all_mean", "z_all_se", "n_seeds", "dz_dlog10h", "local_exponent")


def _geometric_mean(values):
    """10 ** mean(log10) of the finite values; NaN if any is missing (a point not reached)."""
    v = np.asarray(values, float)
    return float(10 ** np.log10(v).mean()) if v.size and np.all(np.isfinite(v)) else float("nan")


def _x(gaps):
    return np.where(np.asarray(gaps) > 0, gaps, ZERO_AT)


def contact_scan_figure(keys, scans, dim, png, table, curve_phi, paper_points=(), paper_steady=None):
    """``keys``: (N, phi) of each scan Table of ``scans`` (one per run).  ``paper_points``: (strain, Z) the
    paper gives at ``curve_phi`` (drawn in panel b, tabled at every gap);
    ``paper_steady``: its steady Z there (3D S5), or None."""
    groups = {}
    for key, scan in zip(keys, scans):
        groups.setdefault(tuple(key), []).append(scan)
    plt = pyplot()
    fig, (ax_ss, ax_g, ax_d) = plt.subplots(1, 3, figsize=(15, 4.3), constrained_layout=True)
    keys = sorted(groups)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(keys)))
    rows = []
    for color, key in zip(colors, keys):
        N, phi = key
        gaps, est = steady_by_gap(groups[key])
        mean = np.array([e.value for e in est])
        se = np.nan_to_num([e.error for e in est])
        ls = "-" if N == max(k[0] for k in keys) else "--"
        ax_ss.errorbar(_x(gaps), mean, yerr=se, color=color, ls=ls, marker=".", capsize=2,
                       label=f"N = {N}, $\\phi$ = {phi:.3f} ({est[0].n} seeds)")
        pos = gaps > 0
        slope = np.diff(mean[pos]) / np.diff(np.log10(gaps[pos]))
        mid = 10 ** (0.5 * (np.log10(gaps[pos])[1:] + np.log10(gaps[pos])[:-1]))
        ax_d.plot(mid, slope, color=color, ls=ls, marker=".")
        _, exponent = local_exponent(gaps, mean, mean[gaps == 0][0] if np.any(gaps == 0) else 0.0)
        for k, h in enumerate(gaps):
            j = int(np.sum(pos[:k + 1])) - 1          # the interval ending at this gap
            d = slope[j - 1] if h > 0 and j >= 1 else np.nan
            x = exponent[j - 1] if h > 0 and 1 <= j <= exponent.size else np.nan
            rows.append([N, phi, h, "steady", est[k].value, est[k].error, est[k].n, d, x])
        strains = [s for s, _ in paper_points] if abs(phi - curve_phi) < 1e-9 else []
        for s, per_gap in strain_points_by_gap(groups[key], strains).items():
            rows += [[N, phi, h, f"strain {s:g}", e.value, e.error, e.n, np.nan, np.nan]
                     for h, e in zip(gaps, per_gap)]
    main = max(k[0] for k in keys)
    at = [k for k in keys if k[0] == main and abs(k[1] - curve_phi) < 1e-9]
    if at:
        tables = groups[at[0]]
        n = min(len(t["strain"]) for t in tables)
        strain = np.asarray(tables[0]["strain"][:n], float)
        for color, h in zip(plt.cm.plasma(np.linspace(0, 0.85, len(CURVE_GAPS))), CURVE_GAPS):
            z = np.mean([z_at_gap(t, h)[:n] for t in tables], axis=0)
            ax_g.plot(strain, z, color=color, label=f"h = {h:g}")
        if paper_points:
            ax_g.plot(*zip(*paper_points), "ks", ms=6, mfc="none", label="paper")
        ax_g.set_title(f"N = {main}, $\\phi$ = {curve_phi:g}, mean of {len(tables)} seeds", fontsize=9)
    if paper_steady is not None:
        ax_ss.axhline(paper_steady, color="k", ls=":", lw=1, label=f"paper S5 steady {paper_steady:g} "
                      f"($\\phi$ = {curve_phi:g})")
    for ax in (ax_ss, ax_g):
        ax.axhline(dim + 1, color="maroon", lw=1.2, label=f"D + 1 = {dim + 1}")
        ax.legend(fontsize=6.5, framealpha=0.85)
    ax_ss.set_xscale("log")
    ax_ss.set_xlabel(f"contact gap h (h = 0 drawn at {ZERO_AT:g})")
    ax_ss.set_ylabel(r"steady-state $Z_{all}$ (last third of the strain)")
    ax_g.set_xlabel(r"strain $\gamma$")
    ax_g.set_ylabel(r"$Z_{all}$ at gap h")
    ax_d.set_xscale("log")
    ax_d.set_xlabel("contact gap h")
    ax_d.set_ylabel(r"$dZ_{all} / d\log_{10} h$ (steady state)")
    fig.suptitle(f"{dim}D: contacts against the contact rule |r_ij| < (R_i + R_j)(1 + h)")
    save_figure(plt, fig, png, table, COLUMNS, rows)


def calibration_report(tables, seeds, target, dim, N, phi, md, csv, points=()):
    """The pre-registered calibration (docs/claims.md) on one seed's scan per entry of
    ``tables``: h_s per seed, h_c*, its factor, the value the predictions use, and the
    steady state at that value by the claims table's drift rule.  ``points``: (strain, Z)
    of the paper along the strain (S5): the gap each would need, reported beside h_c* and
    used for nothing."""
    cal = calibrate_gap(tables, target)
    rows = [[seed, h] for seed, h in zip(seeds, cal.per_seed)]
    needs = [(s, z, gap_needed(tables, s, z)) for s, z in points]
    write_rows(csv, ["seed", "h_s"], rows + [["h_star", cal.h_star], ["log10_error", cal.log10_error],
                                              ["h_used", cal.h_used]]
               + [[f"needed_at_strain_{s:g}", _geometric_mean(h)] for s, _, h in needs])
    lines = [f"# The contact gap h_c*: steady Z_all of {dim}D N = {N} at phi = {phi:g}",
             "", f"Rule: docs/claims.md (\"The contact convention\"); target Z_all = {target:g} (S5).", "",
             "| seed | h_s |", "|---|---|"]
    lines += [f"| {seed} | {h:.3g} |" for seed, h in zip(seeds, cal.per_seed)]
    if cal.ok:
        ss = steady_at_gap(tables, cal.h_used)
        lines += ["", f"h_c* = {cal.h_star:.3g} (x/ {cal.factor:.3g}, one standard error over "
                  f"{len(tables)} seeds); the predictions use h_c = {cal.h_used:g}.",
                  f"At h_c = {cal.h_used:g} the steady Z_all is {ss.z.text()}, drift over the "
                  f"last third {ss.drift:+.3f}: {'steady' if ss.steady else 'not steady'} by the "
                  f"claims table's rule."]
    else:
        lines += ["", "The calibration failed: the scan does not bracket the target for every seed."]
    if needs:
        lines += ["", "Not used for the calibration: the gap at which Z_all would reach the paper's points "
                  "along the strain (per seed; none: not within the scan's gaps, up to 1e-2).", "",
                  "| strain | paper Z | gap needed per seed | geometric mean |", "|---|---|---|---|"]
        lines += [f"| {s:g} | {z:g} | {', '.join(f'{x:.2g}' if np.isfinite(x) else 'none' for x in h)} | "
                  f"{_geometric_mean(h):.2g} |" for s, z, h in needs]
    with atomic_path(md) as tmp:
        with open(tmp, "w") as fh:
            fh.write("\n".join(lines) + "\n")
    return cal


SCALE_COLUMNS = ("kind", "dim", "N", "phi", "seed", "n_frames", "n_contacts", "value", "p10", "p90", "note")


def contact_scales_report(dem, forces, low, high, md, csv):
    """The physical scales of the contact rule (analysis.observables.contact_scales).

    ``dem``: (dim, N, phi, seed, DEM network path); ``forces``: (dim, N, phi, seed, network
    path, mu = inf force path) of the runs with force balance.  ``(low, high]``: the band of
    near-contact gaps (1e-5 and the scene's h_c)."""
    from analysis.io.force_file import read_forces
    from analysis.io.network import iter_network, read_strains
    from analysis.observables.contact_scales import near_contact_load, overlap_scale

    rows = []
    for dim, N, phi, seed, path in dem:
        _, _, strains = read_strains(path)
        last = next(iter_network(path, [len(strains) - 1]))
        s = overlap_scale(last)
        rows.append(["dem_overlap", dim, N, phi, seed, 1, s.n_contacts, s.median, s.p10, s.p90,
                     f"delta / (R_i + R_j) of the DEM contacts, last frame; mean {s.mean:.3g}"])
    for dim, N, phi, seed, net, path in forces:
        solved = [ff for ff in read_forces(path).frames if ff.status == SOLVED]
        if not solved:
            rows.append(["near_contacts", dim, N, phi, seed, 0, 0, np.nan, np.nan, np.nan, "no solved frame"])
            continue
        frames = iter_network(net, [ff.network_frame for ff in solved])
        loads = [near_contact_load(f, ff.normal[0], ff.scale[0], low, high) for f, ff in zip(frames, solved)]
        near = np.array([x.n_near for x in loads], float)
        loaded = np.array([x.n_near_loaded for x in loads], float)
        share = np.array([x.force_share for x in loads], float)
        rows.append(["near_contacts", dim, N, phi, seed, len(loads), int(np.mean([x.n_contacts for x in loads])),
                     float(np.nanmean(share)), float(np.nanpercentile(share, 10)), float(np.nanpercentile(share, 90)),
                     f"gap in ({low:g}, {high:g}]: {near.mean():.1f} contacts per frame, "
                     f"{loaded.sum() / max(near.sum(), 1):.1%} of them load-bearing (solution 1, mu = inf)"])
    write_rows(csv, SCALE_COLUMNS, rows)
    lines = [f"# Physical scales of the contact rule (near band ({low:g}, {high:g}])", "",
             "DEM overlap: delta / (R_i + R_j) of the DEM validation's contacts under their own load "
             "(median, 10th and 90th percentile). Near contacts: the share of the total normal force "
             "carried by contacts whose gap lies in the band, mean over the solved frames (10th and 90th "
             "percentile over frames).", "",
             "| kind | system | phi | seed | frames | contacts | value | p10 | p90 | note |", "|---|---|---|---|---|---|---|---|---|---|"]
    lines += [f"| {r[0]} | {r[1]}D N = {r[2]} | {r[3]:g} | {r[4]} | {r[5]} | {r[6]} | {r[7]:.3g} | {r[8]:.3g} | "
              f"{r[9]:.3g} | {r[10]} |" for r in rows]
    with atomic_path(md) as tmp:
        with open(tmp, "w") as fh:
            fh.write("\n".join(lines) + "\n")
    return rows
