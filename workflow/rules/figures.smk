# Figures: each one only plots what analysis computed.  Every PNG (and its table) goes
# into `snakemake --report report.html` with the caption in workflow/report/<figure>.rst.

rule figure_z_stress:
    input:
        series=lambda w: run_files(w.dim, "series.csv", w.scene),
    output:
        png=fig_report("z_stress"),
        csv=FIG + "z_stress_{dim}.csv",
    log:
        FIG_LOG + "z_stress_{dim}.log",
    benchmark:
        FIG_BENCH + "z_stress_{dim}.tsv"
    params:
        z_column=Z_HEADLINE,
        phis=phis_of,
    script:
        "../scripts/figure_z_stress.py"


def _scene_forces(w):
    return [f for mu in scene_mus(w.dim) for f in run_files(w.dim, f"forces_mu{mu}.h5", w.scene, "forces")]


rule figure_force_strain:
    input:
        series=lambda w: run_files(w.dim, "series.csv", w.scene, "forces"),
        forces=_scene_forces,
    output:
        png=fig_report("force_strain"),
        csv=FIG + "force_strain_{dim}.csv",
    log:
        FIG_LOG + "force_strain_{dim}.log",
    params:
        z_column=Z_HEADLINE,
        phis=lambda w: phis_of(w, "forces"),
        mus=lambda w: scene_mus(w.dim),
    script:
        "../scripts/figure_force_strain.py"


def _percolation_dir(w):
    s = SYSTEMS["2d"]
    return [f"results/{w.scene}/2d/N{s['N']}/phi{fmt_phi(p)}/percolation/" for p in s["phi"]]


rule figure_phase_diagram:
    input:
        series=lambda w: run_files(w.dim, "series.csv", w.scene),
        forces=_scene_forces,
        jamming=lambda w: jamming_files(_scene_forces(w), w.dim, w.scene),
        dem=lambda w: run_files(w.dim, "dem_shear/series.csv", w.scene, "dem_shear")
                      if "dem_shear" in config["figures"] else [],
        thresholds=lambda w: [d + "thresholds.json" for d in _percolation_dir(w)]
                             if w.dim == "2d" and RIGIDITY else [],
    output:
        png=fig_report("phase_diagram"),
        csv=FIG + "phase_diagram_{dim}.csv",
    log:
        FIG_LOG + "phase_diagram_{dim}.log",
    params:
        z_column=Z_HEADLINE,
        phis=phis_of,
        force_phis=lambda w: phis_of(w, "forces"),
        dem_phis=lambda w: phis_of(w, "dem_shear"),
        mus=lambda w: scene_mus(w.dim),
        threshold_phis=lambda w: [fmt_phi(p) for p in SYSTEMS["2d"]["phi"]] if w.dim == "2d" and RIGIDITY else [],
        erate=DEM_SHEAR_RATE,
        gamma_max=lambda w: aqs_of(w)["gamma_max"],
    script:
        "../scripts/figure_phase_diagram.py"


rule figure_force_distributions:
    input:
        ensembles=lambda w: run_files(w.dim, "ensemble.h5", w.scene, "ensemble"),
        networks=lambda w: run_files(w.dim, "network.h5", w.scene, "ensemble"),
    output:
        png=fig_report("force_distributions"),
        csv=FIG + "force_distributions_{dim}.csv",
        table1=report(FIG + "table1_{dim}.md", caption="../report/table1.rst", category="Tables",
                      subcategory="{dim}"),
    log:
        FIG_LOG + "force_distributions_{dim}.log",
    benchmark:
        FIG_BENCH + "force_distributions_{dim}.tsv"
    params:
        phis=lambda w: phis_of(w, "ensemble"),
        strain_min=ENSEMBLE["strain_min"],
        ranges={"theta": DISTRIBUTIONS["theta_range"], "theta_b": DISTRIBUTIONS["theta_b_range"],
                "gap": DISTRIBUTIONS["gap_range"]},
    script:
        "../scripts/figure_force_distributions.py"


