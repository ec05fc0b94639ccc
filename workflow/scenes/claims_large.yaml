# The claims scene at the issue's full design (issue 20): where the one-sitting claims
# scene says "not decidable at this size" for want of seeds or densities.  The same
# protocol as workflow/scenes/claims.yaml (every key below the systems is its), more
# densities and seeds:
#   3D N = 2000, phi 0.55-0.63 in steps of 0.01 and 0.627, 4 seeds; N = 256 on 8 seeds;
#   2D N = 2000, phi 0.79-0.83, 30 seeds: the pebble game on every step of every seed,
#   force balance on 10 of them (the paper: 5, 15 at 0.80).
# Priced from the claims run's measured jobs (docs/results.md#the-claims-scene):
#   python benchmarks/scene_cost.py --target workflow/scenes/claims_large.yaml
# It is for a cluster or a long sitting (Snakemake resumes an interrupted run):
#   snakemake --cores 2 --configfile workflow/scenes/claims_large.yaml
scene: claims_large
description: The claims table at the issue's full design - 3D N=2000 (4 seeds) and N=256 (8 seeds) at phi 0.55-0.63 in steps of 0.01 and 0.627, 2D N=2000 (30 seeds, force balance on 10) at phi 0.79-0.83.
figures: [z_stress, force_strain, phase_diagram, force_distributions, marginal_stability, ensemble,
          anisotropy, stress_correlation, percolation, dem, claims]
systems:
  3d:
    N: 2000                 # the paper's large 3D size
    phi: [0.55, 0.56, 0.57, 0.58, 0.59, 0.60, 0.61, 0.62, 0.627, 0.63]
    seeds: 4
    sizes:
      - {N: 256, seeds: 8}  # the paper's small 3D size: finite size of gamma_J and Z
    forces: {every: 20}     # BCM every 0.01 of strain, as the claims scene
  2d:
    N: 2000                 # the paper's 2D size for percolation (300 configurations there)
    phi: [0.79, 0.80, 0.81, 0.82, 0.83]
    seeds: 30
    aqs:                    # as the claims scene: 2D thresholds lie below strain 0.3
      dgamma: 0.001
      gamma_max: 0.6
init:                       # as the default scene: a slowly compressed fluid
  protocol: fluid
  phi_start: {3d: 0.25, 2d: 0.40}
  temperature: 1.0e-5
  compress_steps: 400000
  hold_steps: 50000
aqs:
  dgamma: 0.0005            # the paper's strain step (3D; 2D above)
  gamma_max: 1.0            # N = 2000 at phi 0.58 is still rising at strain 0.6
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
contacts:
  gap: 1.0e-5
z_headline: z_all
forces:                     # BCM every 10th step (2D: strain 0.01; 3D above: every 20th, 0.01)
  mu: [.inf, 1.0]           # mu = 1 (2D: 337 s per N = 2000 run, 3.4x the mu = inf solve)
  method: dual
  solutions: 1
  every: 10
  seeds: {2d: 10}           # the paper's 2D BCM curves: 5 configurations (15 at 0.80)
rigidity:                   # every strain step, every 2D seed (the paper: 300 configurations)
  every: 1
ensemble:                   # Fig. 3(a), Table 1, S8: 8 solutions on the last frame (3D strain
  strain_min: 0.5           # 1.0, 2D 0.6) of 3 seeds.  No D_ns (S3): the dense SVD of M
  every: 2000               # takes 456 s per 3D N = 2000 frame at phi 0.55 (1.4 GB) and
  solutions: 8              # over 17 min at 0.61; the default scene has it at N = 256
  seeds: 3
  null_space_dims: []
distributions:
  windows: 4
dem:                        # S2: BCM = DEM forces, on the last AQS frame of 1 seed per
  mu: 1.0                   # density (the rule needs >= 3 jammed frames: 0.61, 0.81, 0.82 ...)
  relax: 20000
  gamma_dem: 0.01
  seeds: 1
claims:
  z_curve_phi: 0.61         # S5's Z(gamma) points are at phi = 0.61
lammps:
  mpi_ranks: 1
# ~950 MB of dumps per 3D N = 2000 run: deleted once imported (the scene would
# otherwise need ~100 GB; docs/results.md)
storage:
  keep_aqs_dumps: false
