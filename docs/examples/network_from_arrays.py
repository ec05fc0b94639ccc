"""A contact network made by hand (no LAMMPS): build it from arrays, write the network
file, solve force balance with friction, play the pebble game, read the results back.

    python docs/examples/network_from_arrays.py [OUTPUT_DIR]

The packing: 8 x 8 discs on a triangular lattice, slightly compressed (radius 0.505 at
spacing 1) and jiggled, in a box sheared by one lattice spacing (Lees-Edwards tilt 1).
Every disc touches six others, so the network is rigid and over-constrained.
"""

import sys
from pathlib import Path

import numpy as np

from analysis.forces import frame_forces
from analysis.io import (
                         make_network,
                         minimum_image,
                         network_frame,
                         read_forces,
                         read_network,
                         read_rigidity,
                         write_forces,
                         write_network,
                         write_rigidity,
)
from analysis.rigidity import rigidity, sliding_contacts

out = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
out.mkdir(parents=True, exist_ok=True)

# --- your data: positions, radii, the box, and which pairs touch ---------------------
nx, ny, mu = 8, 8, 0.5
i, j = np.meshgrid(np.arange(nx), np.arange(ny))
position = np.column_stack([(i + 0.5 * (j % 2)).ravel(), (j * np.sqrt(3) / 2).ravel()])
position += np.random.default_rng(7).uniform(-0.002, 0.002, position.shape)
radius = np.full(len(position), 0.505)
box_lengths, box_tilt = [nx, ny * np.sqrt(3) / 2], 1.0
a, b = np.triu_indices(len(position), 1)        # your contact list (here: pairs closer than 1.02)
close = np.linalg.norm(minimum_image(position[b] - position[a], box_lengths, box_tilt), axis=1) < 1.02
pairs = np.column_stack([a[close], b[close]])

# --- the network file: branch vectors are the minimum image when not given -----------
frame = network_frame(position, radius, box_lengths, box_tilt, contacts=pairs,
                      strain=box_tilt / box_lengths[1])
write_network(out / "network.h5", make_network([frame], source="docs/examples/network_from_arrays.py"))
frame = read_network(out / "network.h5").frames[0]

# --- force balance: 4 independent solutions with Coulomb friction mu -----------------
forces = frame_forces(frame, mu=mu, solutions=4, seed=1)
write_forces(out / "forces.h5", 2, [(0, frame.strain, frame.contacts, forces)],
             {"network": str(out / "network.h5"), "mu": mu, "method": "dual", "solutions": 4})

# --- rigidity: sliding contacts (|f_t| = mu f_n) constrain one direction only ---------
sliding = sliding_contacts(forces.normal[0], forces.tangential[0], mu)
rig = rigidity(frame, sliding)
write_rigidity(out / "rigidity.h5", [(0, frame.strain, frame.contacts, rig, sliding)],
               {"network": str(out / "network.h5"), "forces": str(out / "forces.h5"), "mu": mu})

# --- read the results back -------------------------------------------------------------
f = read_forces(out / "forces.h5").frames[0]
r = read_rigidity(out / "rigidity.h5").frames[0]
print(f"{frame.n_particles} discs, {frame.n_contacts} contacts (Z = {2 * frame.n_contacts / frame.n_particles:g})")
print(f"forces: {f.status}, {len(f.normal)} solutions, "
      f"max relative residual {f.attrs['rel_residual']:.1e}, mean |f| {np.mean(f.mean_force):.4g}")
print(f"rigidity: {r.attrs['n_clusters']} rigid cluster(s), largest {r.attrs['largest_cluster']} discs, "
      f"{r.attrs['n_redundant']} redundant bonds, percolates: {r.attrs['percolates_rigid_all']}")
