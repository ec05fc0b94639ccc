# Force balance (BCM) on each run's contact network, one file per friction coefficient.


rule forces:
    input:
        lambda w: variant_run(w, "contacts") + "/network.h5",
    output:
        RUN + "/forces_mu{mu}.h5",
    log:
        RUN + "/logs/forces_mu{mu}.log",
    benchmark:
        RUN + "/benchmarks/forces_mu{mu}.tsv"
    params:
        method=lambda w: stage_settings(w.scene, "forces", w.dim)["method"],
        coulomb=lambda w: stage_settings(w.scene, "forces", w.dim)["coulomb"],
        tol=lambda w: stage_settings(w.scene, "forces", w.dim)["tol"],
        solutions=lambda w: stage_settings(w.scene, "forces", w.dim)["solutions"],
        every=lambda w: stage_settings(w.scene, "forces", w.dim)["every"],
    resources:
        **job_resources("forces"),
    shell:
        "python -m analysis forces {input} -o {output} --mu {wildcards.mu}"
        " --method {params.method} --coulomb {params.coulomb} --tol {params.tol}"
        " --solutions {params.solutions} --seed {wildcards.seed} --frames every:{params.every}"
        " > {log} 2>&1"


rule jamming:
    input:
        network=lambda w: variant_run(w, "contacts") + "/network.h5",
        forces=RUN + "/forces_mu{mu}.h5",
    output:
        RUN + "/jamming_mu{mu}.h5",
    log:
        RUN + "/logs/jamming_mu{mu}.log",
    benchmark:
        RUN + "/benchmarks/jamming_mu{mu}.tsv"
    resources:
        **job_resources("jamming"),
    params:     # force files written before they recorded their tolerance
        tol=lambda w: stage_settings(w.scene, "forces", w.dim)["tol"],
    shell:
        "python -m analysis jamming {input.network} --forces {input.forces} --tol {params.tol} -o {output}"
        " > {log} 2>&1"
