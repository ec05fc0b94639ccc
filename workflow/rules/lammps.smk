# LAMMPS jobs: random initial configuration, then AQS shear.  Each template is an
# input of its rule, so editing it reruns exactly the jobs that used it.


def _aqs_vars(wildcards):
    a = stage_settings(wildcards.scene, "aqs", wildcards.dim)
    return (f"-var dim {wildcards.dim[0]} -var min_style {a['min_style']} "
            f"-var ftol {a['ftol']} -var epp_tol {a['epp_tol']} -var maxiter {a['maxiter']} "
            f"-var allow_unconverged {int(bool(a.get('allow_unconverged', False)))}")


INIT_TEMPLATES = {"quench": "lammps_inputs/init.lmp", "fluid": "lammps_inputs/init_fluid.lmp"}
_INIT_KEYS = "|".join(k for k, stage in VARIANT_KEYS.items() if stage == "init")


def _fluid_vars(wildcards):
    s = stage_settings(wildcards.scene, "init", wildcards.dim)
    return (f"-var insertion {s.get('insertion', 'rsa')} "
            f"-var phi_start {s['phi_start'][wildcards.dim]} -var temperature {s['temperature']} "
            f"-var damping {s['damping']} -var timestep {s['timestep']} "
            f"-var compress_steps {s['compress_steps']} -var hold_steps {s['hold_steps']}")


def _per_seed(wildcards):
    s = stage_settings(wildcards.scene, "init", wildcards.dim)
    return s["protocol"] == "fluid" and s["compression"] == "per_seed"


def _snapshot(wildcards):
    """init.compression: per_seed: the compressed fluid this run's initial state is held
    from (the seed's compression through the system's densities); [] otherwise."""
    if not _per_seed(wildcards):
        return []
    if wildcards.phi not in compression_densities(wildcards.dim):
        raise ValueError(f"run ({_wildcard_text(wildcards)}): phi = {wildcards.phi} is not among the "
                         f"{wildcards.dim} system's densities {compression_densities(wildcards.dim)}, "
                         f"which init.compression: per_seed compresses through; add it to "
                         f"systems.{wildcards.dim}.phi or use compression: per_density")
    return COMPRESSION.format(scene=upstream(wildcards.scene, "init"), dim=wildcards.dim, N=wildcards.N,
                              seed=wildcards.seed)


def _init_vars(wildcards):
    s = stage_settings(wildcards.scene, "init", wildcards.dim)
    if s["protocol"] == "quench":
        return ""
    if _per_seed(wildcards):
        return (f"{_fluid_vars(wildcards)} -var mode hold "
                f"-var from_snapshot {_snapshot(wildcards)}/phi{wildcards.phi}.data")
    return _fluid_vars(wildcards)


# One compression per seed and size (init.compression: per_seed): through the system's
# densities, each written as the fluid passes it; lammps_init holds and minimises each.
rule lammps_compress:
    wildcard_constraints:
        scene=rf"[A-Za-z0-9_-]+(@({_INIT_KEYS})=[^/@,]+(,({_INIT_KEYS})=[^/@,]+)*)?",
    input:
        template="lammps_inputs/init_fluid.lmp",
        minimize="lammps_inputs/minimize.lmp",
    output:
        directory(COMPRESSION),
    log:
        COMPRESSION_FILES + "/logs/seed{seed}.log",
    benchmark:
        COMPRESSION_FILES + "/benchmarks/seed{seed}.tsv"
    params:
        vars=_aqs_vars,
        fluid_vars=_fluid_vars,
        densities=lambda w: " ".join(compression_densities(w.dim)),
        densest=lambda w: compression_densities(w.dim)[-1],
        launch=lammps_launch,
        outputs=lambda w: " ".join(f"phi{p}.data" for p in compression_densities(w.dim)),
    threads: lammps_ranks
    resources:
        **lammps_job("lammps_compress"),
    shell:
        "mkdir -p {output} && python workflow/scripts/run_lammps.py --log {log} --outdir {output}"
        " --outputs {params.outputs} --launch '{params.launch}' --"
        " -in {input.template} -var minimize {input.minimize} {params.vars} {params.fluid_vars}"
        " -var mode series -var snapshots {params.densities}"
        " -var N {wildcards.N} -var phi {params.densest} -var seed {wildcards.seed}"


rule lammps_init:
    wildcard_constraints:
        # only init keys: other variants share the initial configurations of their scene
        scene=rf"[A-Za-z0-9_-]+(@({_INIT_KEYS})=[^/@,]+(,({_INIT_KEYS})=[^/@,]+)*)?",
    input:
        template=lambda w: INIT_TEMPLATES[stage_settings(w.scene, "init", w.dim)["protocol"]],
        minimize="lammps_inputs/minimize.lmp",
        snapshot=_snapshot,
    output:
        data=RUN + "/init.data",
    log:
        RUN + "/logs/init.log",
    benchmark:
        RUN + "/benchmarks/init.tsv"
    params:
        vars=_aqs_vars,
        init_vars=_init_vars,
        launch=lammps_launch,
    threads: lammps_ranks
    resources:
        **lammps_job("lammps_init"),
    shell:
        "python workflow/scripts/run_lammps.py --log {log} --outdir $(dirname {output.data})"
        " --outputs init.data --launch '{params.launch}' --"
        " -in {input.template} -var minimize {input.minimize} {params.vars} {params.init_vars}"
        " -var N {wildcards.N} -var phi {wildcards.phi} -var seed {wildcards.seed}"


rule lammps_aqs:
    input:
        template="lammps_inputs/aqs.lmp",
        minimize="lammps_inputs/minimize.lmp",
        data=lambda w: variant_run(w, "init") + "/init.data",
    output:
        # storage.keep_aqs_dumps: false: deleted once the network import (and DEM) read them
        atoms=RUN + "/aqs/atoms.dump" if STORAGE["keep_aqs_dumps"] else temp(RUN + "/aqs/atoms.dump"),
        contacts=RUN + "/aqs/contacts.dump" if STORAGE["keep_aqs_dumps"] else temp(RUN + "/aqs/contacts.dump"),
        steps=RUN + "/aqs/steps.txt",
    log:
        RUN + "/logs/aqs.log",
    benchmark:
        RUN + "/benchmarks/aqs.tsv"
    params:
        vars=_aqs_vars,
        launch=lammps_launch,
        dgamma=lambda w: stage_settings(w.scene, "aqs", w.dim)["dgamma"],
        gamma_max=lambda w: stage_settings(w.scene, "aqs", w.dim)["gamma_max"],
    threads: lammps_ranks
    resources:
        **lammps_job("lammps_aqs"),
    shell:
        "python workflow/scripts/run_lammps.py --log {log} --outdir $(dirname {output.atoms})"
        " --outputs atoms.dump contacts.dump steps.txt --launch '{params.launch}' --"
        " -in {input.template} -var minimize {input.minimize} {params.vars}"
        " -var data {input.data} -var dgamma {params.dgamma} -var gamma_max {params.gamma_max}"
