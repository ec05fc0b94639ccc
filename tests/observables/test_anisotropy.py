"""On inputs with known answers: stress and fabric anisotropies (forces.equilibrium, observables.contacts)."""

import numpy as np
import pytest

from analysis.forces.equilibrium import stress_anisotropy
from analysis.observables.contacts import fabric_anisotropy
from tests.networks import fcc_lattice, triangular_lattice

# --- anisotropies -------------------------------------------------------------------------------

def test_stress_anisotropy_isotropic_and_uniaxial():
    assert stress_anisotropy(np.eye(3)) == pytest.approx(0.0, abs=1e-15)
    assert stress_anisotropy(np.diag([1.0, 0.0, 0.0])) == pytest.approx(1.0)
    assert stress_anisotropy(np.diag([2.0, 1.0])) == pytest.approx(-1 / 3)   # 2D, as printed
    R = np.linalg.qr(np.random.default_rng(0).normal(size=(3, 3)))[0]     # rotation invariant
    P = np.diag([3.0, 2.0, 1.0])
    assert stress_anisotropy(R @ P @ R.T) == pytest.approx(stress_anisotropy(P))


def test_fabric_anisotropy_of_crystals_and_a_chain():
    assert fabric_anisotropy(triangular_lattice(6, 6).branch) == pytest.approx(0.0, abs=1e-12)
    assert fabric_anisotropy(fcc_lattice(3).branch) == pytest.approx(0.0, abs=1e-12)
    assert fabric_anisotropy(np.array([[1.0, 0.0], [-2.0, 0.0]])) == pytest.approx(1.0)
    assert np.isnan(fabric_anisotropy(np.empty((0, 3))))
