"""The admissible sets of analysis/forces/friction.py: the Coulomb cone, its linearisation
and the projection onto them."""

import dataclasses

import numpy as np
import pytest

from analysis.forces.balance import ForceBalance, random_guess
from analysis.forces.equilibrium import ForceInputError, contact_basis, force_on_i, from_lab, split
from analysis.forces.friction import Friction
from tests.forces.solutions import assert_valid, last_frame
from tests.networks import fcc_lattice, pair


def test_friction_sets_and_projection():
    rng = np.random.default_rng(0)
    f = rng.normal(size=(1000, 3))
    fr = Friction(3, 0.7)
    from analysis.forces.friction import project_cone
    p = project_cone(f, 0.7)
    assert np.all(fr.distance(p) < 1e-12)
    np.testing.assert_allclose(np.linalg.norm(f - p, axis=1), fr.distance(f), atol=1e-12)
    # the projection is the closest point: no random admissible point is closer
    for k in range(20):
        q = p[k] + 0.01 * rng.normal(size=(200, 3))
        ok = fr.distance(q) == 0
        assert np.all(np.linalg.norm(q[ok] - f[k], axis=1) >= np.linalg.norm(p[k] - f[k]) - 1e-12)
    with pytest.raises(ValueError):
        Friction(2, -0.5)
    # mu = 0: the projection onto the ray f_t = 0, f_n >= 0, and its distance
    for dim in (2, 3):
        g = rng.normal(size=(500, dim))
        p0 = project_cone(g, 0.0)
        np.testing.assert_array_equal(p0[:, 0], np.maximum(g[:, 0], 0.0))
        assert np.all(p0[:, 1:] == 0.0)
        np.testing.assert_allclose(Friction(dim, 0.0).distance(g), np.linalg.norm(g - p0, axis=1), atol=1e-12)
    # lab-frame round trip of the network format's force datasets
    basis = contact_basis(fcc_lattice(2))
    F = rng.normal(size=3 * basis.n_contacts)
    fn, _ = split(F, basis)
    ft_lab = force_on_i(F, basis) + fn[:, None] * basis.normal
    np.testing.assert_allclose(from_lab(fn, ft_lab, basis), F, atol=1e-13)
    with pytest.raises(ForceInputError):
        contact_basis(dataclasses.replace(pair(), contacts=np.zeros((0, 2), np.int64), branch=np.zeros((0, 2))))

def test_linearised_coulomb_is_inside_the_exact_cone(lammps_runs):
    frame = last_frame(lammps_runs[(3, 1)], 3)
    basis = contact_basis(frame)
    guess = random_guess(basis, 1.0, np.random.default_rng(1))
    lin = ForceBalance(basis, mu=1.0, method="cone", coulomb="linear").solve(guess)
    exact = ForceBalance(basis, mu=1.0, method="cone", coulomb="exact").solve(guess)
    with pytest.raises(ValueError, match="linear"):
        ForceBalance(basis, mu=1.0, method="dual", coulomb="linear")
    if exact.status == "solved":
        assert_valid(lin, basis, 1.0, coulomb="linear")
        assert_valid(lin, basis, 1.0, coulomb="exact")        # the diamond is inside the circle
        # the exact cone is the larger set: its projection is at least as close to the guess
        assert np.linalg.norm(exact.F - guess) <= np.linalg.norm(lin.F - guess) + 1e-9
