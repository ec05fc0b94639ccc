# 2D only: the AQS disc packings and their Z / stress figure; runs no 3D job.
scene: aqs2d
description: 2D 50:50 discs (d ratio 1.4), N=1000, Z and stress vs strain.
figures: [z_stress]
systems:
  2d:
    N: 1000
    phi: [0.79, 0.80, 0.81, 0.82, 0.83, 0.835]
    seeds: [1, 2]
aqs:
  dgamma: 0.002
  gamma_max: 1.0
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
contacts:
  overlap_min: 0.0
rigidity:
  every: 2
lammps:
  mpi_ranks: 1
