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
