# The load-bearing backbone per run and friction coefficient (2D and 3D): the contacts
# that carry f_n > 0 in some admissible balanced solution, and whether they percolate.


rule backbone:
    input:
        lambda w: variant_run(w, "contacts") + "/network.h5",
    output:
        RUN + "/backbone_mu{mu}.h5",
    log:
        RUN + "/logs/backbone_mu{mu}.log",
    benchmark:
        RUN + "/benchmarks/backbone_mu{mu}.tsv"
    params:
        every=lambda w: BACKBONE["every"],
        coulomb=lambda w: BACKBONE["coulomb"],
    resources:
        **job_resources("backbone"),
    shell:
        "python -m analysis backbone {input} -o {output} --mu {wildcards.mu} --coulomb {params.coulomb}"
        " --frames every:{params.every} > {log} 2>&1"
