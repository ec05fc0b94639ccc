"""The protocol study's figure and tables (analysis.observables.protocol_study computes the numbers)."""

import numpy as np

from analysis.figures.common import Z_LABELS, pyplot, save_figure
from analysis.figures.thresholds import MARKERS, threshold_points
from analysis.io.atomic import atomic_path
from analysis.observables.jamming import summarize_transitions
from analysis.observables.protocol_study import (
    PAPER_S5_STEADY_Z,
    PAPER_S5_WINDOWS,
    Z_CONVENTIONS,
)


def _by_phi(records, setting, dim, transition):
    out = {}
    for r in records:
        if r.setting == setting and r.dim == dim:
            out.setdefault(r.phi, []).append(transition(r))
    return {phi: summarize_transitions(ts) for phi, ts in out.items()}


def _mean_curve(records, setting, dim, phi, x, y):
    rs = [r for r in records if r.setting == setting and r.dim == dim and abs(r.phi - phi) < 1e-9]
    if not rs:
        return None
    n = min(len(getattr(r, x)) for r in rs)
    vals = np.array([np.nan_to_num(getattr(r, y)[:n], nan=0.0) for r in rs])
    return getattr(rs[0], x)[:n], vals.mean(axis=0), len(rs)


def protocol_figure(records, rows, settings, base, curve_phis, gamma_max, png, csv_path, md_path):
    """``settings``: setting labels in plotting order (``base`` first); ``rows`` from
    protocol_study.summarize."""
    plt = pyplot()
    dims = sorted({r.dim for r in records}, reverse=True)
    fig, axes = plt.subplots(len(dims) + 1, 2, figsize=(12, 4.2 * (len(dims) + 1)),
                             constrained_layout=True, squeeze=False)
    colors = plt.cm.tab10(np.arange(10))
    for row_k, dim in enumerate(dims):
        phis = sorted({r.phi for r in records if r.dim == dim})
        ax = axes[row_k, 0]
        for k, setting in enumerate(settings):
            by_phi = _by_phi(records, setting, dim, lambda r: r.jamming)
            if by_phi:
                threshold_points(ax, phis, by_phi, setting, MARKERS[k % len(MARKERS)],
                                  colors[k % 10], gamma_max)
        ax.set_title(f"{dim}D: BCM jamming strain (mu = inf) per setting; open circles at 0: "
                     f"jammed from the first frame, open triangles: never", fontsize=8)
        ax = axes[row_k, 1]
        threshold_points(ax, phis, _by_phi(records, base, dim, lambda r: r.jamming),
                          f"BCM jamming ({base})", "o", "k", gamma_max)
        for k, c in enumerate(Z_CONVENTIONS):
            threshold_points(ax, phis, _by_phi(records, base, dim, lambda r, c=c: r.isostatic[c]),
                              f"{Z_LABELS[c]} = {dim + 1}", MARKERS[(k + 1) % len(MARKERS)],
                              colors[(k + 1) % 10], gamma_max)
        ax.set_title(f"{dim}D, {base}: where each Z convention reaches D + 1 = {dim + 1}, "
                     f"beside the jamming strain", fontsize=8)
        for ax in axes[row_k]:
            ax.set_xlabel(r"packing fraction $\phi$")
            ax.set_ylabel(r"strain $\gamma$")
            ax.set_ylim(-0.03 * gamma_max, 1.05 * gamma_max)
            ax.legend(fontsize=6, loc="upper right")
    # Z and <f_c> along the strain at the reference densities (3D, base setting)
    ax_z, ax_f = axes[len(dims), 0], axes[len(dims), 1]
    dim = 3 if 3 in dims else dims[0]
    for k, phi in enumerate(curve_phis):
        zc = _mean_curve(records, base, dim, phi, "strain", "z_curve")
        fc = _mean_curve(records, base, dim, phi, "force_strain", "mean_force")
        if zc:
            ax_z.plot(zc[0], zc[1], color=colors[k], label=f"phi {phi:g} ({zc[2]} seeds)")
        if fc:
            ax_f.plot(fc[0], fc[1], "o-", ms=3, color=colors[k], label=f"phi {phi:g}")
    if dim == 3:
        for lo, hi, zlo, zhi in PAPER_S5_WINDOWS:
            ax_z.add_patch(plt.Rectangle((lo, zlo), hi - lo, zhi - zlo, fc="0.8", ec="0.4",
                                         alpha=0.5))
        ax_z.axhline(PAPER_S5_STEADY_Z, color="0.4", ls=":", lw=1,
                     label=f"paper S5, phi 0.61: Z windows (grey), steady {PAPER_S5_STEADY_Z}")
    ax_z.axhline(dim + 1, color="maroon", lw=1)
    ax_z.set_xlabel(r"strain $\gamma$")
    ax_z.set_ylabel("Z_all = 2C/N (mean over seeds)")
    ax_z.set_title(f"{dim}D, {base}: contact number along the strain", fontsize=8)
    ax_z.legend(fontsize=7, loc="lower right")
    ax_f.set_yscale("symlog", linthresh=1e-6)
    ax_f.set_xlabel(r"strain $\gamma$")
    ax_f.set_ylabel(r"$\langle f_c \rangle$ (BCM, mu = inf; 0 = unjammed)")
    ax_f.set_title(f"{dim}D, {base}: mean contact force (mean over seeds)", fontsize=8)
    ax_f.legend(fontsize=7)
    header = list(rows[0].keys()) if rows else ["setting"]
    save_figure(plt, fig, png, csv_path, header, [[r[h] for h in header] for r in rows])
    _write_markdown(rows, settings, md_path)


def _fmt(x, digits=3):
    return "-" if not np.isfinite(x) else f"{x:.{digits}f}"


def _write_markdown(rows, settings, path):
    lines = ["| setting | dim | phi | Z_all at strain 0 | steady Z: (D+1)-core / once / 2-core / "
             "all / load-bearing | gamma_J (mean +- spread; found / from start / never) | "
             "Z_all at gamma_J | steady frames solved | s per run |",
             "|---|---|---|---|---|---|---|---|---|"]
    order = {s: k for k, s in enumerate(settings)}
    for r in sorted(rows, key=lambda r: (order.get(r["setting"], 99), -r["dim"], r["phi"])):
        steady = " / ".join(_fmt(r[f"{c}_steady"], 2) for c in Z_CONVENTIONS)
        steady += " / " + _fmt(r["z_load_bearing_steady"], 2)
        jam = (f"{_fmt(r['gamma_J'])} +- {_fmt(r['gamma_J_std'])}" if r["n_found"] else "-")
        jam += f" ({r['n_found']} / {r['n_from_start']} / {r['n_never']})"
        lines.append(f"| {r['setting']} | {r['dim']}D | {r['phi']:.3f} | {_fmt(r['z_all_start'], 2)} | "
                     f"{steady} | {jam} | {_fmt(r['z_all_at_jamming'], 2)} | "
                     f"{_fmt(r['solved_steady'], 2)} | {_fmt(r['seconds_per_run'], 0)} |")
    with atomic_path(path) as tmp:
        with open(tmp, "w") as fh:
            fh.write("\n".join(lines) + "\n")
