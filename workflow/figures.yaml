# The figures a scene may list under `figures:`, the one table of them.  Per figure: the
# systems it is drawn for, the scene sections it needs besides systems, and what it shows.
# Each figure is results/<scene>/figures/<figure>_<2d|3d>.png with a CSV of its numbers
# (`once: true`: one for the whole scene, its files under `targets`), made by the rule
# figure_<figure> (workflow/rules/) with the caption workflow/report/<figure>.rst;
# docs/results.md's figure table says which paper figure each reproduces.
# What a figure asks of the scene besides its sections (`needs`): `needs_systems` (each
# must be in the scene), `needs_mu` ({forces | backbone: the mu each must include, for
# every system drawn}), `mu_checks` (backbone_in_forces: each backbone mu is a forces mu
# of every system drawn); `per_system`: its further files per system drawn.
# workflow/rules/common.smk (scene_targets) reads all of it; tests/workflow/test_workflow.py
# checks that every figure here has its rule, script and caption.
z_stress:
  systems: [3d, 2d]
  needs: []
  shows: Z and the LAMMPS shear stress against strain
force_strain:
  systems: [3d, 2d]
  needs: [forces]
  shows: Z, BCM shear stress and <f_c> against strain per mu
phase_diagram:
  systems: [3d, 2d]
  needs: [forces]
  shows: jamming, Z = D + 1, DEM and (2D) rigidity-percolation strains against phi
force_distributions:
  systems: [3d, 2d]
  needs: []
  shows: steady-state P(f), theta, theta_b, gamma_g and table1_<dim>.md
  per_system: ["table1_{dim}.md"]
marginal_stability:
  systems: [3d, 2d]
  needs: [forces]
  shows: the exponents in strain and Z windows and the marginal strain (forces with mu = inf)
ensemble:
  systems: [3d, 2d]
  needs: []
  shows: alpha_mean and D_ns against phi
anisotropy:
  systems: [3d, 2d]
  needs: [forces]
  shows: stress (mu = inf) and fabric anisotropy against strain
stress_correlation:
  systems: [3d]
  needs: []
  shows: the contact-stress correlation per plane
methods:
  systems: [3d]
  needs: []
  shows: the paper's null-space method against direct minimisation
percolation:
  systems: [2d]
  needs: [rigidity]
  shows: rigid and rigid + stress percolation against strain and Z, cluster sizes
finite_size:
  systems: [2d]
  needs: [rigidity]
  shows: P(rigid) and P(rigid + stress) against strain per system size, Z_c against N (S11)
backbone:
  systems: [3d, 2d]
  needs: [backbone, forces]
  shows: the load-bearing backbone's size, percolation and Z against strain, its percolation
    strain beside the BCM jamming strain, in 2D its overlap with the over-constrained discs
    (each backbone mu must be in forces.mu; 2D needs rigidity for the overlap)
  mu_checks: [backbone_in_forces]
overlay:
  systems: [2d]
  needs: [rigidity, forces]
  shows: strong forces over rigid and over-constrained discs, one run (forces with mu = inf)
  needs_mu: {forces: [inf]}
force_network:
  systems: [3d]
  needs: [forces, backbone]
  shows: one run's 3D force network before, at and after the jamming strain
  needs_mu: {forces: [inf], backbone: [inf]}
dem:
  systems: [3d, 2d]
  needs: []
  shows: BCM against DEM forces (the frictional DEM validation; runs DEM)
dem_shear:
  systems: [3d, 2d]
  needs: []
  shows: the DEM shear protocol (runs DEM)
accuracy:
  once: true
  systems: [3d]
  needs: [accuracy, forces, rigidity]
  shows: cost against accuracy of every knob (one figure for the sweep)
  targets: [accuracy.png]
  needs_systems: [3d, 2d]
protocol:
  once: true
  systems: [3d, 2d]
  needs: [protocol, forces]
  shows: where shear jamming is found for each contact rule, initial state, strain step and
    stopping rule (one figure for the study)
  targets: [protocol.png]
  needs_mu: {forces: [inf, "1"]}
claims:
  once: true
  systems: [3d, 2d]
  needs: [forces, claims]
  shows: the paper's claims against the runs (claims.csv, claims.md)
  targets: [claims.csv, claims.md]
contact_scan:
  systems: [3d, 2d]
  needs: []
  shows: steady and along-strain Z_all against the contact gap h (rebuilt from positions), the
    gap distribution dZ/dlog h
contact_calibration:
  once: true
  systems: [3d]
  needs: []
  shows: the contact gap h_c* by the pre-registered rule (docs/claims.md), contact_calibration.md/.csv
  targets: [contact_calibration.md]
  needs_systems: [3d]
contact_scales:
  once: true
  systems: [3d, 2d]
  needs: [forces]
  shows: the DEM contacts' overlap under load and the force share of near contacts (gap in
    (1e-5, h_c]), contact_scales.md/.csv
  targets: [contact_scales.md]
