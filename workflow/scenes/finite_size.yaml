# The finite size of 2D rigidity percolation (the paper's S11 and Fig. 5(b) system-size
# analysis) at phi = 0.82: N = 2000 (20 seeds), 20 000 (4), 10^5 (1), the pebble game on
# every strain step to strain 0.25 (the claims scene's thresholds at N = 2000, phi 0.82:
# 0.082 +- 0.009 rigid, 0.087 +- 0.010 rigid + stress), no force balance.  Runs on one
# machine; the 10^5 disc run dominates (docs/results.md has the measured wall time):
#   snakemake --cores 2 --configfile workflow/scenes/finite_size.yaml
# The initial state is the compressed fluid with the O(N) insertion (relax) and a 16x
# faster compression than the other scenes (LAMMPS's overlap-checked insertion is O(N^2):
# hours at 10^5).  The same protocol at every N; at N = 2000 it is compared with the
# other scenes' (rsa, 400 000 + 50 000 steps) on the same 20 seeds by
#   snakemake --cores 2 \
#     results/finite_size@insertion=rsa,compress_steps=400000,hold_steps=50000/2d/N2000/phi0.820/percolation/thresholds.json \
#     --configfile workflow/scenes/finite_size.yaml
# (docs/results.md, "The finite-size scene").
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
init:                       # a compressed fluid, O(N) insertion, 16x faster compression
  protocol: fluid
  insertion: relax
  phi_start: {2d: 0.40}
  temperature: 1.0e-5
  compress_steps: 25000
  hold_steps: 5000
aqs:
  dgamma: 0.001             # the claims scene's 2D step
  gamma_max: 0.25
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
