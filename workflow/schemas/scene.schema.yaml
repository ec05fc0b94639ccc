$schema: "https://json-schema.org/draft/2020-12/schema"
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
  allow_large:
    type: boolean
    default: false
    description: >
      lift the sanity bounds of workflow/scene.py (MAX_STEPS AQS steps per run, MAX_N
      particles, MAX_RANKS MPI ranks, MAX_RUNS runs): a plan beyond them is refused
      before any job, with its estimated cost, unless this is true
  allow_jammed:
    type: boolean
    default: false
    description: >
      allow densities at or above the system's isotropic jamming density (3D 0.639, 2D
      0.842; workflow/scene.py PHI_J): such packings are jammed before any shear
  figures:
    type: array
    uniqueItems: true
    items: {type: string}
    description: >
      figures to make; the names, what each shows and what it needs are the table
      workflow/figures.yaml (checked by workflow/rules/common.smk)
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
  z_headline:
    enum: [z, z_single_pass, z_core2, z_all]
    default: z
    description: >
      the Z convention of the Z curves and of the "Z = D + 1" strain of the phase diagram
      (docs/lammps.md, "Z conventions"): z = (D+1)-core (particles with < D + 1 contacts removed
      iteratively), z_single_pass = those dropped once, z_core2 = 2-core, z_all = 2C/N
  init:
    type: object
    additionalProperties: false
    description: >
      the initial configuration of every run (results/.../init.data): quench = random
      points energy-minimised (lammps_inputs/init.lmp: an infinitely fast quench, contact
      rich near phi_J); fluid = random non-overlapping positions at phi_start (insertion),
      Langevin compression to phi at a low temperature, energy minimisation
      (lammps_inputs/init_fluid.lmp: unjammed below the protocol's jamming density)
    properties:
      protocol: {enum: [quench, fluid], default: quench}
      insertion:
        enum: [rsa, relax]
        default: rsa
        description: >
          fluid - how the positions at phi_start are drawn: rsa = random sequential addition
          (LAMMPS create_atoms ... overlap, O(N^2): 66 s at 2D N = 2 * 10^4, hours at 10^5);
          relax = random points whose overlaps an energy minimisation at phi_start removes
          (O(N); its check against rsa: docs/results.md, "The finite-size scene")
      phi_start:
        description: fluid - packing fraction of the insertion, one per system
        type: object
        additionalProperties: false
        default: {}
        properties:
          "3d": {type: number, exclusiveMinimum: 0, maximum: 0.35, default: 0.25}
          "2d": {type: number, exclusiveMinimum: 0, maximum: 0.5, default: 0.40}
      temperature: {type: number, exclusiveMinimum: 0, default: 1.0e-5, description: "fluid - Langevin temperature (eps / k_B)"}
      damping: {type: number, exclusiveMinimum: 0, default: 1.0, description: "fluid - Langevin damping time"}
      timestep: {type: number, exclusiveMinimum: 0, maximum: 0.2, default: 0.05, description: "fluid - MD timestep"}
      compress_steps: {type: integer, minimum: 1, default: 400000, description: "fluid - MD steps of the compression"}
      hold_steps: {type: integer, minimum: 0, default: 50000, description: "fluid - MD steps at the target phi"}
      compression:
        enum: [per_density, per_seed]
        default: per_density
        description: >
          fluid - per_density: one compression phi_start -> phi per run; per_seed: one per
          seed and size through the system's densities (to the densest over compress_steps,
          each density written as the fluid passes it, then held and minimised per run:
          lammps_inputs/init_fluid.lmp); a run must then be at one of the system's densities.
          Measured not equivalent to per_density (3D phi 0.60: a higher steady Z, not from
          the rate; docs/shear_jamming.md): no shipped scene uses it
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
      allow_unconverged:
        type: boolean
        default: false
        description: >
          keep a strain step whose minimiser meets neither stopping rule (flagged
          min_retry = 2 in series.csv) instead of stopping the run; for accuracy sweeps
  contacts:
    type: object
    additionalProperties: false
    default: {overlap_min: 0.0}
    properties:
      overlap_min:
        type: number
        minimum: 0
        description: >
          overlap rule (the default, with overlap_min 0) - a pair is a contact when
          overlap > overlap_min * (r_i + r_j); not together with gap
      gap:
        type: number
        minimum: 0
        description: >
          gap rule instead of the overlap rule - a pair is a contact when
          |r_ij| < (r_i + r_j)(1 + gap), from the stored positions (docs/lammps.md, "The contact definition")
  forces:
    type: object
    additionalProperties: false
    required: [mu]
    description: >
      force balance (BCM) on every run's network, one file per mu
      (results/<scene>/<dim>/N<N>/phi<phi>/seed<seed>/forces_mu<mu>.h5); a scene without
      this section solves no force balance
    properties:
      seeds: {$ref: "#/definitions/section_seeds"}
      mu:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          anyOf:
            - {type: number, minimum: 0}
            - {enum: [inf, .inf]}
        description: friction coefficients; inf imposes f_n >= 0 only (no Coulomb constraint), 0 normal forces only
      method: {type: string, default: dual, description: "a name in the registry analysis.forces.methods (checked by workflow/rules/common.smk)"}
      coulomb: {enum: [exact, linear], default: exact}
      solutions: {type: integer, minimum: 1, default: 1, description: "independent solutions per frame"}
      every: {type: integer, minimum: 1, default: 1, description: "solve every k-th frame (and the last)"}
      tol: {type: number, exclusiveMinimum: 0, default: 1.0e-10, description: "Clarabel tolerance (method cone)"}
      bisect_jamming:
        type: boolean
        default: true
        description: >
          the BCM jamming strain to one AQS step: a bisection between the two frames of the
          every-k grid where <f_c> jumps (python -m analysis jamming; jamming_mu<mu>.h5,
          about log2(k) more solves per run and mu); false: the grid's strain
  backbone:
    type: object
    additionalProperties: false
    required: [mu]
    description: >
      the load-bearing backbone (contacts with f_n > 0 in some admissible balanced
      solution) of every run's network, one file per mu
      (results/<scene>/<dim>/N<N>/phi<phi>/seed<seed>/backbone_mu<mu>.h5); only the
      backbone figure asks for it
    properties:
      seeds: {$ref: "#/definitions/section_seeds"}
      mu:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          anyOf:
            - {type: number, minimum: 0}
            - {enum: [inf, .inf]}
        description: friction coefficients (each must be in forces.mu, for the comparison with BCM)
      every: {type: integer, minimum: 1, default: 1, description: "every k-th frame (and the last)"}
      coulomb: {enum: [exact, linear], default: exact}
  rigidity:
    type: object
    additionalProperties: false
    description: >
      2D only: the (3,3) pebble game on every run's network (rigidity.h5) and percolation
      probabilities over the seeds per density (percolation/*.csv, thresholds.json); a
      scene without this section plays no pebble game
    properties:
      seeds: {$ref: "#/definitions/section_seeds"}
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
      seeds: {$ref: "#/definitions/section_seeds"}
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
      seeds: {$ref: "#/definitions/section_seeds"}
      erate: {type: number, exclusiveMinimum: 0}
      gamma_max: {type: number, exclusiveMinimum: 0}
      dgamma_out: {type: number, exclusiveMinimum: 0}
      relax: {type: integer, minimum: 0}
  ensemble:
    type: object
    additionalProperties: false
    description: >
      steady-state force ensembles (mu = inf, random guesses) per run, ensemble.h5: used by
      the ensemble, force_distributions and stress_correlation figures
    properties:
      seeds: {$ref: "#/definitions/section_seeds"}
      strain_min: {type: number, minimum: 0, default: 0.5, description: "steady state: strain >= this"}
      every: {type: integer, minimum: 1, default: 100, description: "every k-th frame (and the last)"}
      solutions: {type: integer, minimum: 2, default: 8, description: "independent solutions per frame"}
      null_space_dims:
        type: array
        items: {enum: ["2d", "3d"]}
        default: ["3d"]
        description: systems whose frames also get D_ns by a dense SVD of M (O(N^3))
  methods:
    type: object
    additionalProperties: false
    description: the paper's null-space and direct methods on steady-state frames (methods figure)
    properties:
      seeds: {$ref: "#/definitions/section_seeds"}
      strain_min: {type: number, minimum: 0, default: 0.5}
      every: {type: integer, minimum: 1, default: 250}
  distributions:
    type: object
    additionalProperties: false
    description: fit ranges of the exponents (shown on the figures) and strain windows
    properties:
      theta_range: {$ref: "#/definitions/range", default: [0.05, 0.7], description: "f / <f_c> range of theta"}
      theta_b_range: {$ref: "#/definitions/range", default: [1.0e-4, 0.02], description: "f / <f_c> range of theta_b"}
      gap_range: {$ref: "#/definitions/range", default: [1.0e-4, 0.05], description: "gap h range of gamma_g"}
      windows: {type: integer, minimum: 1, default: 4, description: "strain windows per density (marginal_stability)"}
      z_windows:
        description: >
          3D: the windows of Z (the z_headline convention) at one density whose exponents
          marginal_stability writes to marginal_stability_z_3d.csv (default the paper's:
          phi 0.61, edges [3, 4, 4.3, 5], the last window Z >= 5)
        type: object
        additionalProperties: false
        required: [phi, edges]
        default: {phi: 0.61, edges: [3.0, 4.0, 4.3, 5.0]}
        properties:
          phi: {$ref: "#/definitions/phi"}
          edges: {type: array, minItems: 1, items: {type: number, minimum: 0}}
  overlay:
    type: object
    additionalProperties: false
    description: which 2D run the overlay figure draws (default the second-densest phi, first seed)
    properties:
      phi: {$ref: "#/definitions/phi"}
      seed: {type: integer, minimum: 1}
      panels: {type: integer, minimum: 1, maximum: 8, default: 4}
  finite_size:
    type: object
    additionalProperties: false
    description: the density whose P against strain the finite_size figure draws per N (the grid's nearest)
    properties:
      phi: {$ref: "#/definitions/phi", default: 0.82}
  force_network:
    type: object
    additionalProperties: false
    description: which 3D run the force_network figure draws (default phi nearest 0.61, the first seed with forces and backbone)
    properties:
      phi: {$ref: "#/definitions/phi"}
      seed: {type: integer, minimum: 1}
  protocol:
    type: object
    additionalProperties: false
    description: >
      the protocol study (figure protocol): the scene's own settings and each entry of
      settings, a run variant of them (results/<scene>@KEY=VALUE,.../...), solved at mu = inf
    properties:
      steady_min: {type: number, minimum: 0, default: 0.3, description: "steady state: strain >= steady_min"}
      curve_phi:
        type: array
        items: {type: number}
        description: 3D densities whose Z and <f_c> curves are drawn
      settings:
        type: array
        items:
          type: object
          minProperties: 1
          properties:
            dims:
              type: array
              items: {enum: ["2d", "3d"]}
              description: the systems this setting is run for (default all)
            init: {enum: [quench, fluid]}
            insertion: {enum: [rsa, relax]}
            temperature: {type: number, exclusiveMinimum: 0}
            compress_steps: {type: integer, minimum: 1}
            hold_steps: {type: integer, minimum: 0}
            compression: {enum: [per_density, per_seed]}
            phi_start: {type: number, exclusiveMinimum: 0, maximum: 0.5}
            dgamma: {type: number, exclusiveMinimum: 0, maximum: 0.1}
            ftol: {type: number, exclusiveMinimum: 0}
            epp_tol: {type: number, minimum: 0}
            min_style: {enum: [cg, fire, sd, hftn, quickmin]}
            gap: {type: number, minimum: 0}
            overlap_min: {type: number, minimum: 0}
            every: {type: integer, minimum: 1}
          additionalProperties: false
          not: {required: [gap, overlap_min]}
      large:
        type: object
        additionalProperties: false
        required: [N, phi, seeds]
        description: a larger 3D system at the scene's own settings
        properties:
          N: {type: integer, minimum: 16}
          phi: {type: array, items: {type: number}}
          seeds: {type: array, items: {type: integer}}
  accuracy:
    type: object
    additionalProperties: false
    description: >
      sweeps of the accuracy figure; each entry of aqs / contacts / forces is a run
      variant (keys of that stage) applied to every 3D run of the scene
    required: [aqs, contacts, forces, solutions, sizes]
    properties:
      strain_min: {type: number, minimum: 0, default: 0.25}
      aqs:
        type: array
        items:
          type: object
          minProperties: 1
          additionalProperties: false
          properties:
            dgamma: {type: number, exclusiveMinimum: 0, maximum: 0.1}
            gamma_max: {type: number, exclusiveMinimum: 0}
            ftol: {type: number, exclusiveMinimum: 0}
            epp_tol: {type: number, minimum: 0}
            min_style: {enum: [cg, fire, sd, hftn, quickmin]}
            maxiter: {type: integer, minimum: 1}
      contacts:
        type: array
        items:
          type: object
          additionalProperties: false
          required: [overlap_min]
          properties:
            overlap_min: {type: number, minimum: 0}
      forces:
        type: array
        items:
          type: object
          minProperties: 1
          additionalProperties: false
          properties:
            method: {type: string, description: "a name in the registry analysis.forces.methods"}
            coulomb: {enum: [exact, linear]}
            tol: {type: number, exclusiveMinimum: 0}
      solutions:
        type: array
        items: {type: integer, minimum: 2}
      sizes:
        type: array
        items: {type: integer, minimum: 16}
        description: 2D system sizes N (the scene's 2D phi and seeds)
  claims:
    description: >
      the claims table (results/<scene>/figures/claims.md, .csv): each quantitative claim
      of the paper, its value, ours with the spread over seeds, and a verdict by the rules
      of docs/claims.md
    type: object
    additionalProperties: false
    properties:
      z_curve_phi:
        description: the density of the Z(gamma) comparison with SI S5's points (the paper's 0.61)
        $ref: "#/definitions/phi"
        default: 0.61
      cluster_phi:
        description: >
          the 2D density of the <Z_c> and n(s) rows (the paper's 0.8; the grid's nearest
          density is used)
        $ref: "#/definitions/phi"
        default: 0.80

  lammps:
    type: object
    additionalProperties: false
    required: [mpi_ranks]
    properties:
      mpi_ranks: {type: integer, minimum: 1, description: "MPI ranks per LAMMPS job (with atoms_per_rank: the most)"}
      atoms_per_rank:
        type: integer
        minimum: 1
        description: >
          one MPI rank per this many particles, at least 1 and at most mpi_ranks (e.g.
          5000: N = 2000 on 1 rank, 20 000 on 4, 10^6 on mpi_ranks); default: every
          LAMMPS job on mpi_ranks
      launcher:
        type: string
        default: "mpirun -np {ranks}"
        description: MPI launcher used when mpi_ranks > 1 ({ranks} is replaced)
  storage:
    type: object
    additionalProperties: false
    properties:
      keep_aqs_dumps:
        type: boolean
        default: true
        description: >
          keep each run's AQS dumps (aqs/atoms.dump, aqs/contacts.dump) after the network
          file is made from them; false marks them temporary, so Snakemake deletes them
          once every job that reads them is done (a 3D N = 2000 run to strain 1 writes
          ~950 MB of dumps beside its ~490 MB network file); snakemake --notemp keeps them
definitions:
  phi: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1}
  seed_choice:
    oneOf:
      - {type: integer, minimum: 1, description: "the first n seeds of each system (all when it has fewer)"}
      - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 1}}
  section_seeds:
    description: >
      the seeds this analysis runs on: a count n (the first n), a list, or either per
      system ({2d: 5, 3d: [1, 2]}); default every seed of each system.  The figures of
      the analysis use the same runs.
    anyOf:
      - {$ref: "#/definitions/seed_choice"}
      - type: object
        additionalProperties: false
        minProperties: 1
        properties:
          "2d": {$ref: "#/definitions/seed_choice"}
          "3d": {$ref: "#/definitions/seed_choice"}
  size_seeds:
    description: >
      the seeds of this size that the analysis runs on: a count n (the first n; 0: none,
      as the paper's 2D N >= 20 000, which have percolation only) or a list of its
      seeds; default all of them
    oneOf:
      - {type: integer, minimum: 0}
      - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 1}}
  range:
    type: array
    minItems: 2
    maxItems: 2
    items: {type: number, exclusiveMinimum: 0}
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
      init:
        description: >
          this system's own initial-state keys over the scene's init section (the paper
          scene: 2D with the O(N) insertion for its 10^5 and
          10^6 discs, 3D as the other scenes)
        type: object
        additionalProperties: false
        minProperties: 1
        properties:
          insertion: {enum: [rsa, relax]}
          compress_steps: {type: integer, minimum: 1}
          hold_steps: {type: integer, minimum: 0}
      aqs:
        description: >
          this system's own strain step and strain range, over the scene's aqs section
          (the paper's 3D and 2D runs differ in both; the stopping rule stays one per scene)
        type: object
        additionalProperties: false
        minProperties: 1
        properties:
          dgamma: {type: number, exclusiveMinimum: 0, maximum: 0.1}
          gamma_max: {type: number, exclusiveMinimum: 0}
      forces:
        description: >
          this system's own force-balance frame spacing, over the scene's forces.every (the
          claims scene: every 20th step in 3D N = 2000, where a solution near the jamming
          strain takes up to a minute, every 10th in 2D), and its own friction
          coefficients (a subset of forces.mu; default all of them), for it and its sizes
        type: object
        additionalProperties: false
        minProperties: 1
        properties:
          every: {type: integer, minimum: 1}
          mu:
            type: array
            minItems: 1
            uniqueItems: true
            items:
              anyOf:
                - {type: number, minimum: 0}
                - {enum: [inf, .inf]}
      sizes:
        description: >
          further system sizes at the same densities and settings, each with its own seeds:
          they run through every per-run stage (AQS, network, series, force balance at
          each forces.mu, in 2D the pebble game and percolation) on their seeds, and
          the claims table compares them with the system's N; the figures draw N only
        type: array
        minItems: 1
        items:
          type: object
          additionalProperties: false
          required: [N, seeds]
          properties:
            N: {type: integer, minimum: 4}
            seeds:
              oneOf:
                - {type: array, minItems: 1, uniqueItems: true, items: {type: integer, minimum: 1}}
                - {type: integer, minimum: 1}
            forces: {$ref: "#/definitions/size_seeds"}
            rigidity: {$ref: "#/definitions/size_seeds"}
            keep_networks:
              type: boolean
              default: true
              description: >
                keep this size's network files (network.h5); false marks them temporary,
                so Snakemake deletes each once every job that reads it (series, pebble
                game, force balance) is done: the sizes with percolation only then keep
                their rigidity file and series (the paper scene's 10^6 discs: ~40 GB of
                network files per run); snakemake --notemp keeps them
