"""Figures along the strain: Z and stress (Fig. 1(b),(c), S1), the DEM validation (SI Fig. S2,
S9) and the mean force with Z (Fig. 2).  Each function only plots what other modules computed."""

import numpy as np

from analysis.figures.common import Z_LABELS, pyplot, save_figure
from analysis.observables.dem_compare import DEM_COLUMNS, dem_rows
from analysis.observables.grouping import mean_by_density
from analysis.io.statuses import SOLVED


def _z_axis(ax, dim, ylabel):
    """A Z-against-strain panel: the line Z = D + 1, labels, legend."""
    ax.axhline(dim + 1, color="maroon", lw=1.5, label=f"Z = D + 1 = {dim + 1}")
    ax.set_xlabel(r"strain $\gamma$")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=7, loc="lower right", framealpha=0.85)


def z_stress_figure(series, phis, dim, png, table, z_column="z"):
    """Z (the scene's headline convention ``z_column``, solid; the (D+1)-core, dotted)
    and LAMMPS shear stress against strain, one curve per phi.

    ``table`` receives the plotted numbers (strain, phi, mean and spread over seeds).
    """
    plt = pyplot()
    z = mean_by_density(series, phis, z_column)
    zsp = mean_by_density(series, phis, "z" if z_column != "z" else "z_single_pass")
    stress = mean_by_density(series, phis, "shear_stress")
    plane = "xz" if dim == 3 else "xy"
    fig, (ax_z, ax_s) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(z)))
    for color, phi in zip(colors, z):
        strain, zm, _, n = z[phi]
        ax_z.plot(strain, zm, color=color, label=f"$\\phi$ = {phi:.3f} ({n} seeds)")
        ax_z.plot(strain, zsp[phi][1], color=color, ls=":", lw=1)
        ax_s.plot(stress[phi][0], stress[phi][1], color=color)
    other = "z" if z_column != "z" else "z_single_pass"
    _z_axis(ax_z, dim, f"solid: {Z_LABELS[z_column]}\ndotted: {Z_LABELS[other]}")
    ax_s.set_xlabel(r"strain $\gamma$")
    ax_s.set_ylabel(rf"LAMMPS shear stress $\sigma_{{{plane}}} = -P_{{{plane}}}$")
    ax_s.set_yscale("symlog", linthresh=1e-12)
    fig.suptitle(f"{dim}D AQS: contact number and shear stress")
    rows = [[phi, z[phi][3], z[phi][0][k], z[phi][1][k], z[phi][2][k], zsp[phi][1][k],
             stress[phi][1][k], stress[phi][2][k]] for phi in z for k in range(len(z[phi][0]))]
    save_figure(plt, fig, png, table, ["phi", "n_seeds", "strain", f"{z_column}_mean", f"{z_column}_std",
                                 f"{other}_mean", "shear_stress_mean", "shear_stress_std"], rows)


