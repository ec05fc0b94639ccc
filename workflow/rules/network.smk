# LAMMPS dumps -> contact-network file -> per-frame observables.


rule import_network:
    input:
        atoms=RUN + "/aqs/atoms.dump",
        contacts=RUN + "/aqs/contacts.dump",
        steps=RUN + "/aqs/steps.txt",
    output:
        RUN + "/network.h5",
    log:
        RUN + "/logs/import.log",
    benchmark:
        RUN + "/benchmarks/import.tsv"
    params:
        overlap_min=CONTACTS.get("overlap_min", 0.0),
        meta=lambda w: (f"--meta phi={w.phi} --meta seed={w.seed} --meta protocol=aqs "
                        f"--meta dgamma={AQS['dgamma']} --meta min_style={AQS['min_style']} "
                        f"--meta ftol={AQS['ftol']} --meta epp_tol={AQS['epp_tol']}"),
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
