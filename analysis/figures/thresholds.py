"""Figures of thresholds: phase diagrams (Fig. 1(d), 5(a), S10(a)) and marginal stability
(Fig. 4(b), 4(e), 4(f), S5-S7).  They only plot what analysis computed."""

import numpy as np

from analysis.figures.common import pyplot, save_figure
from analysis.observables.stability import WINDOW_HEADER

MARKERS = "osD^v<>ph*"


def threshold_points(ax, phis, summaries, label, marker, color, top):
    """Found thresholds as filled markers with the seed spread; densities where every
    run was above it from the first frame at strain 0 (open), never reached at ``top``
    (open triangles): a phase diagram shows those cases instead of dropping them."""
    x, y, e = [], [], []
    start, never = [], []
    for phi in phis:
        s = summaries.get(phi)
        if s is None:
            continue
        if s.n_found:
            x.append(phi)
            y.append(s.mean)
            e.append(s.std)
        elif s.n_from_start:
            start.append(phi)
        elif s.n_never:
            never.append(phi)
    ax.errorbar(x, y, yerr=e, fmt=marker + "-", color=color, ms=6, capsize=3, label=label)
    if start:
        ax.plot(start, np.zeros(len(start)), marker, mfc="none", color=color, ms=9)
    if never:
        ax.plot(never, np.full(len(never), top), "^", mfc="none", color=color, ms=9)


def phase_diagram_figure(summaries, phis, dim, gamma_max, png, table):
    """``summaries``: {threshold label: {phi: TransitionSummary}} in plotting order."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 4.8), constrained_layout=True)
    colors = plt.cm.tab10(np.arange(len(summaries)))
    rows = []
    for k, (label, by_phi) in enumerate(summaries.items()):
        threshold_points(ax, phis, by_phi, label, MARKERS[k % len(MARKERS)], colors[k], gamma_max)
        rows += [[label, phi, s.mean, s.std, s.n_found, s.n_from_start, s.n_never]
                 for phi, s in sorted(by_phi.items())]
    ax.set_xlabel(r"packing fraction $\phi$")
    ax.set_ylabel(r"threshold strain $\gamma$")
    ax.set_ylim(-0.03 * gamma_max, 1.05 * gamma_max)
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(f"{dim}D shear-jamming phase diagram (mean +- std over seeds)\n"
                 f"open circles at 0: above the threshold from the first frame; "
                 f"open triangles at {gamma_max:g}: never reached", fontsize=8)
    save_figure(plt, fig, png, table, ["threshold", "phi", "strain_mean", "strain_std", "n_found",
                                 "n_from_start", "n_never"], rows)


def _loglog_fit(ax, fit, scale, color):
    """Draw a fitted power law x^a over its range, through the data's level ``scale``."""
    if not fit.ok:
        return
    x = np.geomspace(fit.lo, fit.hi, 20)
    ax.plot(x, scale * (x / fit.hi) ** fit.exponent, color=color, lw=2.5, alpha=0.5)


