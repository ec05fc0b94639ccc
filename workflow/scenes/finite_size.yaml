# The finite size of 2D rigidity percolation (the paper's S11 and Fig. 5(b) system-size
# analysis) at phi = 0.82: N = 2000 (20 seeds), 20 000 (4), 10^5 (1), the pebble game on
# every strain step to strain 0.3 (the thresholds lie below 0.3 at N = 1000 and 2000:
# default and claims scenes), no force balance.  Runs on one machine; the 10^5 disc run
# dominates (docs/results.md has the measured wall time):
#   snakemake --cores 2 --configfile workflow/scenes/finite_size.yaml
scene: finite_size
description: 2D rigidity percolation against N at phi 0.82 - N = 2000 x 20, 20 000 x 4, 10^5 x 1, and the finite_size figure.
figures: [percolation, finite_size]
systems:
  2d:
    N: 2000
    phi: [0.82]
    seeds: 20
    sizes:
      - {N: 20000, seeds: 4}
      - {N: 100000, seeds: 1}
init:                       # as the default scene: a slowly compressed fluid
  protocol: fluid
  phi_start: {2d: 0.40}
  temperature: 1.0e-5
  compress_steps: 400000
  hold_steps: 50000
aqs:
  dgamma: 0.001             # the claims scene's 2D step
  gamma_max: 0.3
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
contacts:
  gap: 1.0e-5
z_headline: z_all
rigidity:
  every: 1
finite_size:
  phi: 0.82
lammps:
  mpi_ranks: 2              # every LAMMPS job on 2 ranks (the 10^5 disc run needs them)
storage:
  keep_aqs_dumps: false