rule figure_marginal_stability:
    input:
        forces=lambda w: forces_files(w.dim, "inf", w.scene, "forces"),
        jamming=lambda w: jamming_files(forces_files(w.dim, "inf", w.scene, "forces"), w.dim, w.scene),
        networks=lambda w: run_files(w.dim, "network.h5", w.scene, "forces"),
        series=lambda w: run_files(w.dim, "series.csv", w.scene, "forces"),
    output:
        png=fig_report("marginal_stability"),
        csv=FIG + "marginal_stability_{dim}.csv",
        z_windows=FIG + "marginal_stability_z_{dim}.csv",
    log:
        FIG_LOG + "marginal_stability_{dim}.log",
    benchmark:
        FIG_BENCH + "marginal_stability_{dim}.tsv"
    params:
        phis=lambda w: phis_of(w, "forces"),
        windows=DISTRIBUTIONS["windows"],
        z_windows=lambda w: DISTRIBUTIONS["z_windows"] if w.dim == "3d" else None,
        z_column=Z_HEADLINE,
        gamma_max=lambda w: aqs_of(w)["gamma_max"],
        ranges={"theta": DISTRIBUTIONS["theta_range"], "theta_b": DISTRIBUTIONS["theta_b_range"],
                "gap": DISTRIBUTIONS["gap_range"]},
    script:
        "../scripts/figure_marginal_stability.py"


rule figure_ensemble:
    input:
        ensembles=lambda w: run_files(w.dim, "ensemble.h5", w.scene, "ensemble"),
    output:
        png=fig_report("ensemble"),
        csv=FIG + "ensemble_{dim}.csv",
    log:
        FIG_LOG + "ensemble_{dim}.log",
    params:
        phis=lambda w: phis_of(w, "ensemble"),
        N=lambda w: SYSTEMS[w.dim]["N"],
    script:
        "../scripts/figure_ensemble.py"


rule figure_anisotropy:
    input:
        series=lambda w: run_files(w.dim, "series.csv", w.scene, "forces"),
        forces=lambda w: forces_files(w.dim, "inf", w.scene, "forces"),
    output:
        png=fig_report("anisotropy"),
        csv=FIG + "anisotropy_{dim}.csv",
    log:
        FIG_LOG + "anisotropy_{dim}.log",
    params:
        phis=lambda w: phis_of(w, "forces"),
    script:
        "../scripts/figure_anisotropy.py"


rule figure_stress_correlation:
    input:
        ensembles=lambda w: run_files(w.dim, "ensemble.h5", w.scene, "ensemble"),
        networks=lambda w: run_files(w.dim, "network.h5", w.scene, "ensemble"),
    output:
        png=fig_report("stress_correlation"),
        csv=FIG + "stress_correlation_{dim}.csv",
        runs=FIG + "stress_correlation_{dim}_runs.csv",     # each run's far field: the claims' samples
    log:
        FIG_LOG + "stress_correlation_{dim}.log",
    benchmark:
        FIG_BENCH + "stress_correlation_{dim}.tsv"
    params:
        phis=lambda w: phis_of(w, "ensemble"),
    script:
        "../scripts/figure_stress_correlation.py"


rule figure_methods:
    input:
        forces=lambda w: [f for m in ("nullspace", "direct") for f in run_files(w.dim, f"methods/forces_{m}.h5", w.scene, "methods")],
    output:
        png=fig_report("methods"),
        csv=FIG + "methods_{dim}.csv",
    log:
        FIG_LOG + "methods_{dim}.log",
    wildcard_constraints:
        dim="3d",
    params:
        phis=lambda w: phis_of(w, "methods"),
        methods=["nullspace", "direct"],
    script:
        "../scripts/figure_methods.py"


rule figure_percolation:
    input:
        strain=lambda w: [d + "percolation_strain.csv" for d in _percolation_dir(w)],
        z=lambda w: [d + "percolation_z.csv" for d in _percolation_dir(w)],
        sizes=lambda w: [d + "cluster_sizes.csv" for d in _percolation_dir(w)],
        sizes_dz=lambda w: [d + "cluster_sizes_dz.csv" for d in _percolation_dir(w)],
        conventions=lambda w: [d + "percolation_z_conventions.csv" for d in _percolation_dir(w)],
    output:
        png=fig_report("percolation"),
        csv=FIG + "percolation_{dim}.csv",
    log:
        FIG_LOG + "percolation_{dim}.log",
    wildcard_constraints:
        dim="2d",
    params:
        phis=lambda w: [fmt_phi(p) for p in SYSTEMS["2d"]["phi"]],
        showcase=lambda w: OVERLAY.get("phi"),
    script:
        "../scripts/figure_percolation.py"


