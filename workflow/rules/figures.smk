# Figures: each one only plots what analysis computed.


rule figure_z_stress:
    input:
        series=lambda w: run_files(w.dim, "series.csv", w.scene),
    output:
        png="results/{scene}/figures/z_stress_{dim}.png",
        csv="results/{scene}/figures/z_stress_{dim}.csv",
    log:
        "results/{scene}/logs/figure_z_stress_{dim}.log",
    benchmark:
        "results/{scene}/benchmarks/figure_z_stress_{dim}.tsv"
    params:
        phis=lambda w: [p for _, p, _ in runs(w.dim)],
    script:
        "../scripts/figure_z_stress.py"


rule figure_force_strain:
    input:
        series=lambda w: run_files(w.dim, "series.csv", w.scene),
        forces=lambda w: [f for mu in scene_mus() for f in run_files(w.dim, f"forces_mu{mu}.h5", w.scene)],
    output:
        png="results/{scene}/figures/force_strain_{dim}.png",
        csv="results/{scene}/figures/force_strain_{dim}.csv",
    log:
        "results/{scene}/logs/figure_force_strain_{dim}.log",
    params:
        phis=lambda w: [p for _, p, _ in runs(w.dim)],
        mus=lambda w: scene_mus(),
    script:
        "../scripts/figure_force_strain.py"
