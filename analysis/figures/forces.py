"""Figures of force solutions: distributions and Table 1 (Fig. 4(a),(c),(d), S4), the
ensemble (Fig. 3(a), S3), anisotropies (Fig. 3(b), S14), stress correlations (S8) and the
paper's two methods (S1(b)).  They only plot what analysis computed."""

import numpy as np

from analysis.figures.common import pyplot, save_figure, write_table_markdown
from analysis.observables.ensemble_stats import ENSEMBLE_COLUMNS
from analysis.observables.stability import TABLE_HEADER, table_row
from analysis.io.statuses import RESULTS


def force_distributions_figure(by_phi, ranges, dim, png, table, table1_md):
    """``by_phi``: {phi: (ForceDistribution, GapStatistics, StabilityRow)} in the steady state;
    ``ranges``: the fit ranges {"theta", "theta_b", "gap"}: (lo, hi)."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 9), constrained_layout=True)
    (ax_p, ax_s), (ax_t, ax_b) = axes
    phis = sorted(by_phi)
    colors = plt.cm.viridis(np.linspace(0, 0.9, max(len(phis), 1)))
    for color, phi in zip(colors, phis):
        fd, _, row = by_phi[phi]
        if fd.n_solutions == 0:
            continue
        x, p = fd.histogram(bins=40)
        ax_p.plot(x, p, color=color, label=f"$\\phi$ = {phi:.3f}: {fd.n_solutions} solutions, "
                  f"{100 * fd.zero_fraction:.0f}% zero")
        x, p = fd.histogram(bins=36, log=True, f_min=1e-6)
        keep = (p > 0) & (x < 1)
        ax_s.loglog(x[keep], p[keep], "o-", ms=3, color=color, label=f"$\\phi$ = {phi:.3f}")
        for fit, ls in ((fd.theta, "-"), (fd.theta_b, ":")):
            if fit.ok:
                xs = np.geomspace(fit.lo, fit.hi, 10)
                k = np.argmin(abs(np.log(x) - np.log(fit.hi)))
                ax_s.plot(xs, p[k] * (xs / x[k]) ** fit.exponent, ls, color="maroon", lw=1.5)
    ax_p.set_xlabel(r"$f / \langle f_c \rangle$")
    ax_p.set_ylabel(r"$P(f)$ (load-bearing contacts)")
    ax_p.set_title("steady-state contact forces, BCM mu = inf, random guesses", fontsize=9)
    ax_p.legend(fontsize=6)
    ax_s.set_xlabel(r"$f / \langle f_c \rangle$")
    ax_s.set_ylabel(r"$P(f)$")
    ax_s.set_title(r"small forces; fits (maroon): $\theta$ solid, $\theta_b$ dotted, on their ranges", fontsize=9)
    ax_s.legend(fontsize=6)
    rows = [(by_phi[phi][2], phi) for phi in phis]
    for ax, value, err, bound, name, bname in (
            (ax_t, "theta", "theta_error", "theta_bound", r"$\theta$", r"$1/\gamma_g - 2$"),
            (ax_b, "theta_b", "theta_b_error", "theta_b_bound", r"$\theta_b$", r"$1 - 2\gamma_g$")):
        ax.errorbar(phis, [getattr(r, value) for r, _ in rows], yerr=[getattr(r, err) for r, _ in rows],
                    fmt="o-", capsize=3, label=name)
        ax.plot(phis, [getattr(r, bound) for r, _ in rows], "s--", mfc="none", label=bname)
        ax.set_xlabel(r"packing fraction $\phi$")
        ax.set_ylabel("exponent")
        ax.legend(fontsize=8)
        ax.set_title(f"stability needs {name} > {bname}", fontsize=9)
    fig.suptitle(f"{dim}D steady-state force distributions and marginal stability (Table 1)")
    trows = [table_row(r) for r, _ in rows]
    save_figure(plt, fig, png, table, TABLE_HEADER, trows)
    rng = {name: ranges[name] for name in ("theta", "theta_b", "gap")}
    write_table_markdown(table1_md, TABLE_HEADER, trows,
                         f"Table 1 analog ({dim}D, steady state, BCM mu = inf): theta fitted on "
                         f"f/<f_c> in {list(rng['theta'])}, theta_b on {list(rng['theta_b'])}, "
                         f"gamma_g on the gaps h in {list(rng['gap'])} (maximum likelihood; "
                         "errors are one standard deviation).")


def ensemble_figure(rows, null_fit, dim, png, table):
    """``rows``: the ensemble table (``ensemble_rows``: per density alpha_mean of the
    solutions and of their normal forces, the random baseline, D_ns/(D(D+1)/2 N));
    ``null_fit``: LinearZero of D_ns/(D(D+1)/2 N) against phi (or None)."""
    plt = pyplot()
    fig, (ax_a, ax_d) = plt.subplots(1, 2, figsize=(11, 4.3), constrained_layout=True)
    col = {name: [r[k] for r in rows] for k, name in enumerate(ENSEMBLE_COLUMNS)}
    phis = col["phi"]
    for key, fmt, label in (("alpha", "o-", r"$\alpha_{mean}$ of the solution vectors F"),
                            ("alpha_normal", "D-", r"$\alpha_{mean}$ of the normal forces $f_n$")):
        ax_a.errorbar(phis, col[f"{key}_mean"], yerr=col[f"{key}_std"], fmt=fmt, capsize=3, label=label)
    ax_a.plot(phis, col["alpha_random_baseline"], "s--", mfc="none",
              label="random vectors, components from the measured P(f_n)")
    ax_a.axhline(np.degrees(np.arccos(0.75)), color="maroon", label="random uniform components: 41.4 deg")
    ax_a.set_xlabel(r"packing fraction $\phi$")
    ax_a.set_ylabel(r"mean angle between solutions $\alpha_{mean}$ (deg)")
    ax_a.legend(fontsize=7)
    ax_a.set_title("steady state, BCM mu = inf; 0: unjammed (only F = 0)", fontsize=9)
    ax_d.errorbar(phis, col["d_ns_scaled_mean"], yerr=col["d_ns_scaled_std"], fmt="s", capsize=3, color="k",
                  label="measured")
    if null_fit is not None and np.isfinite(null_fit.zero):
        x = np.linspace(min(null_fit.zero, min(phis)), max(phis), 20)
        ax_d.plot(x, null_fit.slope * x + null_fit.intercept, color="green",
                  label=f"linear fit: zero at $\\phi$ = {null_fit.zero:.3f} +- {null_fit.zero_error:.3f}")
    ax_d.axhline(0, color="grey", lw=0.8)
    ax_d.set_xlabel(r"packing fraction $\phi$")
    ax_d.set_ylabel(r"$D_{ns} / (D(D+1)/2 \cdot N)$")
    ax_d.legend(fontsize=7)
    ax_d.set_title("null-space dimension of M (dense SVD), steady state", fontsize=9)
    fig.suptitle(f"{dim}D ensembles of independent force solutions")
    save_figure(plt, fig, png, table, ENSEMBLE_COLUMNS, rows)


def anisotropy_figure(stress, fabric, isostatic, dim, png, table):
    """``stress`` / ``fabric``: {phi: (strain, mean, std, n)} of SA / FA; ``isostatic``:
    {phi: strain where Z = D + 1 (NaN: not found)}."""
    plt = pyplot()
    fig, (ax_s, ax_f) = plt.subplots(1, 2, figsize=(11, 4.3), constrained_layout=True)
    colors = dict(zip(sorted(fabric), plt.cm.viridis(np.linspace(0, 0.9, len(fabric)))))
    rows = []
    for phi, (strain, m, s, n) in sorted(stress.items()):
        ax_s.plot(strain, m, "o-", ms=3, color=colors[phi], label=f"$\\phi$ = {phi:.3f} ({n} seeds)")
        rows += [["stress", phi, strain[k], m[k], s[k]] for k in range(len(strain))]
    for phi, (strain, m, s, n) in sorted(fabric.items()):
        ax_f.plot(strain, m, color=colors[phi], label=f"$\\phi$ = {phi:.3f}")
        rows += [["fabric", phi, strain[k], m[k], s[k]] for k in range(len(strain))]
    for phi, g in isostatic.items():
        if np.isfinite(g):
            for ax in (ax_s, ax_f):
                ax.axvline(g, color=colors[phi], ls="--", lw=0.8)
    sa = "(P1 - P3)/(P1 + P2 + P3)" if dim == 3 else "(P2 - P1)/(P1 + P2), as printed in the SI"
    ax_s.set_ylabel(f"stress anisotropy {sa}", fontsize=8)
    ax_f.set_ylabel("fabric anisotropy (l1 - lD)/tr of <n n>", fontsize=8)
    for ax in (ax_s, ax_f):
        ax.set_xlabel(r"strain $\gamma$")
        ax.legend(fontsize=7)
    ax_s.set_title("BCM mu = inf, solved frames; dashed: Z = D + 1", fontsize=9)
    ax_f.set_title("all contacts of the AQS network", fontsize=9)
    fig.suptitle(f"{dim}D stress and fabric anisotropy against strain")
    save_figure(plt, fig, png, table, ["quantity", "phi", "strain", "mean", "std"], rows)


def stress_correlation_figure(by_phi, planes_phi, planes, dim, png, table):
    """``by_phi``: {phi: StressCorrelation in the shear plane}; ``planes``: {plane:
    StressCorrelation} at ``planes_phi``."""
    plt = pyplot()
    fig, (ax_a, ax_b) = plt.subplots(1, 2, figsize=(11, 4.3), constrained_layout=True)
    colors = plt.cm.viridis(np.linspace(0, 0.9, max(len(by_phi), 1)))
    rows = []
    shear = "xz" if dim == 3 else "xy"
    for color, (phi, c) in zip(colors, sorted(by_phi.items())):
        ax_a.plot(c.distance, c.correlation, "o-", ms=3, color=color, label=f"$\\phi$ = {phi:.3f}")
        ax_a.plot(c.distance, c.connected, ":", lw=1, color=color)
        rows += [[phi, shear, c.distance[k], c.correlation[k], c.n_pairs[k], c.connected[k]]
                 for k in range(c.distance.size)]
    for plane, c in planes.items():
        ax_b.plot(c.distance, c.correlation, "o-", ms=3, label=plane + (" (shear plane)" if plane == shear else ""))
        rows += [[planes_phi, plane, c.distance[k], c.correlation[k], c.n_pairs[k], c.connected[k]]
                 for k in range(c.distance.size)]
    for ax in (ax_a, ax_b):
        ax.axhline(0, color="grey", lw=0.8)
        ax.set_xlabel("separation X of the contacts (units of the small diameter)")
        ax.set_ylabel(r"$C_{ab}(X)$")
        ax.legend(fontsize=7)
    ax_a.set_title(f"bond stress {shear}, steady state, BCM mu = inf (dotted: mean taken off)", fontsize=9)
    ax_b.set_title(f"planes at $\\phi$ = {planes_phi:.3f}", fontsize=9)
    fig.suptitle(f"{dim}D spatial correlation of the contact stress")
    save_figure(plt, fig, png, table, ["phi", "plane", "distance", "correlation", "n_pairs", "connected"], rows)


def methods_figure(by_method, dim, png, table):
    """``by_method``: {method: {phi: dict(mean_force, rel_unpolished, rel_polished, status)}}."""
    plt = pyplot()
    fig, (ax_f, ax_r) = plt.subplots(1, 2, figsize=(11, 4.3), constrained_layout=True)
    rows = []
    for marker, (method, by_phi) in zip("os^D", by_method.items()):
        phis = sorted(by_phi)
        fc = [np.nanmean(by_phi[p]["mean_force"]) if len(by_phi[p]["mean_force"]) else np.nan for p in phis]
        ru = [np.nanmax(by_phi[p]["rel_unpolished"]) if len(by_phi[p]["rel_unpolished"]) else np.nan for p in phis]
        rp = [np.nanmax(by_phi[p]["rel_polished"]) if len(by_phi[p]["rel_polished"]) else np.nan for p in phis]
        ax_f.plot(phis, fc, marker + "-", label=method)
        ax_r.semilogy(phis, ru, marker + "-", label=f"{method}: its own minimiser")
        ax_r.semilogy(phis, rp, marker + "--", mfc="none", label=f"{method}: after the common polish")
        for p, a, b, c in zip(phis, fc, ru, rp):
            st = by_phi[p]["status"]
            rows.append([method, p, a, b, c, " ".join(f"{s}:{st.count(s)}" for s in sorted(set(st)))])
            if any(s not in RESULTS for s in st):
                ax_r.annotate("failed", (p, b if np.isfinite(b) else 1.0), fontsize=7, color="red")
    ax_f.set_xlabel(r"packing fraction $\phi$")
    ax_f.set_ylabel(r"$\langle f_c \rangle$ (units of the guess scale)")
    ax_f.legend(fontsize=7)
    ax_r.set_xlabel(r"packing fraction $\phi$")
    ax_r.set_ylabel(r"max |net force or torque/R| / $\langle f_c \rangle$")
    ax_r.legend(fontsize=6)
    fig.suptitle(f"{dim}D the paper's null-space method vs direct minimisation (steady state, mu = inf)")
    save_figure(plt, fig, png, table, ["method", "phi", "mean_force", "rel_residual_unpolished",
                                 "rel_residual_polished", "statuses"], rows)


def force_network_figure(records, labels, png, table):
    """3D force networks of one run (a panel per record): contacts with |F_c| > <|F_c|> as
    lines of width ~ f_n / <f_n> (red), the other backbone contacts thin (grey), contacts
    outside the backbone faint (blue), drawn from x_i to x_i + branch; the box outline."""
    plt = pyplot()
    n = len(records)
    fig = plt.figure(figsize=(5.0 * n, 5.2), constrained_layout=True)
    rows = []
    for k, (rec, label) in enumerate(zip(records, labels)):
        ax = fig.add_subplot(1, n, k + 1, projection="3d")
        c = rec["contact"]
        force = np.asarray(c.get("force", np.zeros(len(rec["contacts"]))), float)
        backbone = np.asarray(c.get("backbone", np.zeros(len(rec["contacts"]))), bool)
        start = np.asarray(rec["position"])[rec["contacts"][:, 0]]
        seg = np.stack([start, start + np.asarray(rec["branch"])], axis=1)
        loaded = np.nan_to_num(force) > 0
        mean = float(force[loaded].mean()) if loaded.any() else 0.0
        strong = loaded & (force > mean)
        weak = backbone & ~strong
        idle = ~backbone & ~strong             # contacts no admissible solution loads
        from mpl_toolkits.mplot3d.art3d import Line3DCollection
        if idle.any():
            ax.add_collection3d(Line3DCollection(seg[idle], colors="tab:blue", linewidths=0.3, alpha=0.3))
        if weak.any():
            ax.add_collection3d(Line3DCollection(seg[weak], colors="0.6", linewidths=0.4, alpha=0.5))
        if strong.any():
            fn = np.asarray(c["force_normal"], float)[strong]
            ax.add_collection3d(Line3DCollection(seg[strong], colors="tab:red",
                                                 linewidths=0.6 + 1.6 * fn / fn.mean(), alpha=0.9))
        L, t = rec["box_lengths"], rec["box_tilt"]
        corners = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float)
        corners = corners * L + np.outer(corners[:, 2], [t, 0, 0])
        for a, b in ((0, 1), (0, 2), (1, 3), (2, 3), (4, 5), (4, 6), (5, 7), (6, 7), (0, 4), (1, 5), (2, 6), (3, 7)):
            ax.plot(*corners[[a, b]].T, color="k", lw=0.5)
        ax.set_xlim(min(0, t), L[0] + max(0, t))
        ax.set_ylim(0, L[1])
        ax.set_zlim(0, L[2])
        ax.set_box_aspect((L[0] + abs(t), L[1], L[2]))
        ax.set_axis_off()
        ax.set_title(f"{label}: strain {rec['strain']:.3f}\n{int(strong.sum())} strong of "
                     f"{int(loaded.sum())} loaded contacts; backbone {int(backbone.sum())}", fontsize=8)
        rows.append([label, rec["strain"], len(rec["contacts"]), int(loaded.sum()), int(strong.sum()),
                     int(backbone.sum()), mean])
    fig.suptitle("3D force network (BCM mu = inf): red |F_c| > <|F_c|> (width ~ f_n), grey the rest of "
                 "the load-bearing backbone, faint blue contacts no solution loads", fontsize=9)
    save_figure(plt, fig, png, table, ["frame", "strain", "contacts", "load_bearing", "strong", "backbone",
                                       "mean_force"], rows)
