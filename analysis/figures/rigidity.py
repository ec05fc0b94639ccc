"""Figures of the 2D rigidity analysis: percolation probabilities against strain and Z
with the floppy / intermediate / stressed phases and cluster sizes (Fig. 5(b), 5(d),
S11-S13), and pictures of the force network on the rigid clusters (Fig. 5(c), S15)."""

import numpy as np

from analysis.figures.common import pyplot, save_figure
from analysis.rigidity.clusters import disc_classes, in_large_cluster

FLAGS = (("rigid", "all", "-"), ("rigid", "one", ":"), ("stressed", "all", "--"), ("stressed", "one", "-."))


def percolation_figure(by_phi, showcase, png, table):
    """``by_phi``: {phi: dict(strain=Table-like columns of percolation_strain.csv,
    z=..., sizes=..., sizes_dz=... (optional: cluster_sizes_dz.csv), conventions=...
    (optional: percolation_z_conventions.csv))}; ``showcase``: the density whose P(Z) gets
    the phase shading and whose n(s) is drawn per dZ (the middle density when it is not
    among them).  With the conventions tables, a third row: P against Z in each Z
    convention (showcase density) and each convention's Z at P = 1/2 against phi, beside
    the paper's Z_c."""
    if showcase not in by_phi:
        showcase = sorted(by_phi)[len(by_phi) // 2]
    plt = pyplot()
    with_conventions = all(v.get("conventions") is not None for v in by_phi.values())
    fig, axes = plt.subplots(3 if with_conventions else 2, 2, figsize=(12, 13.5 if with_conventions else 9),
                             constrained_layout=True)
    (ax_r, ax_s), (ax_z, ax_n) = axes[:2]
    phis = sorted(by_phi)
    colors = dict(zip(phis, plt.cm.viridis(np.linspace(0, 0.9, len(phis)))))
    rows = []
    for phi in phis:
        st, zt, sizes = by_phi[phi]["strain"], by_phi[phi]["z"], by_phi[phi]["sizes"]
        for what, direction, ls in FLAGS:
            col = f"percolates_{what}_{direction}"
            ax = ax_r if what == "rigid" else ax_s
            ax.plot(st["strain"], st[col], ls, color=colors[phi],
                    label=f"$\\phi$ = {phi:.3f}, {direction}" if ls in ("-", "--") or phi == phis[0] else None)
            if direction == "all":
                ax_z.plot(zt["z"], zt[col], ls, color=colors[phi],
                          label=f"$\\phi$ = {phi:.3f} {what}" if phi in (phis[0], phis[-1]) or phi == showcase else None)
            rows += [[phi, "strain", col, x, p] for x, p in zip(st["strain"], st[col])]
            rows += [[phi, "z", col, x, p] for x, p in zip(zt["z"], zt[col])]
        s = np.sqrt(sizes["s_low"] * sizes["s_high"])
        for col, ls in (("n_s_rigid", "-"), ("n_s_stressed", "--")):
            keep = sizes[col] > 0
            ax_n.loglog(s[keep], sizes[col][keep], "o" + ls, ms=3, color=colors[phi],
                        label=f"$\\phi$ = {phi:.3f} {col[4:]}")
    # phases of the showcase density: floppy below rigid percolation (P_rigid,all < 1/2),
    # intermediate between the two, stressed above rigid+stress percolation
    z = by_phi[showcase]["z"]
    zr = _crossing(z["z"], z["percolates_rigid_all"])
    zs = _crossing(z["z"], z["percolates_stressed_all"])
    zmin, zmax = np.nanmin(z["z"]), np.nanmax(z["z"])
    for lo, hi, color, name in ((zmin, zr, "tab:blue", "F"), (zr, zs, "tab:green", "R"),
                                (zs, zmax, "tab:red", "R+S")):
        if np.isfinite(lo) and np.isfinite(hi) and hi > lo:
            ax_z.axvspan(lo, hi, color=color, alpha=0.12)
            ax_z.text(0.5 * (lo + hi), 0.5, name, ha="center", fontsize=10)
    ax_z.set_title(f"P against Z (= 2C/N), 'all'; phases shaded for $\\phi$ = {showcase:.3f}: "
                   f"Z_rigid = {zr:.3f}, Z_rigid+stress = {zs:.3f}", fontsize=8)
    for ax, what in ((ax_r, "rigid"), (ax_s, "rigid + stress (over-constrained)")):
        ax.set_xlabel(r"strain $\gamma$")
        ax.set_ylabel(f"P(percolating {what} cluster)")
        ax.axhline(0.5, color="maroon", lw=0.8)
        ax.legend(fontsize=6)
    ax_z.set_xlabel("Z = 2C/N")
    ax_z.set_ylabel("percolation probability (solid rigid, dashed rigid+stress)")
    ax_z.legend(fontsize=6)
    # Fig. 5(d): n(s) of rigid + stress clusters at dZ = Z_c - Z below each configuration's
    # own Z_c (its cluster first spanning one direction), for the showcase density
    dz = by_phi[showcase].get("sizes_dz")
    if dz is not None:
        s = np.sqrt(dz["s_low"] * dz["s_high"])
        cols = [c for c in dz.columns if c.startswith("n_s_dz")]
        for color, col in zip(plt.cm.plasma(np.linspace(0, 0.8, len(cols))), cols):
            keep = dz[col] > 0
            ax_n.loglog(s[keep], dz[col][keep], "s-", ms=3, lw=1.5, color=color,
                        label=rf"$\phi$ = {showcase:.3f} rigid+stress, dZ = {col[6:]}")
        top = [dz[c][dz[c] > 0] for c in cols if (dz[c] > 0).any()]
        if top:
            ref = s[1:max(3, len(s) // 3)]
            ax_n.loglog(ref, float(np.max(top[0])) * (ref / ref[0]) ** -1.75, color="maroon", lw=1.0,
                        label="slope -1.75 (the paper)")
    ax_n.set_xlabel("cluster size s (discs)")
    ax_n.set_ylabel("n(s) per disc")
    ax_n.set_title("circles: near the rigid threshold, per density\nsquares (Fig. 5(d)): rigid+stress "
                   "clusters at dZ = Z_c - Z below each configuration's Z_c", fontsize=7)
    ax_n.legend(fontsize=5)
    if with_conventions:
        rows += _convention_panels(plt, axes[2], by_phi, showcase)
    fig.suptitle("2D rigidity percolation over seeds, extended (3 x 3 Lees-Edwards copies) definition;"
                 " 'all' = x and y, 'one' = x or y")
    save_figure(plt, fig, png, table, ["phi", "axis", "flag", "x", "probability"], rows)


def _convention_panels(plt, axes, by_phi, showcase):
    """Which Z convention the paper's Z_c correspond to: P(rigid, all) and P(rigid +
    stress, all) against Z in each convention for the showcase density (left), and each
    convention's Z at P = 1/2 against phi (right), with the paper's 2.89 and 3.0."""
    from analysis.figures.common import Z_LABELS
    from analysis.observables.paper_values import PAPER

    ax_p, ax_c = axes
    rows, phis = [], sorted(by_phi)
    colors = dict(zip(Z_LABELS, plt.cm.tab10(np.arange(len(Z_LABELS)))))
    for conv in Z_LABELS:
        for phi in phis:
            t = by_phi[phi]["conventions"]
            if conv not in t:
                continue
            z = t[conv]
            ok = np.isfinite(z)
            for flag, ls, marker in (("rigid_all", "-", "o"), ("stressed_all", "--", "s")):
                p = t[f"{conv}_p_{flag}"]
                if phi == showcase:
                    ax_p.plot(z[ok], p[ok], ls, color=colors[conv],
                              label=Z_LABELS[conv] if flag == "rigid_all" else None)
                ax_c.plot(phi + (0.001 if ls == "--" else 0.0), _crossing(z[ok], p[ok]), marker, color=colors[conv],
                          mfc="none" if ls == "--" else colors[conv],
                          label=Z_LABELS[conv] if flag == "rigid_all" and phi == phis[0] else None)
                rows += [[phi, conv, f"percolates_{flag}", x, q] for x, q in zip(z[ok], p[ok])]
    for key, ls in (("z_c_rigid", "-"), ("z_c_stressed", "--")):
        value = PAPER[key][0]
        for ax in (ax_p, ax_c):
            (ax.axvline if ax is ax_p else ax.axhline)(value, color="k", ls=ls, lw=0.8)
    ax_p.axhline(0.5, color="maroon", lw=0.8)
    ax_p.set(xlabel="Z in each convention", ylabel="P (solid rigid, dashed rigid + stress; 'all')")
    ax_p.set_title(f"$\\phi$ = {showcase:.3f}: which Z has the paper's thresholds "
                   f"(black: {PAPER['z_c_rigid'][0]} rigid, {PAPER['z_c_stressed'][0]} rigid + stress)", fontsize=8)
    ax_p.legend(fontsize=6)
    ax_c.set(xlabel=r"packing fraction $\phi$", ylabel="Z at P = 1/2 (filled rigid, open rigid + stress)")
    ax_c.set_title("the thresholds per convention against the paper's (black lines; open points\n"
                   "shifted by +0.001 in phi)", fontsize=8)
    ax_c.legend(fontsize=6)
    return rows


def _crossing(x, p):
    from analysis.rigidity.percolation_stats import first_crossing

    return first_crossing(x, p)


def overlay_figure(panels, png, table):
    """``panels``: list of dict(frame (network Frame), rigidity (per-frame rigidity data),
    force (|F_c| per contact, mu = inf), strain, z): discs coloured floppy / rigid /
    over-constrained, strong contacts (f_c > <f_c>) white."""
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle

    plt = pyplot()
    n = len(panels)
    fig, axes = plt.subplots(1, n, figsize=(4.2 * n, 4.6), constrained_layout=True, squeeze=False)
    rows = []
    for ax, p in zip(axes[0], panels):
        f, rig, force = p["frame"], p["rigidity"], p["force"]
        classes = disc_classes(rig.site_cluster, rig.overconstrained)
        big = in_large_cluster(rig.site_cluster)
        color = np.array(["orange", "tab:green", "tab:blue"])[classes]     # floppy, rigid, over-constrained
        ax.add_collection(PatchCollection([Circle(x, r) for x, r in zip(f.position, f.radius)],
                                          facecolor=color, edgecolor="none", alpha=0.9))
        strong = np.zeros(f.n_contacts, bool)
        if force is not None and force.size and force.mean() > 0:
            strong = force > force.mean()
        i = f.contacts[strong, 0]
        seg = np.stack([f.position[i], f.position[i] + f.branch[strong]], axis=1)
        ax.add_collection(LineCollection(seg, colors="white", linewidths=1.0))
        L = f.box_lengths
        ax.plot([0, L[0], L[0] + f.box_tilt, f.box_tilt, 0], [0, 0, L[1], L[1], 0], "k-", lw=0.8)
        ax.set_xlim(min(0, f.box_tilt) - 1, max(L[0], L[0] + f.box_tilt) + 1)
        ax.set_ylim(-1, L[1] + 1)
        ax.set_aspect("equal")
        ax.set_facecolor("0.25")
        ax.set_xticks([])
        ax.set_yticks([])
        n_oc = int(np.sum(rig.overconstrained))
        frac = float(np.mean(rig.overconstrained[f.contacts[strong]].any(axis=1))) if strong.any() else np.nan
        ax.set_title(f"$\\gamma$ = {p['strain']:.3f}, Z = {p['z']:.3f}\n{n_oc} over-constrained discs; "
                     f"{100 * frac:.0f}% of strong contacts touch one" if np.isfinite(frac)
                     else f"$\\gamma$ = {p['strain']:.3f}, Z = {p['z']:.3f}\n{n_oc} over-constrained; no forces",
                     fontsize=8)
        rows.append([p["strain"], p["z"], n_oc, int(big.sum()), int(strong.sum()), frac])
    fig.suptitle("orange: floppy or rigid clusters < 5 discs; green: rigid clusters; blue: over-constrained; "
                 "white: f_c > <f_c> (BCM mu = inf)", fontsize=9)
    save_figure(plt, fig, png, table, ["strain", "z", "n_overconstrained", "n_rigid_5plus", "n_strong",
                                 "strong_touching_overconstrained"], rows)


def finite_size_figure(percolation, thresholds, phi, png, table):
    """P(rigid) and P(rigid + stress) ("all") against strain per N at density ``phi``
    (left, middle) and the thresholds in Z against N at every density (right; the
    paper's 2.89 and 3.0 dotted).  ``percolation``: {N: {phi: (P vs strain, P vs Z, n)}};
    ``thresholds``: [SizeThreshold] (`finite_size.size_thresholds`)."""
    from analysis.observables.paper_values import PAPER
    from analysis.observables.finite_size import KINDS, ROW_HEADER

    plt = pyplot()
    fig, (ax_r, ax_s, ax_n) = plt.subplots(1, 3, figsize=(15, 4.5), constrained_layout=True)
    sizes = sorted(percolation)
    colors = dict(zip(sizes, plt.cm.plasma(np.linspace(0, 0.8, len(sizes)))))
    for N in sizes:
        st, _, n = percolation[N][phi]
        for (kind, column), ax in zip(KINDS, (ax_r, ax_s)):
            ax.plot(st["strain"], st[column], "-", color=colors[N], label=f"N = {N} ({n} configurations)")
    for (kind, _), ax in zip(KINDS, (ax_r, ax_s)):
        ax.axhline(0.5, color="0.6", lw=0.8)
        ax.set(xlabel="strain $\\gamma$", ylabel=f"P({kind}, all)", title=f"{kind}, $\\phi$ = {phi:.3f}")
        ax.legend(fontsize=8)
    phis = sorted({t.phi for t in thresholds})
    shades = dict(zip(phis, plt.cm.viridis(np.linspace(0, 0.9, len(phis)))))
    for t_phi in phis:
        for kind, marker, paper in (("rigid", "o-", PAPER["z_c_rigid"][0]), ("rigid + stress", "s--", PAPER["z_c_stressed"][0])):
            ts = [t for t in thresholds if t.phi == t_phi and t.kind == kind]
            ax_n.errorbar([t.N for t in ts], [t.z.value for t in ts], yerr=[t.z.error for t in ts], fmt=marker,
                          color=shades[t_phi], capsize=3,
                          label=f"{kind}, $\\phi$ = {t_phi:.3f}" if t_phi in (phis[0], phis[-1]) else None)
            if t_phi == phis[0]:
                ax_n.axhline(paper, color="k", ls=":", lw=0.8)
    ax_n.set(xscale="log", xlabel="N", ylabel="$Z_c$ (P = 1/2, Z = 2C/N)", title="thresholds (paper: 2.89, 3.0 dotted)")
    ax_n.legend(fontsize=7)
    save_figure(plt, fig, png, table, ROW_HEADER, [t.row() for t in thresholds])
