# LAMMPS dumps -> contact-network file -> per-frame observables.


rule import_network:
    input:
        atoms=lambda w: variant_run(w, "aqs") + "/aqs/atoms.dump",
        contacts=lambda w: variant_run(w, "aqs") + "/aqs/contacts.dump",
        steps=lambda w: variant_run(w, "aqs") + "/aqs/steps.txt",
    output:
        RUN + "/network.h5",
    log:
        RUN + "/logs/import.log",
    benchmark:
        RUN + "/benchmarks/import.tsv"
    params:
        overlap_min=lambda w: stage_settings(w.scene, "contacts").get("overlap_min", 0.0),
        meta=lambda w: (lambda a: f"--meta phi={w.phi} --meta seed={w.seed} --meta protocol=aqs "
                        f"--meta dgamma={a['dgamma']} --meta min_style={a['min_style']} "
                        f"--meta ftol={a['ftol']} --meta epp_tol={a['epp_tol']}")(
                            stage_settings(w.scene, "aqs")),
    shell:
        "python -m analysis import-lammps {input.atoms} {input.contacts} --steps {input.steps}"
        " --dim {wildcards.dim[0]} --overlap-min {params.overlap_min} {params.meta}"
        " -o {output} > {log} 2>&1"


rule strain_series:
    input:
        RUN + "/network.h5",
    output:
        RUN + "/series.csv",
    log:
        RUN + "/logs/series.log",
    benchmark:
        RUN + "/benchmarks/series.tsv"
    shell:
        "python -m analysis series {input} -o {output} > {log} 2>&1"
