# The claims table: every quantitative claim of the paper against this scene's runs
# (analysis.observables.claims; the verdict rules are in docs/claims.md).

CLAIMS = SPEC.section("claims")


def _claims_runs(w):
    """[dim, N, phi, seed, series path, {mu: force path}, {mu: bisection path}, DEM shear
    series path or None] of every run the table reads: each system's runs and its further
    sizes (force files on their forces seeds; the bisection files where the scene's
    forces.bisect_jamming is on; the DEM shear series where the scene lists dem_shear)."""
    out = []
    for dim in SYSTEMS:
        with_forces = set(runs(dim, "forces")) | set(size_runs(dim, "forces"))
        with_dem = set(runs(dim, "dem_shear")) if "dem_shear" in config["figures"] else set()
        for N, p, seed in runs(dim) + size_runs(dim):
            run = RUN.format(scene=w.scene, dim=dim, N=N, phi=p, seed=seed)
            forces = ({mu: f"{run}/forces_mu{mu}.h5" for mu in scene_mus(dim)}
                      if (N, p, seed) in with_forces else {})
            jamming = dict(zip(forces, jamming_files(list(forces.values()), dim, w.scene)))
            dem = f"{run}/dem_shear/series.csv" if (N, p, seed) in with_dem else None
            out.append([int(dim[0]), N, float(p), seed, f"{run}/series.csv", forces, jamming, dem])
    return out


def _cluster_phi():
    """The 2D density of the <Z_c> and n(s) rows: the grid's nearest to claims.cluster_phi."""
    return min(SYSTEMS["2d"]["phi"], key=lambda p: abs(p - CLAIMS["cluster_phi"]))


def _claims_inputs(w):
    rs = _claims_runs(w)
    dims = list(SYSTEMS)
    perc = percolation_by_size(w)
    fig = FIG.format(scene=w.scene)
    at = (perc[SYSTEMS["2d"]["N"]][SYSTEMS["2d"]["phi"].index(_cluster_phi())][1] if perc else None)
    # a figure the scene does not list gives no rows (a table of the analyses run)
    listed = set(config["figures"])
    three = "3d" in dims
    return {
        "series": [r[4] for r in rs],
        "forces": [f for r in rs for f in r[5].values()],
        "jamming": [f for r in rs for f in r[6].values()],
        "dem_shear": [r[7] for r in rs if r[7]],
        "ensemble": [fig + f"ensemble_{d}.csv" for d in dims] if "ensemble" in listed else [],
        "dem": [fig + f"dem_{d}.csv" for d in dims] if "dem" in listed else [],
        "table1": [fig + "force_distributions_3d.csv"] if three and "force_distributions" in listed else [],
        "stress_correlation": [fig + "stress_correlation_3d_runs.csv"] if three and "stress_correlation" in listed else [],
        "windows": [fig + "marginal_stability_3d.csv"] if three and "marginal_stability" in listed else [],
        "z_windows": [fig + "marginal_stability_z_3d.csv"] if three and "marginal_stability" in listed else [],
        "percolation": [d + name for entries in perc.values() for _, d, _ in entries
                        for name in ("percolation_strain.csv", "percolation_z.csv")],
        "cluster_sizes_dz": [at + "cluster_sizes_dz.csv"] if at else [],
        "critical_z": [at + "critical_z.json"] if at else [],
    }


rule figure_claims:
    input:
        unpack(_claims_inputs),
    output:
        csv=report("results/{scene}/figures/claims.csv", caption="../report/claims.rst", category="Claims"),
        md="results/{scene}/figures/claims.md",
    log:
        "results/{scene}/logs/figure_claims.log",
    params:
        runs=_claims_runs,
        mus=lambda w: scene_mus(),
        dims=lambda w: list(SYSTEMS),
        percolation=lambda w: {N: [(p, n) for p, _, n in entries] for N, entries in percolation_by_size(w).items()},
        cluster_phi=lambda w: _cluster_phi() if percolation_by_size(w) else None,
        z_curve_phi=CLAIMS["z_curve_phi"],
        rigidity_step=lambda w: (stage_settings(w.scene, "aqs", "2d")["dgamma"] * RIGIDITY["every"]
                                 if RIGIDITY else 0.0),
        ensemble_n=lambda w: {d: len(section_seeds("ensemble", d)) for d in SYSTEMS},
        dem_erate=lambda w: DEM_SHEAR_RATE if "dem_shear" in config["figures"] else None,
    script:
        "../scripts/figure_claims.py"
