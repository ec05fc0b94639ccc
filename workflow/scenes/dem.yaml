# DEM validation (SI Fig. S2): frictional Hertz-Mindlin DEM (mu = 1) on the last AQS
# frame of each run, force balance started from the DEM forces, and the comparison;
# and the DEM shear protocol from each run's initial configuration (Fig. 2(b), S10(c)).
#   snakemake --cores 2 --configfile workflow/scenes/dem.yaml
scene: dem
description: BCM vs frictional DEM forces on AQS steady states (3D phi 0.58-0.627, 2D 0.835).
figures: [dem, dem_shear]
systems:
  3d:
    N: 256
    phi: [0.58, 0.61, 0.627]
    seeds: [1]
  2d:
    N: 1000
    phi: [0.835]
    seeds: [1]
aqs:
  dgamma: 0.005
  gamma_max: 0.3
  min_style: cg
  ftol: 1.0e-12
  epp_tol: 1.0e-16
  maxiter: 1000000
contacts:
  overlap_min: 0.0
dem:
  mu: 1.0
  youngs: 1.0e+4
  relax: 20000
  gamma_dem: 0.01
  erate: 1.0e-3
dem_shear:
  erate: 1.0e-3
  gamma_max: 0.3
  dgamma_out: 0.01
lammps:
  mpi_ranks: 1
