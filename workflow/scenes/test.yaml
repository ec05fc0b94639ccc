# Tiny scene for the test suite: both dimensions, a few strain steps past a tilt flip.
scene: test
description: Tiny end-to-end check (N=64 3D, N=64 2D, 2 seeds, 12 strain steps).
figures: [z_stress, force_strain, phase_diagram, force_distributions, marginal_stability, ensemble,
          anisotropy, stress_correlation, methods, percolation, overlay, dem, dem_shear,
          backbone, force_network]
systems:
  3d:
    N: 64
    phi: [0.62]
    seeds: [1, 2]
  2d:
    N: 64
    phi: [0.82]
    seeds: [1]
aqs:
  dgamma: 0.05
  gamma_max: 0.6
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 100000
contacts:
  overlap_min: 0.0
forces:
  mu: [.inf, 1.0]
  solutions: 2
  every: 4
backbone:
  mu: [.inf, 1.0]
  every: 4
rigidity:
  every: 2
ensemble:
  strain_min: 0.3
  every: 3
  solutions: 3
methods:
  strain_min: 0.5
  every: 12
distributions:
  windows: 2
dem:
  mu: 1.0
  relax: 4000
  gamma_dem: 0.005
dem_shear:
  gamma_max: 0.04
  dgamma_out: 0.01
lammps:
  mpi_ranks: 1
