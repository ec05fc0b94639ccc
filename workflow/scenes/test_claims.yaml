# Tiny claims scene for the test suite: the claims table end to end (every claim family a
# row, verdicts computed), at sizes where most verdicts are "not decidable".
scene: test_claims
description: Tiny claims-table check (3D N=64 and a further size N=32, 2D N=64 and N=32 (percolation only), 3 seeds, 13 strain steps).
figures: [ensemble, force_distributions, stress_correlation, marginal_stability, percolation, finite_size, dem, dem_shear,
          claims, contact_scan, contact_calibration, contact_scales]
systems:
  3d:
    N: 64
    phi: [0.61, 0.63]
    seeds: 3
    sizes:
      - {N: 32, seeds: 2}
  2d:
    N: 64
    phi: [0.80, 0.84]
    seeds: 3
    sizes:
      - {N: 32, seeds: 2, forces: 0, keep_networks: false}   # percolation only, as the paper's larger 2D sizes
    aqs: {dgamma: 0.04, gamma_max: 0.4}
aqs:
  dgamma: 0.05
  gamma_max: 0.6
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 100000
contacts:
  overlap_min: 0.0
z_headline: z_all
forces:
  mu: [.inf, 1.0]
  solutions: 1
  every: 2
  seeds: {2d: 2}
rigidity:
  every: 1
ensemble:
  strain_min: 0.3
  every: 6
  solutions: 3
  seeds: 2
distributions:
  windows: 2
dem:
  mu: 1.0
  relax: 4000
  gamma_dem: 0.005
  seeds: 1
dem_shear:
  gamma_max: 0.04
  dgamma_out: 0.01
  seeds: 2
claims:
  z_curve_phi: 0.61
  cluster_phi: 0.80
lammps:
  mpi_ranks: 1
