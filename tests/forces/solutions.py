"""What every force-balance test asks of a solution, and the frame most of them solve."""

import numpy as np

from analysis.forces.equilibrium import (
    contact_force_magnitude,
    particle_residuals,
    split,
)
from analysis.io.lammps_dump import import_lammps


def assert_valid(sol, basis, mu, coulomb="exact", rtol=1e-12):
    """Constraints checked with code independent of M: lab-frame sums and lever arms."""
    assert sol.status == "solved", sol.message
    F = sol.F
    assert np.all(np.isfinite(F))
    mean = contact_force_magnitude(F, basis).mean()
    force, torque = particle_residuals(F, basis)
    assert np.abs(force).max() <= rtol * mean * 2
    assert np.abs(torque).max() <= rtol * mean * 2
    fn, ft = split(F, basis)
    assert fn.min() >= -rtol * mean
    if np.isfinite(mu):
        tmag = np.linalg.norm(ft, axis=0)
        if basis.dim == 3 and coulomb == "linear":
            tmag = np.abs(ft).sum(axis=0)           # the diamond |f_theta| + |f_phi| <= mu f_n
        assert np.all(tmag <= mu * fn + 2 * rtol * mean)
    assert sol.rel_residual <= rtol


def last_frame(folder, dim):
    """The last frame of a LAMMPS run of the ``lammps_runs`` fixture (its dumps imported)."""
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim)
    return net.frames[-1]
