# The protocol study (docs/shear_jamming.md): which contact rule,
# initial state, strain step and stopping rule give a shear-jamming strain, and how the
# answer depends on each choice.
#   snakemake --cores 2 --configfile workflow/scenes/protocol.yaml
# Each entry of protocol.settings is a run variant of the settings below
# (results/protocol@KEY=VALUE,.../<dim>/N/phi/seed/...): it shares every stage it does
# not change (a gap variant re-imports the same AQS dumps; a variant without init keys
# starts from the same initial configurations).
scene: protocol
description: Shear jamming against the contact rule (gap h_c), the initial state (quench or compressed fluid), the strain step and the minimiser's stopping rule.
figures: [protocol]
systems:
  3d:
    N: 256
    phi: [0.56, 0.58, 0.60, 0.61, 0.62]
    seeds: 4
  2d:
    N: 1000
    phi: [0.79, 0.80, 0.82]
    seeds: 4
init:                       # the compressed fluid (lammps_inputs/init_fluid.lmp)
  protocol: fluid
  phi_start: {3d: 0.25, 2d: 0.40}
  temperature: 1.0e-5
  damping: 1.0
  timestep: 0.05
  compress_steps: 400000
  hold_steps: 50000
aqs:
  dgamma: 0.002
  gamma_max: 0.5
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
contacts:
  gap: 1.0e-5               # the gap rule, h_c = 1e-5
forces:
  mu: [.inf, 1.0]           # mu = 1 at these settings only; every variant at mu = inf
  method: dual
  solutions: 1
  every: 5                  # strain resolution 0.01
  bisect_jamming: false     # the study compares settings on the grid above (its recorded rows)
protocol:
  steady_min: 0.3
  curve_phi: [0.58, 0.61]
  settings:
    - {gap: 0}              # contact rule: h_c = 0 is the overlap rule, from positions
    - {gap: 1.0e-6, dims: [3d]}
    - {gap: 1.0e-4}
    - {gap: 1.0e-3}
    - {init: quench}                     # today's initial state: a quench of random points
    - {compress_steps: 1600000, dims: [3d]}  # a 4x slower compression
    - {dgamma: 0.0005, every: 20, dims: [3d]}  # the paper's strain step, same resolution 0.01
    - {ftol: 1.0e-14, epp_tol: 0, dims: [3d]}  # the stopping rule: force norm only, tighter
    - {compress_steps: 25000}            # a 16x faster compression
    - {compress_steps: 100000}           # a 4x faster compression
    # the stopping rule of the paper group's public minimiser: mean squared force per
    # particle < 1e-16, i.e. |F| < 1e-8 sqrt(N): ftol = 1.6e-7 at N = 256, 3.16e-7 at 1000
    - {ftol: 1.6e-7, epp_tol: 0, dims: [3d]}
    - {ftol: 3.16e-7, epp_tol: 0, dims: [2d]}
  large: {N: 2000, phi: [0.60], seeds: [1]}
lammps:
  mpi_ranks: 1
