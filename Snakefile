# shearjam workflow: scenes -> LAMMPS AQS -> contact networks -> observables -> figures
#
#   snakemake --cores 2                                        # the default scene
#   snakemake --cores 2 --configfile workflow/scenes/NAME.yaml # another scene
#   snakemake --cores 2 results/default/3d/N256/phi0.600/seed1/network.h5   # one point
#
#   snakemake --report report.html                            # figures + captions, one file
#
# The physics is in the `analysis` package; rules only call it.

report: "workflow/report/workflow.rst"

include: "workflow/rules/common.smk"
include: "workflow/rules/lammps.smk"
include: "workflow/rules/network.smk"
include: "workflow/rules/forces.smk"
include: "workflow/rules/rigidity.smk"
include: "workflow/rules/backbone.smk"
include: "workflow/rules/dem.smk"
include: "workflow/rules/observables.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/accuracy.smk"
include: "workflow/rules/protocol.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/contacts.smk"


rule all:
    input:
        scene_targets(),
    default_target: True


onstart:
    check_submissions_fit()       # no submission larger than one node (a cluster profile's resources)
