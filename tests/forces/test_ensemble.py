"""Ensembles of independent solutions (analysis/forces/ensemble.py): angles between
solutions and the quantities derived from them."""

import numpy as np
import pytest

from analysis.forces.balance import null_space_dimension
from analysis.forces.ensemble import frame_forces, mean_pairwise_angle
from analysis.forces.equilibrium import contact_basis, equilibrium_matrix, pressure_tensor
from tests.forces.solutions import last_frame

INF = float("inf")


def test_ensemble_angles_and_derived_quantities(lammps_runs):
    frame = last_frame(lammps_runs[(3, 1)], 3)
    ff = frame_forces(frame, mu=INF, method="nullspace", solutions=4, seed=3)
    assert ff.status == "solved", ff.message
    assert ff.null_space_dim == null_space_dimension(equilibrium_matrix(contact_basis(frame)))
    assert ff.normal.shape == (4, frame.n_contacts)
    assert 0 < ff.alpha_mean < 90
    per = ff.per_solution
    assert np.all(per["rel_residual"] <= 1e-12)
    assert np.all(per["n_load_bearing"] <= frame.n_contacts)
    np.testing.assert_allclose(per["shear_stress"], -per["pressure_tensor"][:, 0, 2])
    # angles: orthogonal vectors 90 deg, equal vectors 0, random positive -> arccos(3/4)
    assert mean_pairwise_angle(np.eye(3)) == pytest.approx(90)
    rand = np.random.default_rng(0).uniform(size=(20, 20000))
    assert mean_pairwise_angle(rand) == pytest.approx(np.degrees(np.arccos(0.75)), abs=0.3)
