# Tiny accuracy sweep for the test suite: one entry or two per stage, N = 64.
scene: test_accuracy
description: Tiny end-to-end check of the accuracy figure (N=64 3D, N=32 and 64 2D).
figures: [accuracy]
systems:
  3d:
    N: 64
    phi: [0.62]
    seeds: [1]
  2d:
    N: 64
    phi: [0.82]
    seeds: [1, 2]
aqs:
  dgamma: 0.05
  gamma_max: 0.6
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 100000
  allow_unconverged: true
contacts:
  overlap_min: 0.0
forces:
  mu: [.inf, 1.0]
  solutions: 1
  every: 3
  bisect_jamming: false
rigidity:
  every: 3
ensemble:
  strain_min: 0.3
  every: 2
  solutions: 4
  null_space_dims: []
accuracy:
  strain_min: 0.3
  aqs:
    - {dgamma: 0.1}
    - {maxiter: 2}            # a setting that fails: drawn as failed, not dropped
  contacts:
    - {overlap_min: 1.0e-9}
  forces:
    - {method: cone, tol: 1.0e-6}
  solutions: [2, 4]
  sizes: [32, 64]
lammps:
  mpi_ranks: 1
