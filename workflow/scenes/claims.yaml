# The claims scene: the paper's sizes where a claim needs them, enough seeds to put an
# error bar on each quantitative claim, and the claims table (results/claims/figures/
# claims.md, .csv: paper value, ours with its spread and seed count, verdict by the rules
# of docs/claims.md).  Sized to finish in one sitting on 2 cores (docs/results.md has the
# measured wall time); Snakemake resumes an interrupted run:
#   snakemake --cores 2 --configfile workflow/scenes/claims.yaml
# The issue's larger design is workflow/scenes/claims_large.yaml (3D N = 2000 at 10
# densities x 4 seeds, 2D 5 densities x 30 seeds): 35 core-hours by the same measured job
# times (benchmarks/scene_cost.py --target); the table says where more seeds would decide.
scene: claims
description: The paper's claims decided where one sitting on 2 cores can - 3D N=2000 (3 seeds) and N=256 (4 seeds) at phi 0.55, 0.58, 0.61, 2D N=2000 (4 seeds) at phi 0.79, 0.81, 0.82, and the claims table.
figures: [z_stress, force_strain, phase_diagram, force_distributions, marginal_stability, ensemble,
          anisotropy, stress_correlation, percolation, dem, dem_shear, claims, contact_scan,
          contact_calibration, contact_scales]
systems:
  3d:
    N: 2000                 # the paper's large 3D size
    phi: [0.55, 0.58, 0.61]   # the paper's limit, where N = 2000 first jams in our runs
    seeds: 3                  # (strain 0.62-0.79 at 0.58), and S5's density

    sizes:
      - {N: 256, seeds: 4}  # the paper's small 3D size: finite size of gamma_J and Z
    forces: {every: 20}     # BCM every 0.01 of strain: near gamma_J one N = 2000
                            # solution takes up to a minute (measured: 13-53 s at phi 0.61)
  2d:
    N: 2000                 # the paper's 2D size for percolation (300 configurations there)
    phi: [0.79, 0.81, 0.82]   # the paper's 2D limits (mu = inf 0.79, mu = 1 0.81)
    seeds: 4
    aqs:                    # 2D thresholds lie below strain 0.3 (default scene, N = 1000);
      dgamma: 0.001         # Z_all is flat from ~0.3 at 0.79-0.80 (the steadiness check of
      gamma_max: 0.6        # the claims table says where it is not)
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
  seeds: {2d: 3}            # the paper's 2D BCM curves: 5 configurations (15 at 0.80)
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
dem_shear:                  # Fig. 1(d), 2 and the SI's 2D mu = 1 diagram: the DEM jams at
  erate: 1.0e-3             # Z = D + 1, in 2D beside BCM (the default scene's protocol, 3 seeds)
  gamma_max: 0.3
  dgamma_out: 0.01
  seeds: 3
claims:
  z_curve_phi: 0.61         # S5's Z(gamma) points are at phi = 0.61
lammps:
  mpi_ranks: 1
# ~950 MB of dumps per 3D N = 2000 run: deleted once imported (the scene would
# otherwise need ~100 GB; docs/results.md)
storage:
  keep_aqs_dumps: false