def marginal_stability_figure(by_phi, showcase, thresholds, dim, gamma_max, png, table, rows, z_windows=()):
    """``by_phi``: {phi: [window dicts: strain_lo, strain_hi, z_lo, z_hi (load-bearing Z),
    forces (ForceDistribution), gaps (GapStatistics), row (StabilityRow)]};
    ``thresholds``: {label: {phi: TransitionSummary}} including the marginal strain;
    ``rows``: the strain windows' table (``MarginalStudy.window_rows``)."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 9), constrained_layout=True)
    (ax_p, ax_t), (ax_g, ax_d) = axes
    windows = by_phi.get(showcase, [])
    colors = plt.cm.plasma(np.linspace(0, 0.85, max(len(windows), 1)))
    for color, w in zip(colors, windows):
        label = (f"$\\gamma$ {w['strain_lo']:.3f}-{w['strain_hi']:.3f}, Z_lb {w['z_lo']:.2f}-{w['z_hi']:.2f}")
        x, p = w["forces"].histogram(bins=30, log=True)
        ax_p.loglog(x[p > 0], p[p > 0], "o-", ms=3, color=color, label=label)
        fit = w["forces"].theta
        if fit.ok:
            k = np.argmin(abs(x - fit.hi))
            _loglog_fit(ax_p, fit, p[k] if p[k] > 0 else 1.0, color)
        h, n = w["gaps"].density()
        ax_g.loglog(h[n > 0], n[n > 0], "o-", ms=3, color=color,
                    label=label + f": $\\gamma_g$ = {w['row'].gamma_g:.3f}")
    ax_p.set_xlabel(r"$f / \langle f_c \rangle$")
    ax_p.set_ylabel(r"$P(f)$")
    ax_p.set_title(f"small forces per strain window, $\\phi$ = {showcase:.3f} (fit range thick)", fontsize=9)
    ax_p.legend(fontsize=6)
    ax_g.set_xlabel(r"gap $h = r/(R_i+R_j) - 1$")
    ax_g.set_ylabel("pairs per particle per unit h  (~ g(r) near contact)")
    ax_g.set_title(f"near-contact g(r) per window, $\\phi$ = {showcase:.3f}", fontsize=9)
    ax_g.legend(fontsize=6)
    pcolors = plt.cm.viridis(np.linspace(0, 0.9, max(len(by_phi), 1)))
    for color, (phi, ws) in zip(pcolors, sorted(by_phi.items())):
        lo = [w["strain_lo"] for w in ws]
        th = [w["row"].theta for w in ws]
        te = [w["row"].theta_error for w in ws]
        bound = [w["row"].theta_bound for w in ws]
        ax_t.errorbar(lo, th, yerr=te, fmt="o-", color=color, capsize=2, label=f"$\\theta$, $\\phi$ = {phi:.3f}")
        ax_t.plot(lo, bound, "s--", mfc="none", color=color)
    # the paper's own windows (Fig. 4(f), S5): Z (the scene's headline convention) windows
    zw = [w for w in z_windows if np.isfinite(w["theta"]) and np.isfinite(w["gamma_g"])]
    if zw:
        lo = [w["strain_lo"] for w in zw]
        ax_t.errorbar(lo, [w["theta"] for w in zw], yerr=[w["theta_error"] for w in zw], fmt="*", ms=9,
                      color="k", capsize=2, label=f"$\\theta$ in Z windows, $\\phi$ = {zw[0]['phi']:.3f}")
        ax_t.plot(lo, [1 / w["gamma_g"] - 2 for w in zw], "*", ms=9, mfc="none", color="k")
        for w in zw:
            top = "SS" if not np.isfinite(w["z_hi"]) else f"{w['z_hi']:g}"
            ax_t.annotate(f"Z {w['z_lo']:g}-{top}", (w["strain_lo"], w["theta"]), fontsize=6,
                          xytext=(3, 3), textcoords="offset points")
    ax_t.set_xlabel(r"strain at the window's lower end")
    ax_t.set_ylabel(r"$\theta$ (filled), $1/\gamma_g - 2$ (open, dashed)")
    ax_t.set_title("extended-mode stability: theta > 1/gamma_g - 2", fontsize=9)
    ax_t.legend(fontsize=6)
    phis = sorted(by_phi)
    tcolors = plt.cm.tab10(np.arange(len(thresholds)))
    for k, (label, values) in enumerate(thresholds.items()):
        threshold_points(ax_d, phis, values, label, MARKERS[k % len(MARKERS)], tcolors[k], gamma_max)
    ax_d.set_xlabel(r"packing fraction $\phi$")
    ax_d.set_ylabel(r"strain $\gamma$")
    ax_d.set_ylim(-0.03 * gamma_max, 1.05 * gamma_max)
    ax_d.set_title("jamming strain, Z = D + 1 and marginal strain; open circles at 0: from the first "
                   f"frame, open triangles at {gamma_max:g}: never", fontsize=8)
    ax_d.legend(fontsize=7)
    fig.suptitle(f"{dim}D marginal stability along the strain (BCM, mu = inf)")
    save_figure(plt, fig, png, table, WINDOW_HEADER, rows)
