"""The equilibrium matrix M of analysis/forces/equilibrium.py: Newton's third law, the
lab-frame sums and lever arms, and LAMMPS's own forces as a solution."""

import dataclasses

import numpy as np
import pytest

from analysis.forces.ensemble import frame_forces
from analysis.forces.equilibrium import (
    contact_basis,
    equilibrium_matrix,
    particle_residuals,
    pressure_tensor,
)
from analysis.io.lammps_dump import import_lammps
from tests.forces.solutions import last_frame

INF = float("inf")


def _most_jammed_frame(folder, dim):
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim)
    return max(net.frames, key=lambda f: f.attrs["pressure"])


def _cross(a, b):
    if a.shape[-1] == 2:
        return np.array([a[0] * b[1] - a[1] * b[0]])
    return np.cross(a, b)


@pytest.mark.parametrize("dim", [2, 3])
def test_third_law_contact_by_contact_and_whole_packing(lammps_runs, dim):
    """For ANY force vector: each contact's forces and torques on its two particles have
    zero sum and zero net moment (with the branch vector as the lever between centres)."""
    frame = last_frame(lammps_runs[(dim, 1)], dim)
    basis = contact_basis(frame)
    M = equilibrium_matrix(basis)
    R = basis.rows_per_particle
    rng = np.random.default_rng(3)
    F = rng.normal(size=M.shape[1])
    net = (M @ F).reshape(-1, R)
    assert np.abs(net[:, :dim].sum(axis=0)).max() < 1e-11           # no net internal force
    for c in rng.choice(basis.n_contacts, 20, replace=False):
        Fc = np.zeros_like(F)
        Fc[c::basis.n_contacts] = F[c::basis.n_contacts]
        out = (M @ Fc).reshape(-1, R)
        i, j = basis.contacts[c]
        np.testing.assert_allclose(out[i, :dim] + out[j, :dim], 0, atol=1e-14)
        tau_i = out[i, dim:] * basis.radius[i]
        tau_j = out[j, dim:] * basis.radius[j]
        f_ij = out[i, :dim]
        moment = _cross(basis.branch[c], -f_ij)                  # j's force about i's centre
        np.testing.assert_allclose(tau_i + tau_j + moment, 0, atol=1e-13)
    # the paper's lever R_i instead of R_i - delta/2 breaks this by delta n x f_t
    c = 0
    delta = basis.radius[basis.contacts[c]].sum() - np.linalg.norm(basis.branch[c])
    assert delta > 0

@pytest.mark.parametrize("dim", [2, 3])
def test_matrix_agrees_with_lab_frame_sums_and_sign_convention(lammps_runs, dim):
    frame = last_frame(lammps_runs[(dim, 1)], dim)
    basis = contact_basis(frame)
    M = equilibrium_matrix(basis)
    F = np.random.default_rng(0).normal(size=M.shape[1])
    force, torque = particle_residuals(F, basis)
    out = (M @ F).reshape(frame.n_particles, -1)
    np.testing.assert_allclose(out[:, :dim], force, atol=1e-13)
    np.testing.assert_allclose(out[:, dim:], torque, atol=1e-13)
    # a positive normal force pushes i away from j (-n) and j along +n
    only_n = np.zeros_like(F)
    only_n[0] = 1.0
    i, j = basis.contacts[0]
    out = (M @ only_n).reshape(frame.n_particles, -1)
    np.testing.assert_allclose(out[i, :dim], -basis.normal[0], atol=1e-15)
    np.testing.assert_allclose(out[j, :dim], basis.normal[0], atol=1e-15)
    # local bases are orthonormal and right-handed
    T = np.concatenate([basis.normal[None], basis.tangents])
    np.testing.assert_allclose(np.einsum("acd,bcd->cab", T, T), np.broadcast_to(np.eye(dim), (basis.n_contacts, dim, dim)), atol=1e-14)
    if dim == 3:
        np.testing.assert_allclose(np.cross(basis.normal, T[1]), T[2], atol=1e-14)

@pytest.mark.parametrize("dim", [2, 3])
def test_lammps_forces_are_a_solution_and_give_lammps_pressure(lammps_runs, dim):
    """The harmonic forces of the LAMMPS run as the initial guess (mu = inf): they balance
    to the minimiser's tolerance, so the projection returns them, and the stress of the
    solution is LAMMPS's pressure tensor (sign conventions end to end)."""
    frame = _most_jammed_frame(lammps_runs[(dim, 1)], dim)
    d = frame.radius[frame.contacts].sum(axis=1)
    r = np.linalg.norm(frame.branch, axis=1)
    frame = dataclasses.replace(frame, force_normal=(d - r) / d**2,
                                force_tangential=np.zeros_like(frame.branch))
    ff = frame_forces(frame, mu=INF, solutions=1, guess="network")
    assert ff.status == "solved", ff.message
    P = ff.per_solution["pressure_tensor"][0]
    lammps = frame.attrs["pressure_tensor"]
    np.testing.assert_allclose(P, lammps, rtol=1e-6, atol=1e-8 * np.abs(lammps).max())
    np.testing.assert_allclose(ff.normal[0], frame.force_normal, atol=1e-6 * frame.force_normal.max())
