# Tiny protocol study for the test suite: the fluid initial state, the gap rule and two
# variants, end to end (N = 64, a short compression).
scene: test_protocol
description: Tiny end-to-end check of the protocol study (N=64 3D and 2D, 2 seeds).
figures: [protocol]
systems:
  3d:
    N: 64
    phi: [0.60]
    seeds: [1, 2]
  2d:
    N: 64
    phi: [0.82]
    seeds: [1]
init:
  protocol: fluid
  compress_steps: 20000
  hold_steps: 2000
aqs:
  dgamma: 0.05
  gamma_max: 0.6
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 100000
contacts:
  gap: 1.0e-4
forces:
  mu: [.inf, 1.0]
  every: 2
  bisect_jamming: false
protocol:
  steady_min: 0.3
  curve_phi: [0.60]
  settings:
    - {gap: 0}
    - {init: quench, dims: [3d]}
lammps:
  mpi_ranks: 1
