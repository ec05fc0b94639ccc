# The paper's design and sample counts (Methods, SI): for a cluster, not for CI.
#   snakemake --configfile workflow/scenes/paper.yaml --workflow-profile slurm
# 3D: N = 2000 and 256, phi 0.55-0.63; 10 configurations ("between 5 and 10" for Fig. 1
#   and 2), the ensembles on 6 (Fig. 3(a): 6 at N = 2000, 5 at N = 256), DEM on 3.
# 2D: N = 2000, 20 000, 10^5, 10^6 with 300, 75, 10, 10 configurations for rigidity and
#   percolation (Fig. 5, S11); BCM on 15 of the N = 2000 ones (S9: 5 configurations, 15 at
#   phi 0.80), DEM on 3; the larger sizes have percolation only.
# Where it is cut from the paper's own protocol, each with its reason beside it: 2D AQS
#   to strain 0.6 in steps of 1e-3 (the claims scene's), BCM every 0.01 of strain (3D
#   every 20th step, 2D every 10th) with 5 solutions per frame, 2D initial states with
#   the O(N) insertion. LAMMPS on one rank per 20 000 particles (up to 16).
# Estimate (python benchmarks/scene_cost.py --target workflow/scenes/paper.yaml):
#   docs/results.md, "The paper scene's cost".
scene: paper
description: The paper's design - 3D N=2000 and 256 (10 seeds), 2D N=2000/20000/1e5/1e6 (300/75/10/10 seeds for percolation, BCM on 15 at N=2000).
figures: [z_stress, force_strain, phase_diagram, force_distributions, marginal_stability, ensemble,
          anisotropy, stress_correlation, methods, percolation, overlay, dem, dem_shear]
systems:
  3d:
    N: 2000
    phi: [0.55, 0.56, 0.57, 0.58, 0.59, 0.60, 0.61, 0.62, 0.627, 0.63]
    seeds: 10
    sizes:
      - {N: 256, seeds: 10}
    forces: {every: 20}         # BCM every 0.01 of strain, as the claims scene
  2d:
    N: 2000
    phi: [0.79, 0.80, 0.81, 0.82, 0.83, 0.835]
    seeds: 300
    sizes:                      # S11's finite-size series: the pebble game and percolation only;
                                # the network files are deleted once read (3.1 TB of 5.5)
      - {N: 20000, seeds: 75, forces: 0, keep_networks: false}
      - {N: 100000, seeds: 10, forces: 0, keep_networks: false}
      - {N: 1000000, seeds: 10, forces: 0, keep_networks: false}
    init:                       # the O(N) insertion (the overlap-checked one is O(N^2):
      insertion: relax          # ~45 h at 10^6); the compression stays the slow one (16x
                                # faster gives Z_all = 3.4 at strain 0: docs/results.md)
    aqs:                        # as the claims scene: 2D Z_all is flat from ~0.3 and its
      dgamma: 0.001             # percolation thresholds lie below 0.5 at phi >= 0.79
      gamma_max: 0.6
    forces: {every: 10}         # BCM every 0.01 of strain
init:              # as the default scene: a slowly compressed fluid (2D: its own, above)
  protocol: fluid
  phi_start: {3d: 0.25, 2d: 0.40}
  temperature: 1.0e-5
  compress_steps: 400000
  hold_steps: 50000
aqs:
  dgamma: 0.0005
  gamma_max: 1.0
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
contacts:          # as the default scene: the gap rule, h_c = 1e-5
  gap: 1.0e-5
z_headline: z_all
forces:            # the paper: mu -> inf and mu = 1, ensembles of solutions
  mu: [.inf, 1.0]
  method: dual
  solutions: 5      # the force curves' error bars at 5 solutions per frame are at most 4.2 %
                    # wider than at 10 (the solutions scene, docs/results.md); 2 gives 16 %
  every: 5          # (both systems set their own: every 10)
  seeds: {2d: 15}  # S9: the 2D BCM curves average 5 configurations (15 at phi 0.80)
rigidity:
  every: 1
ensemble:          # Fig. 3(a): all solutions of 5-6 steady-state configurations; S8: 500 solutions
  strain_min: 0.5
  every: 200
  solutions: 100
  null_space_dims: [3d]
  seeds: 6         # Fig. 3(a): 6 configurations at N = 2000 (the figure reads the system's N)
methods:           # the paper's methods figure: steady-state frames of a few configurations
  strain_min: 0.5
  every: 1000
  seeds: 2
distributions:
  windows: 6
dem:
  mu: 1.0
  relax: 20000
  gamma_dem: 0.01
  seeds: 3         # S2 and Fig. 2: a few DEM configurations
dem_shear:
  erate: 1.0e-4
  gamma_max: 0.3
  dgamma_out: 0.005
  seeds: 3
lammps:            # one rank per 20 000 particles, up to 16: N <= 20 000 on 1 (a one-core
  mpi_ranks: 16    # job pays no MPI overhead; the longest, AQS at 20 000, ~20 min),
  atoms_per_rank: 20000   # 10^5 on 5, 10^6 on 16
  launcher: "srun --mpi=pmi2 -n {ranks}"   # the PMI the lammps[mpi] wheel's MPICH speaks (bare srun: separate 1-rank copies)
# the dumps are deleted once imported (the network files hold every frame)
storage:
  keep_aqs_dumps: false
