# Default scene: every figure and table of the paper at reduced size (3D N = 256, 2D
# N = 1000, 2 seeds per density; the paper: N = 256 and 2000, 5-15 seeds).
scene: default
description: Every figure of the paper at reduced size, 3D (N=256) and 2D (N=1000), AQS + BCM + rigidity + DEM.
figures: [z_stress, force_strain, phase_diagram, force_distributions, marginal_stability, ensemble,
          anisotropy, stress_correlation, methods, percolation, overlay, dem, dem_shear,
          backbone, force_network]
systems:
  3d:
    N: 256
    phi: [0.56, 0.58, 0.60, 0.61, 0.62, 0.63]
    seeds: [1, 2]
  2d:
    N: 1000
    phi: [0.79, 0.80, 0.82, 0.835]
    seeds: [1, 2]
init:              # a slowly compressed fluid, unjammed below the protocol's jamming
  protocol: fluid  # density (the protocol study: docs/shear_jamming.md)
  phi_start: {3d: 0.25, 2d: 0.40}
  temperature: 1.0e-5
  compress_steps: 400000
  hold_steps: 50000
aqs:
  dgamma: 0.002
  gamma_max: 1.0
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
contacts:          # the gap rule: pairs within (R_i + R_j)(1 + 1e-5) (docs/lammps.md, "The contact definition")
  gap: 1.0e-5
z_headline: z_all  # the Z that crosses D + 1 at the jamming strain (the protocol study)
forces:            # force balance (BCM) on every 10th strain step (0.02 of strain), mu = inf and 1
  mu: [.inf, 1.0]
  method: dual
  solutions: 1
  every: 10
backbone:          # the load-bearing backbone on the force-balance frames, mu = inf and 1
  mu: [.inf, 1.0]
  every: 10
rigidity:          # 2D: pebble game on every 5th strain step, percolation over seeds
  every: 5
ensemble:          # steady state (strain >= 0.5): 8 solutions on every 100th step, D_ns in 3D
  strain_min: 0.5
  every: 100
  solutions: 8
methods:           # the paper's null-space and direct methods on two steady-state steps
  strain_min: 0.5
  every: 250
distributions:     # fit ranges of theta, theta_b (f / <f_c>) and gamma_g (gap h)
  theta_range: [0.05, 0.7]
  theta_b_range: [1.0e-4, 0.02]
  gap_range: [1.0e-4, 0.05]
  windows: 4
overlay:           # the 2D run drawn with its rigid clusters and strong forces (as the paper)
  phi: 0.82
  seed: 1
dem:               # frictional DEM validation on the last AQS frame (mu = 1)
  mu: 1.0
  relax: 20000
  gamma_dem: 0.01
dem_shear:         # the DEM shear protocol from each run's initial configuration
  erate: 1.0e-3
  gamma_max: 0.3
  dgamma_out: 0.01
lammps:
  mpi_ranks: 1