def _overlay_run(w):
    """The run drawn by the overlay figure: overlay.phi / overlay.seed of the scene, or the
    densest density and the first seed."""
    s = SYSTEMS["2d"]
    phi = OVERLAY.get("phi") if OVERLAY.get("phi") is not None else max(s["phi"])
    both = [x for x in section_seeds("forces", "2d") if x in section_seeds("rigidity", "2d")]
    seed = OVERLAY.get("seed") if OVERLAY.get("seed") is not None else (both or s["seeds"])[0]
    if phi not in s["phi"] or seed not in s["seeds"]:
        raise ValueError(f"scene {SCENE}: overlay phi {phi} / seed {seed} is not a 2D run of the scene "
                         f"(phi {s['phi']}, seeds {s['seeds']})")
    return RUN.format(scene=w.scene, dim="2d", N=s["N"], phi=fmt_phi(phi), seed=seed)


rule figure_overlay:
    input:
        network=lambda w: _overlay_run(w) + "/network.h5",
        rigidity=lambda w: _overlay_run(w) + "/rigidity.h5",
        forces=lambda w: _overlay_run(w) + "/forces_muinf.h5",
        series=lambda w: _overlay_run(w) + "/series.csv",
    output:
        png=fig_report("overlay"),
        csv=FIG + "overlay_{dim}.csv",
    log:
        FIG_LOG + "overlay_{dim}.log",
    wildcard_constraints:
        dim="2d",
    params:
        panels=OVERLAY["panels"],
    script:
        "../scripts/figure_overlay.py"


def _backbone_forces(w):
    return [f for mu in backbone_mus() for f in forces_files(w.dim, mu, w.scene, "backbone")]


rule figure_backbone:
    input:
        backbones=lambda w: [f for mu in backbone_mus() for f in run_files(w.dim, f"backbone_mu{mu}.h5", w.scene, "backbone")],
        forces=lambda w: _backbone_forces(w),
        jamming=lambda w: jamming_files(_backbone_forces(w), w.dim, w.scene),
        series=lambda w: run_files(w.dim, "series.csv", w.scene, "backbone"),
        rigidity=lambda w: run_files("2d", "rigidity.h5", w.scene, "backbone") if w.dim == "2d" and RIGIDITY else [],
    output:
        png=fig_report("backbone"),
        csv=FIG + "backbone_{dim}.csv",
        thresholds=FIG + "backbone_thresholds_{dim}.csv",
    log:
        FIG_LOG + "backbone_{dim}.log",
    params:
        z_column=Z_HEADLINE,
        phis=lambda w: phis_of(w, "backbone"),
        mus=lambda w: backbone_mus(),
        gamma_max=lambda w: aqs_of(w)["gamma_max"],
    script:
        "../scripts/figure_backbone.py"


def _force_network_run(w):
    """The 3D run of the force-network figure: force_network.phi / seed, or phi 0.61 (the
    nearest density) and the first seed with both force and backbone files."""
    s = SYSTEMS["3d"]
    phi = FORCE_NETWORK.get("phi") if FORCE_NETWORK.get("phi") is not None else min(s["phi"], key=lambda p: abs(p - 0.61))
    both = [x for x in section_seeds("forces", "3d") if x in section_seeds("backbone", "3d")]
    seed = FORCE_NETWORK.get("seed") if FORCE_NETWORK.get("seed") is not None else (both or s["seeds"])[0]
    if phi not in s["phi"] or seed not in both:
        raise ValueError(f"scene {SCENE}: force_network phi {phi} / seed {seed} is not a 3D run with force "
                         f"and backbone files (phi {s['phi']}, seeds {both})")
    return RUN.format(scene=w.scene, dim="3d", N=s["N"], phi=fmt_phi(phi), seed=seed)


rule figure_force_network:
    input:
        network=lambda w: _force_network_run(w) + "/network.h5",
        forces=lambda w: _force_network_run(w) + "/forces_muinf.h5",
        backbone=lambda w: _force_network_run(w) + "/backbone_muinf.h5",
    output:
        png=fig_report("force_network"),
        csv=FIG + "force_network_{dim}.csv",
    log:
        FIG_LOG + "force_network_{dim}.log",
    wildcard_constraints:
        dim="3d",
    script:
        "../scripts/figure_force_network.py"
