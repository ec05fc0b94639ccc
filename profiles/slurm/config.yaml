# Run the same workflow on a SLURM cluster (snakemake-executor-plugin-slurm):
#   snakemake --workflow-profile slurm --configfile workflow/scenes/paper.yaml
# (Snakemake finds profiles/slurm beside the Snakefile; it then ignores profiles/default.)
# Set your account, partition and one node's size here (not in the rules; what to change:
# docs/running.md#on-a-slurm-cluster).  The `paper` scene runs LAMMPS through
# `srun --mpi=pmi2 -n <ranks>` (lammps.launcher), one rank per 20 000 particles up to 16
# (lammps.atoms_per_rank); each LAMMPS job asks SLURM for that many tasks.
executor: slurm
jobs: 200
latency-wait: 60
rerun-incomplete: true
# Each per-run job asks for its own runtime and memory (workflow/costs.py: the measured
# cost model, table workflow/costs.yaml, scaled with the job's N, density and work: 3x
# the slowest measured seed's CPU time, 1.5x its peak memory). A job killed for its time is retried
# with twice the time (retries; capped at the node's runtime below). The defaults below are for the rest (figures,
# percolation, the DEM imports) and for a stage the table has not measured.
retries: 2
default-resources:
  slurm_account: "CHANGE_ME"
  slurm_partition: "CHANGE_ME"
  runtime: 60        # minutes
  mem_mb: 2000
  cpus_per_task: 1   # a LAMMPS job asks for `tasks` (its MPI ranks) of one CPU each
# One node of your partition: CPUs, memory (MB) and the partition's time limit (minutes;
# `sinfo -o "%c %m %l"`). The workflow refuses, before the first submission, any job or
# group that asks for more (rule, wildcards, number). Snakemake fits a group's jobs side
# by side within these and runs the rest in series; `local` scopes keep them per
# submission (not a total over all running jobs).
resources:
  cpus_per_task: 32
  mem_mb: 128000
  runtime: 2880
set-resource-scopes:
  cpus_per_task: local
  mem_mb: local
  runtime: local
# Fewer, larger submissions (groups matter only to a cluster executor; a local run
# ignores them): each run's initial state and AQS in one (both LAMMPS, the same ranks, in
# series); the chain of short analysis jobs of 5 runs in one (network import, series,
# force balance, ensembles, the paper's methods, rigidity, backbone); the DEM runs' imports and
# forces 20 runs at a time, their shear series 100 at a time.  Paper scene: 13 653 jobs
# in 3 231 submissions (docs/running.md).
groups:
  - lammps_init=aqs
  - lammps_aqs=aqs
  - import_network=run
  - import_network_transient=run
  - strain_series=run
  - forces=run
  - forces_ensemble=run
  - forces_method=run
  - rigidity=run
  - backbone=run
  - import_dem=dem
  - forces_dem=dem
  - dem_shear_series=dem_shear
group-components:
  - run=5
  - dem=20
  - dem_shear=100
