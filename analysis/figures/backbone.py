"""The load-bearing backbone along the strain: its size, its percolation, its Z, its
onset beside the BCM jamming strain and, in 2D, its overlap with the pebble game's
over-constrained discs.  Only plots what ``analysis.observables.backbone_series`` and
``analysis.observables.jamming`` computed."""

import numpy as np

from analysis.figures.common import Z_LABELS, pyplot, save_figure
from analysis.figures.thresholds import MARKERS, threshold_points
from analysis.io.table import write_rows
from analysis.observables.grouping import mean_by_density

LINES = ("-", "--", ":", "-.")


def backbone_figure(backbones, z_series, overlaps, thresholds, agreement, phis, dim, gamma_max,
                    png, table, thresholds_table, z_column="z"):
    """``backbones``: {mu text: [backbone Table per run]}; ``z_series``: [network
    Table per run] (for Z at the backbone's frames); ``overlaps``: {mu text: [overlap
    Table per run]} (2D; empty in 3D); ``thresholds``: {label: {phi: TransitionSummary}};
    ``agreement``: {(threshold label, phi): (frames compared, frames where the backbone is
    empty exactly when BCM is unjammed)};
    ``phis``: per run.  ``table`` gets the per-strain means, ``thresholds_table`` the
    thresholds and the status agreement."""
    plt = pyplot()
    n_panels = 5 if overlaps else 4
    fig, axes = plt.subplots(1, n_panels, figsize=(4.3 * n_panels, 4.2), constrained_layout=True)
    ax_f, ax_p, ax_z, ax_t = axes[:4]
    densities = sorted(set(phis))
    colors = dict(zip(densities, plt.cm.viridis(np.linspace(0, 0.9, len(densities)))))
    rows = []
    for m, (mu, runs) in enumerate(backbones.items()):
        ls = LINES[m % len(LINES)]
        fraction = mean_by_density(runs, phis, "particle_fraction")
        perc = mean_by_density(runs, phis, "percolates_all")
        perc_one = mean_by_density(runs, phis, "percolates_one")
        zb = mean_by_density(runs, phis, "z_backbone")
        cf = mean_by_density(runs, phis, "contact_fraction")
        jac = mean_by_density(overlaps[mu], phis, "jaccard") if overlaps else None
        over = mean_by_density(overlaps[mu], phis, "overconstrained_fraction") if overlaps else None
        for phi in densities:
            strain, mean, std, n = fraction[phi]
            label = f"$\\phi$ = {phi:.3f}" if m == 0 else None
            ax_f.plot(strain, mean, ls, color=colors[phi], label=label)
            ax_p.plot(perc[phi][0], perc[phi][1], ls, color=colors[phi], label=label)
            if jac is not None:
                axes[4].plot(jac[phi][0], jac[phi][1], ls, color=colors[phi], label=label)
            for k in range(len(strain)):
                rows.append([mu, phi, n, strain[k], mean[k], std[k], cf[phi][1][k], zb[phi][1][k],
                             perc[phi][1][k], perc_one[phi][1][k],
                             jac[phi][1][k] if jac is not None and k < len(jac[phi][1]) else np.nan,
                             over[phi][1][k] if over is not None and k < len(over[phi][1]) else np.nan])
        for s, z, phi in zip(runs, z_series, phis):     # every frame of every run against its Z
            frame = s["network_frame"].astype(int)
            ax_z.plot(z[z_column][frame], s["particle_fraction"], "o" if m == 0 else "x", ms=2.5,
                      color=colors[phi], mfc="none" if m else None, alpha=0.7)
        ax_f.plot([], [], ls, color="k", label=f"mu = {mu}")
    ax_f.set_xlabel(r"strain $\gamma$")
    ax_f.set_ylabel("fraction of particles in the backbone")
    ax_f.legend(fontsize=7, loc="lower right")
    ax_p.set_xlabel(r"strain $\gamma$")
    ax_p.set_ylabel("P(backbone percolates along all directions)")
    ax_p.set_ylim(-0.05, 1.05)
    ax_z.axvline(dim + 1, color="maroon", lw=1.2)
    ax_z.set_xlabel(Z_LABELS[z_column])
    ax_z.set_ylabel("backbone fraction (o: first mu, x: second)")
    colors_t = plt.cm.tab10(np.arange(len(thresholds)))
    trows = []
    for k, (label, by_phi) in enumerate(thresholds.items()):
        threshold_points(ax_t, densities, by_phi, label, MARKERS[k % len(MARKERS)], colors_t[k], gamma_max)
        for phi, s in sorted(by_phi.items()):
            compared, agree = agreement.get((label, phi), ("", ""))
            trows.append([label, phi, s.mean, s.std, s.n_found, s.n_from_start, s.n_never, compared, agree])
    ax_t.set_xlabel(r"packing fraction $\phi$")
    ax_t.set_ylabel(r"threshold strain $\gamma$")
    ax_t.set_ylim(-0.03 * gamma_max, 1.05 * gamma_max)
    ax_t.legend(fontsize=6, loc="best")
    if overlaps:
        axes[4].set_xlabel(r"strain $\gamma$")
        axes[4].set_ylabel("Jaccard(backbone, over-constrained discs)")
        axes[4].set_ylim(-0.05, 1.05)
    fig.suptitle(f"{dim}D load-bearing backbone: contacts with f_n > 0 in some admissible balanced "
                 f"solution (mean over seeds)", fontsize=10)
    save_figure(plt, fig, png, table,
                ["mu", "phi", "n_seeds", "strain", "particle_fraction_mean", "particle_fraction_std",
                 "contact_fraction_mean", "z_backbone_mean", "p_percolates_all", "p_percolates_one",
                 "jaccard_overconstrained_mean", "overconstrained_fraction_mean"], rows)
    write_rows(thresholds_table, ["threshold", "phi", "strain_mean", "strain_std", "n_found", "n_from_start",
                                 "n_never", "frames_compared_with_bcm", "frames_agreeing_with_bcm"], trows)
