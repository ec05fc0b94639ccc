# Run the same workflow on a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --workflow-profile slurm --configfile workflow/scenes/paper.yaml
# (Snakemake finds profiles/slurm beside the Snakefile; it then ignores profiles/default.)
# Set your account and partition here (not in the rules).  The `paper` scene runs
# LAMMPS with 4 MPI ranks per job through `srun -n 4` (lammps.launcher in the scene).
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
default-resources:
  slurm_account: "CHANGE_ME"
  slurm_partition: "CHANGE_ME"
  runtime: 60        # minutes
  mem_mb: 2000
  cpus_per_task: 1
set-resources:
  lammps_aqs:
    runtime: 720
    mem_mb: 4000
