"""Figures.  Each function only plots (and tabulates) what other modules computed."""

import csv

import numpy as np

from analysis.atomic import atomic_path


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def mean_by_density(series, phis, column):
    """Average one column over the seeds of each density, on the common strain grid."""
    out = {}
    for phi in sorted(set(phis)):
        rows = [s for s, p in zip(series, phis) if p == phi]
        n = min(len(s["strain"]) for s in rows)
        strain = rows[0]["strain"][:n]
        values = np.array([s[column][:n] for s in rows])
        out[phi] = (strain, values.mean(axis=0), values.std(axis=0), len(rows))
    return out


def z_stress_figure(series, phis, dim, png, table):
    """Z (rattlers removed) and LAMMPS shear stress against strain, one curve per phi.

    ``table`` receives the plotted numbers (strain, phi, mean and spread over seeds).
    """
    plt = _pyplot()
    z = mean_by_density(series, phis, "z")
    zsp = mean_by_density(series, phis, "z_single_pass")
    stress = mean_by_density(series, phis, "shear_stress")
    plane = "xz" if dim == 3 else "xy"
    fig, (ax_z, ax_s) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(z)))
    for color, phi in zip(colors, z):
        strain, zm, _, n = z[phi]
        ax_z.plot(strain, zm, color=color, label=f"$\\phi$ = {phi:.3f} ({n} seeds)")
        ax_z.plot(strain, zsp[phi][1], color=color, ls=":", lw=1)
        ax_s.plot(stress[phi][0], stress[phi][1], color=color)
    ax_z.axhline(dim + 1, color="maroon", lw=1.5, label=f"Z = D + 1 = {dim + 1}")
    ax_z.set_xlabel(r"strain $\gamma$")
    ax_z.set_ylabel("Z (solid: rattlers removed iteratively; dotted: once)")
    ax_z.legend(fontsize=7, loc="lower right", framealpha=0.85)
    ax_s.set_xlabel(r"strain $\gamma$")
    ax_s.set_ylabel(rf"LAMMPS shear stress $\sigma_{{{plane}}} = -P_{{{plane}}}$")
    ax_s.set_yscale("symlog", linthresh=1e-12)
    fig.suptitle(f"{dim}D AQS: contact number and shear stress")
    with atomic_path(png) as tmp:
        fig.savefig(tmp, dpi=120, format="png")
    plt.close(fig)
    with atomic_path(table) as tmp:
        with open(tmp, "w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow(["phi", "n_seeds", "strain", "z_mean", "z_std", "z_single_pass_mean",
                        "shear_stress_mean", "shear_stress_std"])
            for phi in z:
                strain, zm, zs, n = z[phi]
                for k in range(len(strain)):
                    w.writerow([phi, n, strain[k], zm[k], zs[k], zsp[phi][1][k],
                                stress[phi][1][k], stress[phi][2][k]])
