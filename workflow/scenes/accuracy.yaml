# What accuracy costs in time (docs/performance.md, "What accuracy costs"): every knob of the pipeline
# swept around the scene's own settings, each point measured by the workflow.
#   snakemake --cores 2 --configfile workflow/scenes/accuracy.yaml
# Each sweep entry is a run variant: results/accuracy@KEY=VALUE,.../<dim>/N/phi/seed/...
# (it shares the scene's initial configurations and reuses every stage it does not change).
scene: accuracy
description: Cost against accuracy of the AQS step and tolerance, the contact threshold, the force-balance method and tolerance, the ensemble size, and the system size.
figures: [accuracy]
systems:
  3d:
    N: 256
    phi: [0.60, 0.62]
    seeds: [1, 2]
  2d:
    N: 1000
    phi: [0.835]
    seeds: [1, 2, 3, 4]
aqs:
  dgamma: 0.002
  gamma_max: 0.5
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
  allow_unconverged: true     # a sweep point whose minimiser fails is drawn as failed
contacts:
  overlap_min: 0.0
forces:
  mu: [.inf, 1.0]
  method: dual
  solutions: 1
  every: 25
  bisect_jamming: false     # the study compares settings on the grid above
rigidity:
  every: 5
ensemble:
  strain_min: 0.25
  every: 50
  solutions: 32
  null_space_dims: []
accuracy:
  strain_min: 0.25            # steady state for Z
  aqs:                        # 3D runs: strain step, force tolerance (energy rule off), iteration cap
    - {dgamma: 0.01}
    - {dgamma: 0.005}
    - {dgamma: 0.001}
    - {ftol: 1.0e-10, epp_tol: 0}
    - {ftol: 1.0e-12, epp_tol: 0}
    - {ftol: 1.0e-14, epp_tol: 0}
    - {maxiter: 60}
  contacts:                   # 3D runs: overlap threshold of the contact definition
    - {overlap_min: 1.0e-11}  # (steady-state overlaps are ~1e-8 of r_i + r_j: the energy
    - {overlap_min: 1.0e-10}  #  rule stops at E/N < 1e-16)
    - {overlap_min: 1.0e-9}
    - {overlap_min: 1.0e-8}
  forces:                     # 3D runs, mu = inf and 1: method and solver tolerance
    - {method: cone, tol: 1.0e-6}
    - {method: cone, tol: 1.0e-10}
    - {method: direct}
    - {method: nullspace}
  solutions: [2, 4, 8, 16, 32]   # ensemble size S (the ensemble's first S solutions)
  sizes: [250, 500, 1000, 2000]  # 2D N: job times, pebble-game timers, percolation thresholds
lammps:
  mpi_ranks: 1
