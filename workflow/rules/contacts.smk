# The contact-rule scan (issue 35; docs/claims.md, "The contact convention"): Z_all at
# every gap of the grid, rebuilt from each run's stored positions, and the pre-registered
# calibration of the gap h_c* on the steady Z_all of 3D at claims.z_curve_phi.


rule contact_scan:
    input:
        RUN + "/network.h5",
    output:
        RUN + "/contact_scan.csv",
    log:
        RUN + "/logs/contact_scan.log",
    benchmark:
        RUN + "/benchmarks/contact_scan.tsv"
    resources:
        **job_resources("contact_scan"),
    shell:
        "python -m analysis contact-scan {input} -o {output} > {log} 2>&1"


def _scan_runs(dim):
    """(N, phi, seed) of a system's runs and of its further sizes: the scan reads them all."""
    return runs(dim) + size_runs(dim)


rule figure_contact_scan:
    input:
        scans=lambda w: [RUN.format(scene=w.scene, dim=w.dim, N=N, phi=p, seed=seed) + "/contact_scan.csv"
                         for N, p, seed in _scan_runs(w.dim)],
    output:
        png=fig_report("contact_scan"),
        csv=FIG + "contact_scan_{dim}.csv",
    log:
        FIG_LOG + "contact_scan_{dim}.log",
    params:
        groups=lambda w: [(int(N), float(p)) for N, p, _ in _scan_runs(w.dim)],
        curve_phi=lambda w: CLAIMS["z_curve_phi"] if w.dim == "3d" else max(SYSTEMS["2d"]["phi"]),
    script:
        "../scripts/figure_contact_scan.py"


def _calibration_runs(w):
    """The calibration's runs: 3D, the system's own N, at claims.z_curve_phi."""
    s = SYSTEMS["3d"]
    phi = min(s["phi"], key=lambda p: abs(p - CLAIMS["z_curve_phi"]))
    return [(N, p, seed) for N, p, seed in runs("3d") if p == fmt_phi(phi)]


rule figure_contact_calibration:
    input:
        scans=lambda w: [RUN.format(scene=w.scene, dim="3d", N=N, phi=p, seed=seed) + "/contact_scan.csv"
                         for N, p, seed in _calibration_runs(w)],
    output:
        md=report("results/{scene}/figures/contact_calibration.md", caption="../report/contact_calibration.rst",
                  category="Claims"),
        csv="results/{scene}/figures/contact_calibration.csv",
    log:
        "results/{scene}/logs/figure_contact_calibration.log",
    wildcard_constraints:
        scene=r"[A-Za-z0-9_-]+",
    params:
        seeds=lambda w: [seed for _, _, seed in _calibration_runs(w)],
        N=lambda w: SYSTEMS["3d"]["N"],
        phi=lambda w: float(_calibration_runs(w)[0][1]),
    script:
        "../scripts/figure_contact_calibration.py"


def _scales_inputs(w):
    """The DEM networks (of the AQS run the scene shares: a contacts variant does not
    rerun DEM) and each forces run's network and mu = inf force file."""
    dem = []
    if "dem" in config["figures"]:
        aqs_scene = upstream(w.scene, "aqs")
        dem = [(int(d[0]), N, float(p), seed, RUN.format(scene=aqs_scene, dim=d, N=N, phi=p, seed=seed)
                + "/dem/network.h5") for d in SYSTEMS for N, p, seed in runs(d, "dem")]
    forces = []
    for d in SYSTEMS:
        if "inf" not in scene_mus(d):
            continue
        for N, p, seed in runs(d, "forces"):
            run = RUN.format(scene=w.scene, dim=d, N=N, phi=p, seed=seed)
            forces.append((int(d[0]), N, float(p), seed, run + "/network.h5", run + "/forces_muinf.h5"))
    return dem, forces


rule figure_contact_scales:
    input:
        dem=lambda w: [x[-1] for x in _scales_inputs(w)[0]],
        networks=lambda w: [x[4] for x in _scales_inputs(w)[1]],
        forces=lambda w: [x[5] for x in _scales_inputs(w)[1]],
    output:
        md="results/{scene}/figures/contact_scales.md",
        csv="results/{scene}/figures/contact_scales.csv",
    log:
        "results/{scene}/logs/figure_contact_scales.log",
    params:
        dem=lambda w: _scales_inputs(w)[0],
        forces=lambda w: _scales_inputs(w)[1],
        band=lambda w: (1e-5, float(stage_settings(w.scene, "contacts").get("gap") or 0.0)),
    script:
        "../scripts/figure_contact_scales.py"
