"""Force and torque balance (analysis/forces/balance.py, ForceBalance): known self-stresses,
clusters that carry no force, crystals, scale and friction extremes, rattlers, hard
cases, frictionless packings."""

import numpy as np
import pytest

from analysis.forces.balance import ForceBalance, null_space_dimension, random_guess
from analysis.forces.ensemble import frame_forces
from analysis.forces.equilibrium import (
    contact_basis,
    contact_force_magnitude,
    equilibrium_matrix,
    force_on_i,
    particle_residuals,
    pressure_tensor,
    split,
)
from analysis.io.lammps_dump import import_lammps
from analysis.io.network import read_network
from tests.conftest import ROOT
from tests.forces.solutions import assert_valid, last_frame
from tests.networks import fcc_lattice, pair, ring, triangular_lattice, zigzag_chain

INF = float("inf")


def test_two_particles_only_zero_force_is_balanced():
    for method in ("dual", "cone", "cvxpy", "nullspace", "direct"):
        basis = contact_basis(pair())
        sol = ForceBalance(basis, mu=1.0, method=method).solve(random_guess(basis, 1.0, np.random.default_rng(0)))
        assert sol.status == "unjammed", (method, sol.message)
        assert np.all(sol.F == 0)
    assert null_space_dimension(equilibrium_matrix(contact_basis(pair(3)))) == 0

@pytest.mark.parametrize("theta_deg", [0.0, 20.0, 35.0])
def test_wrapping_zigzag_chain_has_its_known_self_stress(theta_deg):
    """A periodic frictional chain with one self-stress: equal forces along x at every
    contact, |f_t| / f_n = tan(theta); admissible only for mu >= tan(theta)."""
    theta = np.radians(theta_deg)
    basis = contact_basis(zigzag_chain(8, theta))
    assert basis.n_contacts == 8
    assert null_space_dimension(equilibrium_matrix(basis)) == 1
    need = np.tan(theta)
    for method in ("dual", "cone", "cvxpy", "nullspace"):
        rng = np.random.default_rng(int(theta_deg))
        for mu in ([0.9 * need] if need > 0 else []) + [1.1 * need + 1e-3, INF]:
            sol = ForceBalance(basis, mu=mu, method=method).solve(random_guess(basis, mu, rng))
            if mu < need:
                assert sol.status == "unjammed", (method, mu, sol.message)
                continue
            assert_valid(sol, basis, mu)
            fn, ft = split(sol.F, basis)
            np.testing.assert_allclose(np.abs(ft[0]), need * fn, atol=1e-12 * fn.mean())
            np.testing.assert_allclose(fn, fn.mean(), rtol=1e-10)
            f_lab = force_on_i(sol.F, basis)
            np.testing.assert_allclose(f_lab[:, 1], 0, atol=1e-12 * fn.mean())   # along x

def test_no_solution_at_mu_01_but_one_at_mu_1():
    basis = contact_basis(zigzag_chain(8, np.radians(20)))      # needs mu >= tan 20 = 0.364
    guess = random_guess(basis, 1.0, np.random.default_rng(0))
    assert ForceBalance(basis, mu=0.1).solve(guess).status == "unjammed"
    assert_valid(ForceBalance(basis, mu=1.0).solve(guess), basis, 1.0)

@pytest.mark.filterwarnings("error::RuntimeWarning")
@pytest.mark.parametrize("frame", [ring(3), ring(8), pair()], ids=["triangle", "ring8", "pair"])
def test_clusters_that_do_not_wrap_the_box_carry_no_force(frame):
    """Virial theorem: for a balanced cluster that does not wrap the box,
    sum_c f_n |b| = sum_i x_i . F_i = 0, so repulsive forces vanish at any mu.  The
    paper's direct minimisation reaches that exact minimum too (its L-BFGS-B steps past
    it are not finite: no warning, no numerical failure)."""
    basis = contact_basis(frame)
    for method in ("dual", "cone", "nullspace", "direct"):
        sol = ForceBalance(basis, mu=10.0, method=method).solve(random_guess(basis, 10.0, np.random.default_rng(1)))
        assert sol.status == "unjammed", (method, sol.message)
        assert sol.F is None or np.all(sol.F == 0)

