# Frictional DEM validation: granular Hertz-Mindlin on the last AQS frame of each run,
# then force balance started from the DEM forces and the comparison (SI Fig. S2).
# Only scenes whose figures include "dem" create these jobs.


rule lammps_dem:
    input:
        template="lammps_inputs/dem.lmp",
        contacts_model="lammps_inputs/dem_contacts.lmp",
        row="lammps_inputs/dem_row.lmp",
        # a run variant's DEM starts from the AQS run it shares (a contacts or forces
        # variant reads its scene's AQS run)
        data=lambda w: variant_run(w, "init") + "/init.data",
        atoms=lambda w: variant_run(w, "aqs") + "/aqs/atoms.dump",
        steps=lambda w: variant_run(w, "aqs") + "/aqs/steps.txt",
    output:
        atoms=RUN + "/dem/atoms.dump",
        contacts=RUN + "/dem/contacts.dump",
        steps=RUN + "/dem/steps.txt",
    log:
        RUN + "/logs/dem.log",
    benchmark:
        RUN + "/benchmarks/dem.tsv"
    params:
        dem=lambda w: " ".join(f"-var {k} {v}" for k, v in DEM.items()),
        launch=lammps_launch,
    threads: lammps_ranks
    resources:
        **lammps_job("lammps_dem"),
    shell:
        "python workflow/scripts/run_lammps.py --log {log} --outdir $(dirname {output.atoms})"
        " --outputs atoms.dump contacts.dump steps.txt --launch '{params.launch}' --"
        " -in {input.template} -var dim {wildcards.dim[0]} -var data {input.data}"
        " -var contacts_model {input.contacts_model} -var row {input.row}"
        # the last AQS frame: its timestep and strain from the steps table's last row
        " -var dump {input.atoms} -var frame $(tail -n 1 {input.steps} | awk '{{print $2}}')"
        " -var strain0 $(tail -n 1 {input.steps} | awk '{{print $3}}')"
        " {params.dem}"


rule import_dem:
    input:
        atoms=RUN + "/dem/atoms.dump",
        contacts=RUN + "/dem/contacts.dump",
        steps=RUN + "/dem/steps.txt",
    output:
        RUN + "/dem/network.h5",
    log:
        RUN + "/logs/import_dem.log",
    shell:
        "python -m analysis import-lammps {input.atoms} {input.contacts} --steps {input.steps}"
        " --dim {wildcards.dim[0]} --meta protocol=dem --meta mu={DEM[mu]} -o {output} > {log} 2>&1"


rule forces_dem:
    input:
        RUN + "/dem/network.h5",
    output:
        RUN + "/dem/forces.h5",
    log:
        RUN + "/logs/forces_dem.log",
    shell:
        "python -m analysis forces {input} -o {output} --mu {DEM[mu]} --guess network"
        " --frames last > {log} 2>&1"


# The DEM chain depends on no contacts or forces key: a variant of those reads the DEM
# runs of the AQS run it shares (upstream(scene, "aqs")) instead of running them again.
rule figure_dem:
    input:
        networks=lambda w: run_files(w.dim, "dem/network.h5", upstream(w.scene, "aqs"), "dem"),
        forces=lambda w: run_files(w.dim, "dem/forces.h5", upstream(w.scene, "aqs"), "dem"),
    output:
        png=fig_report("dem"),
        csv="results/{scene}/figures/dem_{dim}.csv",
    log:
        "results/{scene}/logs/figure_dem_{dim}.log",
    params:
        labels=lambda w: [f"phi {p} seed {s}" for _, p, s in runs(w.dim, "dem")],
    script:
        "../scripts/figure_dem.py"


# The DEM shear protocol from each run's initial configuration (Z and <f_c> vs strain).
rule lammps_dem_shear:
    input:
        template="lammps_inputs/dem_shear.lmp",
        contacts_model="lammps_inputs/dem_contacts.lmp",
        row="lammps_inputs/dem_row.lmp",
        data=RUN + "/init.data",
    output:
        atoms=RUN + "/dem_shear/atoms.dump",
        contacts=RUN + "/dem_shear/contacts.dump",
        steps=RUN + "/dem_shear/steps.txt",
    log:
        RUN + "/logs/dem_shear.log",
    benchmark:
        RUN + "/benchmarks/dem_shear.tsv"
    params:
        dem=lambda w: " ".join(f"-var {k} {v}" for k, v in DEM.items()      # the contact model
                               if k not in ("relax", "gamma_dem") and k not in DEM_SHEAR),
        shear=lambda w: " ".join(f"-var {k} {v}" for k, v in DEM_SHEAR.items()),
        launch=lammps_launch,
    threads: lammps_ranks
    resources:
        **lammps_job("lammps_dem_shear"),
    shell:
        "python workflow/scripts/run_lammps.py --log {log} --outdir $(dirname {output.atoms})"
        " --outputs atoms.dump contacts.dump steps.txt --launch '{params.launch}' --"
        " -in {input.template} -var dim {wildcards.dim[0]} -var data {input.data}"
        " -var contacts_model {input.contacts_model} -var row {input.row}"
        " {params.dem} {params.shear}"


rule dem_shear_series:
    input:
        atoms=RUN + "/dem_shear/atoms.dump",
        contacts=RUN + "/dem_shear/contacts.dump",
        steps=RUN + "/dem_shear/steps.txt",
    output:
        network=RUN + "/dem_shear/network.h5",
        series=RUN + "/dem_shear/series.csv",
    log:
        RUN + "/logs/dem_shear_series.log",
    shell:
        "(python -m analysis import-lammps {input.atoms} {input.contacts} --steps {input.steps}"
        " --dim {wildcards.dim[0]} --meta protocol=dem_shear --meta mu={DEM[mu]} -o {output.network}"
        " && python -m analysis series {output.network} -o {output.series}) > {log} 2>&1"


rule figure_dem_shear:
    input:
        series=lambda w: run_files(w.dim, "dem_shear/series.csv", w.scene, "dem_shear"),
    output:
        png=fig_report("dem_shear"),
        csv="results/{scene}/figures/dem_shear_{dim}.csv",
    log:
        "results/{scene}/logs/figure_dem_shear_{dim}.log",
    params:
        phis=lambda w: phis_of(w, "dem_shear"),
        erate=DEM_SHEAR_RATE,
    script:
        "../scripts/figure_dem_shear.py"
