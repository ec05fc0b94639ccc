# The finite size of 2D rigidity percolation (the paper's S11 and Fig. 5(b) system-size
# analysis) at phi = 0.82: N = 2000 (20 seeds), 20 000 (4), 10^5 (1), the pebble game on
# every strain step to strain 0.5, no force balance.  Runs on one machine; the 10^5 disc
# run dominates (docs/results.md has the measured wall time):
#   snakemake --cores 2 --configfile workflow/scenes/finite_size.yaml
# The initial state is the other scenes' compressed fluid (400 000 + 50 000 MD steps)
# with the O(N) insertion (relax; LAMMPS's overlap-checked insertion is O(N^2): hours at
# 10^5). A first run here with a 16x shorter compression (25 000 + 5 000) was rejected by
# its own check against the slow protocol at N = 2000 (20 seeds): Z_all = 3.37 at strain
# 0 against 0.20, so every N percolated from the first frame (docs/results.md, "The
# finite-size scene"). gamma_max: 0.5, where the 10^5 run's percolation has settled
# (it percolates first at 0.205, then in 32 of 95 frames to 0.30 and in 149 of the 151
# frames from 0.35; measured as results/finite_size@gamma_max=0.5, 2 h 04 min on 2 ranks).
# The first runs went to 0.25 (N = 2000 in 25 min, 2 * 10^4 in 69 min); their thresholds
# (0.084, 0.110) lie in frames a longer run repeats. The insertion's own check, on the
# same seeds (relax and rsa agree within 2 sigma):
#   snakemake --cores 2 results/finite_size@insertion=rsa/2d/N2000/phi0.820/percolation/thresholds.json \
#     --configfile workflow/scenes/finite_size.yaml
#   python benchmarks/compare_protocols.py results/finite_size@insertion=rsa/2d/N2000/phi0.820 \
#     results/finite_size/2d/N2000/phi0.820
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
init:                       # the other scenes' slow compression, with the O(N) insertion
  protocol: fluid
  insertion: relax
  phi_start: {2d: 0.40}
  temperature: 1.0e-5
  compress_steps: 400000
  hold_steps: 50000
aqs:
  dgamma: 0.001             # the claims scene's 2D step
  gamma_max: 0.5             # where percolation has settled at 10^5 (header)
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
  mpi_ranks: 2              # the 10^5 disc runs on both cores ...
  atoms_per_rank: 50000     # ... N <= 20 000 on one rank each, two jobs side by side
storage:
  keep_aqs_dumps: false