@pytest.mark.parametrize("frame", [triangular_lattice(), fcc_lattice()], ids=["triangular", "fcc"])
@pytest.mark.parametrize("method", ["dual", "cone", "cvxpy", "nullspace", "direct"])
def test_crystals_under_isotropic_compression(frame, method):
    basis = contact_basis(frame)
    uniform = np.concatenate([np.ones(basis.n_contacts), np.zeros((basis.dim - 1) * basis.n_contacts)])
    # the uniform normal-force solution balances exactly ...
    force, torque = particle_residuals(uniform, basis)
    assert np.abs(force).max() < 1e-13 and np.abs(torque).max() < 1e-13
    for mu in (INF, 0.5):
        fb = ForceBalance(basis, mu=mu, method=method)
        # ... so it is its own projection
        if method in ("cone", "dual", "cvxpy"):
            sol = fb.solve(uniform)
            np.testing.assert_allclose(sol.F, uniform, atol=1e-8)
        sol = fb.solve(random_guess(basis, mu, np.random.default_rng(2)))
        assert_valid(sol, basis, mu)
        P = pressure_tensor(sol.F, basis, frame.volume)
        np.testing.assert_allclose(P, P.T, atol=1e-12 * np.abs(P).max())   # torque balance

@pytest.mark.parametrize("scale", [1e-8, 1e8])
def test_force_scale_does_not_matter(lammps_runs, scale):
    frame = last_frame(lammps_runs[(3, 1)], 3)
    basis = contact_basis(frame)
    guess = random_guess(basis, 1.0, np.random.default_rng(4))
    fb = ForceBalance(basis, mu=1.0)
    one, scaled = fb.solve(guess), fb.solve(scale * guess)
    assert one.status == scaled.status
    if one.status == "solved":
        assert_valid(scaled, basis, 1.0)
        np.testing.assert_allclose(scaled.F, scale * one.F, rtol=0, atol=1e-9 * scale)

@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("mu", [1e-3, 1e6])
def test_extreme_friction_coefficients(lammps_runs, dim, mu):
    frame = last_frame(lammps_runs[(dim, 1)], dim)
    basis = contact_basis(frame)
    for method in ("dual", "cone", "nullspace"):
        sol = ForceBalance(basis, mu=mu, method=method).solve(random_guess(basis, mu, np.random.default_rng(6)))
        assert sol.status in ("solved", "unjammed", "numerical-failure"), sol.status
        if sol.status == "solved":
            assert_valid(sol, basis, mu)
        elif sol.status == "unjammed":
            assert np.all(sol.F == 0)
        else:
            assert sol.F is None and sol.message

def test_rattlers_dangling_contacts_and_disconnected_clusters():
    """A self-stressed wrapping chain, a separate pair and a disc dangling on the chain."""
    from tests.networks import network_frame
    chain = zigzag_chain(8, np.radians(20))
    extra = np.array([[2.0, 2.0], [2.99, 2.0]])                 # a pair far away
    top = chain.position[1] + [0.0, 0.99]                       # dangling on one chain disc
    frame = network_frame(np.vstack([chain.position, extra, top]), 0.5, chain.box_lengths)
    basis = contact_basis(frame)
    for method in ("dual", "cone", "nullspace"):
        sol = ForceBalance(basis, mu=1.0, method=method).solve(random_guess(basis, 1.0, np.random.default_rng(0)))
        assert_valid(sol, basis, 1.0)
        mag = contact_force_magnitude(sol.F, basis)
        in_chain = np.all(basis.contacts < 8, axis=1)
        assert np.all(mag[~in_chain] == 0) and np.all(mag[in_chain] > 0)

def test_nearly_collinear_chain_is_unjammed_without_nan():
    from tests.networks import network_frame
    x = np.array([[10.0, 10.0], [10.99, 10.0 + 1e-7], [11.98, 10.0]])
    basis = contact_basis(network_frame(x, 0.5, [30.0, 30.0]))
    for method in ("dual", "cone", "nullspace", "direct"):
        sol = ForceBalance(basis, mu=INF, method=method).solve(random_guess(basis, INF, np.random.default_rng(1)))
        assert sol.status in ("unjammed", "numerical-failure"), (method, sol.status)
        assert sol.F is None or np.all(np.isfinite(sol.F))

