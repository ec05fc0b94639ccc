# Snakemake script: alpha_mean and the null-space dimension against density (Fig. 3(a), S3).
import sys

import numpy as np

sys.stderr = open(snakemake.log[0], "w")

from analysis.figures.common import group_by_density
from analysis.figures.forces import ensemble_figure
from analysis.forces.ensemble import mean_pairwise_angle
from analysis.io.force_file import read_forces
from analysis.observables.ensemble_stats import null_space_zero, random_angle_baseline

dim = int(snakemake.wildcards.dim[0])
phis = [float(p) for p in snakemake.params.phis]
by_phi = {}
for phi, paths in group_by_density(phis, snakemake.input.ensembles).items():
    alpha, alpha_n, d_ns, normals, n_contacts, n_sol = [], [], [], [], [], []
    for path in paths:
        _, frames = read_forces(path)
        for f in frames:
            n = len(f["contacts"])
            if f["attrs"]["null_space_dim"] >= 0:
                d_ns.append(f["attrs"]["null_space_dim"] / (dim * (dim + 1) / 2 * snakemake.params.N))
            if f["attrs"]["status"] != "solved":
                alpha.append(0.0 if f["attrs"]["status"] == "unjammed" else np.nan)
                alpha_n.append(alpha[-1])
                continue
            alpha.append(f["attrs"]["alpha_mean"])
            alpha_n.append(mean_pairwise_angle(f["normal"]))
            normals.append((f["normal"] / f["normal"].mean(axis=1, keepdims=True)).ravel())
            n_contacts.append(n)
            n_sol.append(len(f["normal"]))
    base = (random_angle_baseline(np.concatenate(normals), int(np.mean(n_contacts)), max(n_sol),
                                  np.random.default_rng(0)) if normals else np.nan)
    by_phi[phi] = dict(alpha=alpha, alpha_normal=alpha_n, baseline=base, d_ns_scaled=d_ns)
means = {phi: np.nanmean(v["d_ns_scaled"]) if len(v["d_ns_scaled"]) else np.nan for phi, v in by_phi.items()}
fit_pts = [(phi, m) for phi, m in means.items() if np.isfinite(m) and m > 0]
null_fit = null_space_zero(*zip(*fit_pts)) if len(fit_pts) >= 2 else None
ensemble_figure(by_phi, null_fit, dim, png=snakemake.output.png, table=snakemake.output.csv)
