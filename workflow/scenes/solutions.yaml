# How many force-balance solutions per frame the force curves need (docs/results.md,
# "The paper scene's cost"): the paper scene solves 10 per frame, the paper says only that
# its curves average "over independent solutions".  This scene solves 10 per frame on the
# paper's systems, and benchmarks/solution_spread.py splits the spread of <f_c> and of the
# shear stress into between solutions of one frame and between configurations, and gives
# the standard error of the paper scene's seed average at 1, 2, 5 and 10 solutions:
#   snakemake --cores 2 --configfile workflow/scenes/solutions.yaml
#   python benchmarks/solution_spread.py results/solutions --seeds 3d=10 2d=15
scene: solutions
description: Ten force-balance solutions per frame on 3D N=2000 and 256 at phi 0.61 and 2D N=2000 at phi 0.82, for the spread between solutions against the spread between configurations.
figures: [force_strain]
systems:
  3d:
    N: 2000                 # the paper's large 3D size, at S5's density (jammed from
    phi: [0.61]             # strain ~0.15 in the claims scene)
    seeds: 3
    sizes:
      - {N: 256, seeds: 8}  # the paper's small size: does the split depend on N?
    forces: {every: 80}     # every 0.04 of strain: 9 frames to 0.35 (mu = 1 at N = 2000:
                            # ~10 s per solution near jamming)
  2d:
    N: 2000
    phi: [0.82]
    seeds: 3
    aqs: {dgamma: 0.001, gamma_max: 0.35}
    forces: {every: 40}     # every 0.04 of strain
init:                       # as the claims and paper scenes
  protocol: fluid
  phi_start: {3d: 0.25, 2d: 0.40}
  temperature: 1.0e-5
  compress_steps: 400000
  hold_steps: 50000
aqs:                        # as the claims and paper scenes, to strain 0.35: through the
  dgamma: 0.0005            # jamming strain at both densities into the jammed branch
  gamma_max: 0.35
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
contacts:
  gap: 1.0e-5
z_headline: z_all
forces:                     # as the paper scene, 10 solutions per frame
  mu: [.inf, 1.0]
  method: dual
  solutions: 10
  every: 80
  bisect_jamming: false     # the solutions' spread, not the jamming strain
lammps:
  mpi_ranks: 1
storage:
  keep_aqs_dumps: false