def test_hard_case_from_the_accuracy_sweep_is_solved():
    """A real steady-state network (3D N = 256, phi 0.62, strain 0.45, mu = 1: tests/data)
    on which the dual's L-BFGS stalls at |M F| ~ 2e-3 after 20 000 iterations; the
    interior-point fallback solves it, and the solution is balanced and admissible."""
    frame = read_network(ROOT / "tests/data/hard_mu1_3d.h5").frames[0]
    ff = frame_forces(frame, mu=1.0, method="dual", seed=[2, 225])
    assert ff.status == "solved" and "cone fallback" in ff.messages[0]
    assert ff.per_solution["rel_residual"].max() <= 1e-12
    fn, ft = ff.normal[0], np.linalg.norm(ff.tangential[0], axis=1)
    scale = ff.per_solution["mean_force"][0]
    assert fn.min() >= -1e-12 * scale and np.all(ft <= fn + 1e-12 * scale)
    cone = frame_forces(frame, mu=1.0, method="cone", seed=[2, 225])
    assert cone.status == "solved"

@pytest.mark.parametrize("make", [triangular_lattice, fcc_lattice])
@pytest.mark.parametrize("method", ["dual", "cone", "cvxpy", "nullspace", "direct"])
def test_frictionless_crystal_balances_with_normal_forces_only(make, method):
    """mu = 0: a compressed crystal balances with f_n >= 0 and no tangential force, by
    every method, to machine precision."""
    r = frame_forces(make(), mu=0.0, method=method)
    assert r.status == "solved"
    assert np.abs(r.tangential).max() == 0.0 and r.normal.min() >= 0.0 and r.normal.mean() > 0
    assert r.per_solution["rel_residual"].max() < 1e-9

def test_frictionless_balance_agrees_with_the_frictionless_minimiser(tmp_path):
    """The AQS packings are frictionless soft spheres, so LAMMPS's own minimiser is an
    independent judge of frictionless jamming. At 3D phi = 0.63 (below phi_J ~ 0.64,
    N = 80), the frames it leaves at a finite energy are jammed and the others have zero
    energy (~1e-15). BCM at mu = 0 must find a solution exactly in the first kind, and the
    backbone must be non-empty exactly there. At mu = inf, every frame has a solution."""
    from analysis.forces.backbone import backbone
    from tests.conftest import aqs_run
    d = aqs_run(tmp_path, 3, 80, 0.63, 1)
    net = import_lammps(d / "atoms.dump", d / "contacts.dump", d / "steps.txt", 3)
    jammed, unjammed = [], []
    for f in net.frames:
        frictionless = frame_forces(f, mu=0.0)
        (jammed if f.energy > 1e-10 else unjammed).append(f)
        assert (frictionless.status == "solved") == (f.energy > 1e-10), (f.strain, f.energy, frictionless.status)
        assert (backbone(f, mu=0.0).contact.sum() > 0) == (f.energy > 1e-10)
    assert jammed and unjammed
    assert all(frame_forces(f, mu=float("inf")).status == "solved" for f in unjammed)

def test_frictionless_packing_compressed_above_phi_j_is_jammed_at_mu_0(tmp_path):
    """3D phi = 0.70 > phi_J: the quenched packing is jammed without friction, and its
    load-bearing contacts are at least isostatic for frictionless spheres (Z >= 2D)."""
    from tests.conftest import aqs_run
    d = aqs_run(tmp_path, 3, 64, 0.70, 1, dgamma=0.05, gamma_max=0.05)
    frame = import_lammps(d / "atoms.dump", d / "contacts.dump", d / "steps.txt", 3).frames[0]
    for method in ("dual", "cone"):
        r = frame_forces(frame, mu=0.0, method=method)
        assert r.status == "solved" and np.abs(r.tangential).max() == 0.0
        assert r.per_solution["z_load_bearing"].min() >= 6.0
