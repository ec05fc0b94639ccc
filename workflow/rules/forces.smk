# Force balance (BCM) on each run's contact network, one file per friction coefficient.


rule forces:
    input:
        RUN + "/network.h5",
    output:
        RUN + "/forces_mu{mu}.h5",
    log:
        RUN + "/logs/forces_mu{mu}.log",
    benchmark:
        RUN + "/benchmarks/forces_mu{mu}.tsv"
    params:
        method=lambda w: FORCES.get("method", "dual"),
        coulomb=lambda w: FORCES.get("coulomb", "exact"),
        solutions=lambda w: FORCES.get("solutions", 1),
        every=lambda w: FORCES.get("every", 1),
    shell:
        "python -m analysis forces {input} -o {output} --mu {wildcards.mu}"
        " --method {params.method} --coulomb {params.coulomb} --solutions {params.solutions}"
        " --seed {wildcards.seed} --frames every:{params.every} > {log} 2>&1"