def dem_figure(comparisons, labels, png, table):
    """BCM against DEM forces, f_n and |f_t|, one colour per system/density (SI Fig. S2).

    ``comparisons``: DemComparison objects; ``table`` gets the statistics per label.
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5), constrained_layout=True)
    for ax, kind in zip(axes, ("normal", "tangential")):
        hi = 0.0
        for cmp_, label in zip(comparisons, labels):
            x, y = getattr(cmp_, f"dem_{kind}"), getattr(cmp_, f"bcm_{kind}")
            r = getattr(cmp_, f"corr_{kind}")
            m = getattr(cmp_, f"median_rel_{kind}")
            text = (f"r = {r:.6f}, median |diff| / <f_n> = {m:.1e}" if cmp_.status == SOLVED
                    else f"BCM {cmp_.status}; DEM <f_n> = {cmp_.dem_normal.mean():.1e}")
            ax.plot(x, y, ".", ms=3, label=f"{label}: {text}")
            hi = max(hi, float(np.max(x, initial=0)), float(np.max(y, initial=0)))
        ax.plot([0, hi], [0, hi], color="k", lw=0.8)
        sym = "f_n" if kind == "normal" else "|f_t|"
        ax.set_xlabel(f"DEM ${sym}$")
        ax.set_ylabel(f"BCM ${sym}$ (started from the DEM forces)")
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle("Frictional DEM (Hertz-Mindlin, mu = 1) vs force balance on the DEM network")
    save_figure(plt, fig, png, table, DEM_COLUMNS, dem_rows(comparisons, labels))


def dem_shear_figure(series, phis, dim, png, table, shear_rate):
    """Z, <f_c> and the inertial number I against strain under the DEM shear protocol
    (mu = 1), per density, with the jamming strain where I falls below the quasistatic
    limit (``analysis.observables.dem_shear.dem_shear_study``: rate-made collisional forces
    are not a jammed network)."""
    from analysis.observables.dem_shear import dem_shear_study
    from analysis.observables.jamming import QUASISTATIC_I
    plt = pyplot()
    study = dem_shear_study(series, phis, dim, shear_rate)
    fig, (ax_z, ax_f, ax_i) = plt.subplots(1, 3, figsize=(15, 4), constrained_layout=True)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(study)))
    rows = []
    for color, (phi, d) in zip(colors, study.items()):
        gj, strain = d.jamming_strain, d.strain
        kinds = "/".join(t.kind for t in d.transitions)
        ax_z.plot(strain, d.z_all, color=color, label=f"$\\phi$ = {phi:.3f} ({d.n_seeds} seeds), "
                  + (f"$\\gamma_J$ = {gj:.3f}" if np.isfinite(gj) else kinds))
        ax_z.plot(strain, d.z_single_pass, color=color, ls=":", lw=1)
        ax_f.plot(strain, d.mean_force, color=color)
        for I in d.inertial:
            ax_i.plot(strain[:len(I)], I[:len(strain)], color=color, lw=1)
        if np.isfinite(gj):
            for ax in (ax_z, ax_f, ax_i):
                ax.axvline(gj, color=color, ls="--", lw=0.8)
        I_mean = d.inertial_geomean
        rows += [[phi, d.n_seeds, gj, strain[k], d.z_all[k], d.mean_force[k], I_mean[k]] for k in range(len(strain))]
    ax_i.axhline(QUASISTATIC_I, color="maroon", lw=1.2, label=f"quasistatic limit I = {QUASISTATIC_I:g}")
    ax_i.set_yscale("log")
    ax_i.set_xlabel(r"strain $\gamma$")
    ax_i.set_ylabel(r"inertial number $I = \dot\gamma d / \sqrt{P/\rho}$ (each seed)")
    ax_i.legend(fontsize=7)
    _z_axis(ax_z, dim, "Z (solid: 2C/N; dotted: discs with < D + 1 contacts dropped once)")
    ax_f.set_xlabel(r"strain $\gamma$")
    ax_f.set_ylabel(r"DEM $\langle f_c \rangle$")
    ax_f.set_yscale("log")
    fig.suptitle(f"{dim}D DEM shear, mu = 1, rate {shear_rate:g}: jamming strain (dashed) where "
                 f"the inertial number falls below {QUASISTATIC_I:g} (stress elastic, not rate-made)")
    save_figure(plt, fig, png, table, ["phi", "n_seeds", "jamming_strain", "strain", "z_all_mean",
                                 "mean_force_mean", "inertial_number_geomean"], rows)


def force_strain_figure(series, forces, phis, dim, png, table, z_column="z"):
    """Z (network, convention ``z_column``), BCM shear stress and <f_c> against strain per
    density (Fig. 1(a)-(c)), one line style per mu; ``forces``: {mu text: [force_series
    of each run]}."""
    plt = pyplot()
    z = mean_by_density(series, phis, z_column)
    fig, (ax_z, ax_s, ax_f) = plt.subplots(1, 3, figsize=(14, 4), constrained_layout=True)
    colors = dict(zip(sorted(z), plt.cm.viridis(np.linspace(0, 0.9, len(z)))))
    for phi in z:
        strain, zm, _, n = z[phi]
        ax_z.plot(strain, zm, color=colors[phi], label=f"$\\phi$ = {phi:.3f} ({n} seeds)")
    _z_axis(ax_z, dim, Z_LABELS[z_column])
    plane = "xz" if dim == 3 else "xy"
    rows = []
    for style, (mu, runs_) in zip(("-", "--", ":"), forces.items()):
        stress = mean_by_density(runs_, phis, "shear_stress")
        fc = mean_by_density(runs_, phis, "mean_force")
        for phi in stress:
            ax_s.plot(stress[phi][0], stress[phi][1], style, color=colors[phi])
            ax_f.plot(fc[phi][0], fc[phi][1], style, color=colors[phi],
                      label=f"mu = {mu}" if phi == min(stress) else None)
            rows += [[mu, phi, stress[phi][3], stress[phi][0][k], stress[phi][1][k], fc[phi][1][k]]
                     for k in range(len(stress[phi][0]))]
    for ax, name in ((ax_s, rf"BCM shear stress $\sigma_{{{plane}}}$"), (ax_f, r"BCM $\langle f_c \rangle$")):
        ax.set_xlabel(r"strain $\gamma$")
        ax.set_ylabel(name + " (0: unjammed)")
    ax_f.legend(fontsize=8)
    fig.suptitle(f"{dim}D AQS networks: force balance, one line style per mu (legend); "
                 "force scale set by the guesses, <|F0|> = 1")
    save_figure(plt, fig, png, table, ["mu", "phi", "n_seeds", "strain", "shear_stress_mean",
                                 "mean_force_mean"], rows)
