# LAMMPS dumps -> contact-network file -> per-frame observables.


def _contact_rule(c):
    """import-lammps flags of a scene's contacts section: the gap rule when it has a gap."""
    if c.get("gap") is not None:
        return f"--gap {c['gap']}"
    return f"--overlap-min {c.get('overlap_min', 0.0)}"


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
        rule=lambda w: _contact_rule(stage_settings(w.scene, "contacts")),
        meta=lambda w: (lambda a, i: f"--meta phi={w.phi} --meta seed={w.seed} --meta protocol=aqs "
                        f"--meta init_protocol={i['protocol']} "
                        f"--meta dgamma={a['dgamma']} --meta min_style={a['min_style']} "
                        f"--meta ftol={a['ftol']} --meta epp_tol={a['epp_tol']}")(
                            stage_settings(w.scene, "aqs", w.dim), stage_settings(w.scene, "init", w.dim)),
    resources:
        **job_resources("import_network"),
    shell:
        "python -m analysis import-lammps {input.atoms} {input.contacts} --steps {input.steps}"
        " --dim {wildcards.dim[0]} {params.rule} {params.meta}"
        " -o {output} > {log} 2>&1"


# The same import for a size with keep_networks: false: its network file is temporary,
# deleted once the series, the pebble game and any force balance have read it.
use rule import_network as import_network_transient with:
    output:
        temp(RUN + "/network.h5"),
    wildcard_constraints:
        N=TRANSIENT_NETWORK_N,


ruleorder: import_network_transient > import_network


rule strain_series:
    input:
        RUN + "/network.h5",
    output:
        RUN + "/series.csv",
    log:
        RUN + "/logs/series.log",
    benchmark:
        RUN + "/benchmarks/series.tsv"
    resources:
        **job_resources("strain_series"),
    shell:
        "python -m analysis series {input} -o {output} > {log} 2>&1"
