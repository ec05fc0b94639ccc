# Steady-state force ensembles and the paper's two methods, per run (inputs of the
# ensemble, force-distribution, stress-correlation and methods figures).


rule forces_ensemble:
    input:
        RUN + "/network.h5",
    output:
        RUN + "/ensemble.h5",
    log:
        RUN + "/logs/ensemble.log",
    benchmark:
        RUN + "/benchmarks/ensemble.tsv"
    params:
        solutions=lambda w: ENSEMBLE["solutions"],
        every=lambda w: ENSEMBLE["every"],
        strain_min=lambda w: ENSEMBLE["strain_min"],
        null_space=lambda w: "--null-space-dim" if w.dim in ENSEMBLE["null_space_dims"] else "",
    resources:
        **job_resources("forces_ensemble"),
    shell:
        "python -m analysis forces {input} -o {output} --mu inf --solutions {params.solutions}"
        " --seed {wildcards.seed} --frames every:{params.every} --strain-min {params.strain_min}"
        " {params.null_space} > {log} 2>&1"


rule forces_method:
    input:
        RUN + "/network.h5",
    output:
        RUN + "/methods/forces_{method}.h5",
    log:
        RUN + "/logs/forces_{method}.log",
    benchmark:
        RUN + "/benchmarks/forces_{method}.tsv"
    wildcard_constraints:
        method="nullspace|direct",
    params:
        every=lambda w: METHODS["every"],
        strain_min=lambda w: METHODS["strain_min"],
    resources:
        **job_resources("forces_method"),
    shell:
        "python -m analysis forces {input} -o {output} --mu inf --method {wildcards.method}"
        " --seed {wildcards.seed} --frames every:{params.every} --strain-min {params.strain_min}"
        " > {log} 2>&1"
