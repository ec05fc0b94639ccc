# Default scene: every figure built so far, at reduced size (minutes on 2 cores).
scene: default
description: Z and shear stress vs strain in 3D (N=256) and 2D (N=1000), AQS.
figures: [z_stress, force_strain]
systems:
  3d:
    N: 256
    phi: [0.56, 0.58, 0.60, 0.62, 0.63]
    seeds: [1, 2]
  2d:
    N: 1000
    phi: [0.79, 0.80, 0.82, 0.835]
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
forces:            # force balance (BCM) on every 25th strain step, mu = inf and 1
  mu: [.inf, 1.0]
  method: dual
  solutions: 1
  every: 25
rigidity:          # 2D: pebble game on every 5th strain step, percolation over seeds
  every: 5
lammps:
  mpi_ranks: 1
