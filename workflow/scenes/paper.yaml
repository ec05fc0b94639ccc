# The paper's sizes and sample counts (Methods): for a cluster, not for CI.
#   snakemake --configfile workflow/scenes/paper.yaml --workflow-profile slurm
# 3D: N = 256 and 2000 (this scene: 2000), 5-10 samples, phi 0.55-0.63.
# 2D: N = 2000 ... 10^6; 300 configurations at N = 2000 (scale seeds/N by hand for
# the larger sizes: one N per scene file).
scene: paper
description: Paper sizes - 3D N=2000 (10 seeds), 2D N=2000 (300 seeds).
figures: [z_stress, force_strain, phase_diagram, force_distributions, marginal_stability, ensemble,
          anisotropy, stress_correlation, methods, percolation, overlay, dem, dem_shear]
systems:
  3d:
    N: 2000
    phi: [0.55, 0.56, 0.57, 0.58, 0.59, 0.60, 0.61, 0.62, 0.627, 0.63]
    seeds: 10
  2d:
    N: 2000
    phi: [0.79, 0.80, 0.81, 0.82, 0.83, 0.835]
    seeds: 300
init:              # as the default scene: a slowly compressed fluid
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
  solutions: 10
  every: 5
rigidity:
  every: 1
ensemble:          # Fig. 3(a): all solutions of 5-6 steady-state configurations; S8: 500 solutions
  strain_min: 0.5
  every: 200
  solutions: 100
  null_space_dims: [3d]
methods:
  strain_min: 0.5
  every: 1000
distributions:
  windows: 6
dem:
  mu: 1.0
  relax: 20000
  gamma_dem: 0.01
dem_shear:
  erate: 1.0e-4
  gamma_max: 0.3
  dgamma_out: 0.005
lammps:
  mpi_ranks: 4
  launcher: "srun -n {ranks}"
# the dumps are deleted once imported (the network files hold every frame)
storage:
  keep_aqs_dumps: false
