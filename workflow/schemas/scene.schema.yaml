$schema: "http://json-schema.org/draft-07/schema#"
title: shearjam scene
description: >
  A scene names the outputs wanted and the parameter grid; the workflow builds only
  the jobs those outputs need.  Unknown keys are errors.
type: object
additionalProperties: false
required: [scene, figures, systems, aqs, lammps]
properties:
  scene:
    type: string
    pattern: "^[A-Za-z0-9_-]+$"
    description: name; outputs go to results/<scene>/
  description: {type: string}
  figures:
    type: array
    uniqueItems: true
    items:
      enum: [z_stress, force_strain, dem, dem_shear]
    description: >
      z_stress: Z (rattlers removed) and LAMMPS shear stress against strain, one
      figure per system (results/<scene>/figures/z_stress_<2d|3d>.png);
      force_strain: Z, BCM shear stress and <f_c> against strain per density and mu
      (needs the forces section; force_strain_<2d|3d>.png);
      dem: frictional DEM on the last AQS frame of every run and BCM vs DEM forces
      (results/<scene>/figures/dem_<2d|3d>.png); dem_shear: Z and <f_c> against strain
      under the DEM shear protocol from each run's initial configuration, with the
      jamming strain (dem_shear_<2d|3d>.png); only these figures run DEM jobs
  systems:
    type: object
    additionalProperties: false
    minProperties: 1
    properties:
      "3d": {$ref: "#/definitions/system"}
      "2d": {$ref: "#/definitions/system"}
  phi:
    type: array
    minItems: 1
    items: {$ref: "#/definitions/phi"}
    description: override (e.g. --config phi=[0.60]) - replaces every system's phi list
  dims:
    type: array
    minItems: 1
    uniqueItems: true
    items: {enum: ["2d", "3d"]}
    description: override (e.g. --config dims=[3d]) - keep only these systems
  aqs:
    type: object
    additionalProperties: false
    required: [dgamma, gamma_max, min_style, ftol, epp_tol, maxiter]
    properties:
      dgamma: {type: number, exclusiveMinimum: 0, maximum: 0.1}
      gamma_max: {type: number, exclusiveMinimum: 0}
      min_style: {enum: [cg, fire, sd, hftn, quickmin]}
      ftol: {type: number, exclusiveMinimum: 0, description: "stop when |F| (global 2-norm) < ftol"}
      epp_tol: {type: number, minimum: 0, description: "stop when energy per particle < epp_tol (0: off)"}
      maxiter: {type: integer, minimum: 1}
  contacts:
    type: object
    additionalProperties: false
    properties:
      overlap_min:
        type: number
        minimum: 0
        default: 0.0
        description: a pair is a contact when overlap > overlap_min * (r_i + r_j)
  forces:
    type: object
    additionalProperties: false
    required: [mu]
    description: >
      force balance (BCM) on every run's network, one file per mu
      (results/<scene>/<dim>/N<N>/phi<phi>/seed<seed>/forces_mu<mu>.h5); a scene without
      this section solves no force balance
    properties:
      mu:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          anyOf:
            - {type: number, exclusiveMinimum: 0}
            - {enum: [inf, .inf]}
        description: friction coefficients; inf imposes f_n >= 0 only (no Coulomb constraint)
      method: {enum: [dual, cone, nullspace, direct], default: dual}
      coulomb: {enum: [exact, linear], default: exact}
      solutions: {type: integer, minimum: 1, default: 1, description: "independent solutions per frame"}
      every: {type: integer, minimum: 1, default: 1, description: "solve every k-th frame (and the last)"}
  rigidity:
    type: object
    additionalProperties: false
    description: >
      2D only: the (3,3) pebble game on every run's network (rigidity.h5) and percolation
      probabilities over the seeds per density (percolation/*.csv, thresholds.json); a
      scene without this section plays no pebble game
    properties:
      every: {type: integer, minimum: 1, default: 1, description: "every k-th frame (and the last)"}
      forces_mu:
        anyOf:
          - {type: number, exclusiveMinimum: 0}
          - {enum: [inf, .inf]}
        description: >
          optional: contacts at the Coulomb limit of the forces at this mu (which must be
          in forces.mu) count as one bond (Henkes et al. 2016)
  dem:
    type: object
    additionalProperties: false
    description: DEM settings (variables of lammps_inputs/dem.lmp); used by the dem figure
    properties:
      mu: {type: number, exclusiveMinimum: 0, default: 1.0}
      youngs: {type: number, exclusiveMinimum: 0}
      restitution: {type: number, exclusiveMinimum: 0, maximum: 1}
      dt: {type: number, exclusiveMinimum: 0}
      viscous: {type: number, minimum: 0}
      relax: {type: integer, minimum: 0}
      gamma_dem: {type: number, minimum: 0}
      erate: {type: number, exclusiveMinimum: 0}
  dem_shear:
    type: object
    additionalProperties: false
    description: the DEM shear protocol (variables of lammps_inputs/dem_shear.lmp)
    properties:
      erate: {type: number, exclusiveMinimum: 0}
      gamma_max: {type: number, exclusiveMinimum: 0}
      dgamma_out: {type: number, exclusiveMinimum: 0}
      relax: {type: integer, minimum: 0}
  lammps:
    type: object
    additionalProperties: false
    required: [mpi_ranks]
    properties:
      mpi_ranks: {type: integer, minimum: 1, description: "MPI ranks per LAMMPS job"}
      launcher:
        type: string
        default: "mpirun -np {ranks}"
        description: MPI launcher used when mpi_ranks > 1 ({ranks} is replaced)
definitions:
  phi: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  system:
    type: object
    additionalProperties: false
    required: [N, phi, seeds]
    properties:
      N: {type: integer, minimum: 4}
      phi: {type: array, minItems: 1, uniqueItems: true, items: {$ref: "#/definitions/phi"}}
      seeds:
        description: list of seeds, or a count n meaning seeds 1..n
        oneOf:
          - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 1}}
          - {type: integer, minimum: 1}
