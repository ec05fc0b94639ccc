"""Force and torque balance: the matrix M, the three methods, statuses, hard cases."""

import dataclasses
from types import SimpleNamespace

import h5py
import numpy as np
import pytest
import yaml

from analysis.forces.balance import ForceBalance, null_space_dimension, random_guess
from analysis.forces.ensemble import frame_forces, mean_pairwise_angle
from analysis.forces.equilibrium import (
    ForceInputError,
    contact_basis,
    contact_force_magnitude,
    equilibrium_matrix,
    force_on_i,
    from_lab,
    particle_residuals,
    pressure_tensor,
    split,
)
from analysis.forces.friction import Friction
from analysis.io.checks import OptionError
from analysis.io.force_file import read_forces
from analysis.io.lammps_dump import import_lammps
from analysis.io.network import Network, NetworkFormatError, read_network, write_network
from tests.conftest import ROOT, run_cli
from tests.forces.solutions import assert_valid
from tests.networks import fcc_lattice, pair, ring, triangular_lattice, zigzag_chain

INF = float("inf")


def _last_frame(folder, dim):
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim)
    return net.frames[-1]


def _most_jammed_frame(folder, dim):
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim)
    return max(net.frames, key=lambda f: f.attrs["pressure"])


def _cross(a, b):
    if a.shape[-1] == 2:
        return np.array([a[0] * b[1] - a[1] * b[0]])
    return np.cross(a, b)


# ------------------------------------------------------------------ the matrix M

@pytest.mark.parametrize("dim", [2, 3])
def test_third_law_contact_by_contact_and_whole_packing(lammps_runs, dim):
    """For ANY force vector: each contact's forces and torques on its two particles have
    zero sum and zero net moment (with the branch vector as the lever between centres)."""
    frame = _last_frame(lammps_runs[(dim, 1)], dim)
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
    frame = _last_frame(lammps_runs[(dim, 1)], dim)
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


# ------------------------------------------------------------------ networks with known answers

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


# ------------------------------------------------------------------ methods on real networks

@pytest.mark.parametrize("dim", [2, 3])
def test_methods_agree_and_satisfy_each_others_constraints(lammps_runs, dim):
    frame = _last_frame(lammps_runs[(dim, 1)], dim)
    basis = contact_basis(frame)
    for mu in (INF, 1.0):
        guess = random_guess(basis, mu, np.random.default_rng(5))
        sols = {m: ForceBalance(basis, mu=mu, method=m).solve(guess) for m in ("dual", "cone", "nullspace", "direct")}
        statuses = {m: s.status for m, s in sols.items()}
        assert len(set(statuses.values())) == 1, statuses
        if statuses["cone"] == "solved":
            for s in sols.values():
                assert_valid(s, basis, mu)


def test_cone_method_is_the_projection_cvxpy_finds(lammps_runs):
    """Our Clarabel model against an independent cvxpy model of the same problem."""
    cp = pytest.importorskip("cvxpy")
    frame = _last_frame(lammps_runs[(3, 1)], 3)
    basis = contact_basis(frame)
    C = basis.n_contacts
    guess = random_guess(basis, 1.0, np.random.default_rng(9))
    ours = ForceBalance(basis, mu=1.0).solve(guess)
    assert ours.status == "solved"
    f = cp.Variable(3 * C)
    M = equilibrium_matrix(basis)
    prob = cp.Problem(cp.Minimize(cp.sum_squares(f - guess)),
                      [M @ f == 0, cp.SOC(f[:C], cp.vstack([f[C:2 * C], f[2 * C:]]), axis=0)])
    prob.solve(solver=cp.CLARABEL)
    np.testing.assert_allclose(ours.F, f.value, atol=1e-5 * np.abs(guess).max())
    dual = ForceBalance(basis, mu=1.0, method="dual").solve(guess)
    np.testing.assert_allclose(dual.F, f.value, atol=1e-5 * np.abs(guess).max())


def test_linearised_coulomb_is_inside_the_exact_cone(lammps_runs):
    frame = _last_frame(lammps_runs[(3, 1)], 3)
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


# ------------------------------------------------------------------ hard cases

@pytest.mark.parametrize("scale", [1e-8, 1e8])
def test_force_scale_does_not_matter(lammps_runs, scale):
    frame = _last_frame(lammps_runs[(3, 1)], 3)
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
    frame = _last_frame(lammps_runs[(dim, 1)], dim)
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


# ------------------------------------------------------------------ ensembles

def test_ensemble_angles_and_derived_quantities(lammps_runs):
    frame = _last_frame(lammps_runs[(3, 1)], 3)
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


# ------------------------------------------------------------------ command line and bad input

def test_cli_writes_solutions_and_statuses(lammps_runs, tmp_path):
    folder = lammps_runs[(2, 1)]
    net = tmp_path / "net.h5"
    assert run_cli("import-lammps", folder / "atoms.dump", folder / "contacts.dump", "-o", net).returncode == 0
    out = tmp_path / "forces.h5"
    r = run_cli("forces", net, "-o", out, "--mu", "1", "--solutions", "3", "--frames", "0,-1")
    assert r.returncode == 0, r.stderr
    result = read_forces(out)
    attrs, frames = result.attrs, result.frames
    assert attrs["mu"] == 1.0 and len(frames) == 2
    from analysis.io.force_file import PER_SOLUTION, ForceFrame
    for f in frames:
        # a typed frame: every dataset the file format names is an attribute of its shape
        assert isinstance(f, ForceFrame) and f.status == f.attrs["status"] in ("solved", "unjammed")
        assert len(f.statuses) == 3 and f.contacts.shape[1] == 2
        S = f.normal.shape[0]
        assert f.tangential.shape == (S, len(f.contacts), 2) and f.pressure_tensor.shape == (S, 2, 2)
        assert all(getattr(f, name).shape == (S,) for name in PER_SOLUTION)
        if f.status == "solved":
            assert S == 3 and f.attrs["rel_residual"] <= 1e-12
    with h5py.File(out) as h5:
        assert h5["frames/1/forces/tangential"].shape[2] == 2
    from analysis.observables.force_series import force_series
    fs = force_series(out)
    for k, f in enumerate(frames):
        if f.attrs["status"] == "solved":
            assert fs["mean_force"][k] == pytest.approx(f.mean_force.mean()) and fs["solved"][k] == 1
        else:                                   # unjammed: only F = 0 balances
            assert fs["mean_force"][k] == 0 and fs["shear_stress"][k] == 0
    # a force-series table written and read back keeps its own columns, values exactly
    # (write_csv raised KeyError 'z' on a table without the strain-series columns)
    from analysis.io.table import read_table
    fs.write_csv(tmp_path / "force_series.csv")
    back = read_table(tmp_path / "force_series.csv")
    assert back.names == fs.names and "z" not in back
    for name in fs.names:
        np.testing.assert_array_equal(back[name], fs[name])


def _write(tmp_path, frame, dim):
    path = tmp_path / "bad.h5"
    write_network(path, Network(dim=dim, frames=[frame]))
    return path


def test_bad_input_is_named_and_leaves_no_output(tmp_path):
    empty = dataclasses.replace(pair(), contacts=np.zeros((0, 2), np.int64), branch=np.zeros((0, 2)))
    frame = pair()
    same = dataclasses.replace(frame, position=np.array([frame.position[0]] * 2), branch=np.zeros((1, 2)))
    # no contacts at all (a dilute state) is not bad input: only F = 0, unjammed
    r = run_cli("forces", _write(tmp_path, empty, 2), "-o", tmp_path / "empty.h5", "--solutions", "2")
    assert r.returncode == 0, r.stderr
    frames = read_forces(tmp_path / "empty.h5").frames
    assert frames[0].attrs["status"] == "unjammed" and frames[0].normal.shape == (2, 0)
    # a zero-length branch: the writer refuses it, a file written elsewhere is refused on read
    with pytest.raises(NetworkFormatError, match="'branch' is zero"):
        _write(tmp_path, same, 2)
    for bad, expect in ((same, "'branch' is zero"),):
        path = _write(tmp_path, frame, 2)
        with h5py.File(path, "r+") as h5:
            h5["frames/0/position"][...] = bad.position
            h5["frames/0/branch"][...] = bad.branch
        out = tmp_path / "forces.h5"
        r = run_cli("forces", path, "-o", out)
        assert r.returncode == 2 and expect in r.stderr and "/frames/0" in r.stderr, r.stderr
        assert not out.exists() and not list(tmp_path.glob(".forces.h5*"))
    # radii that do not match the branch (not overlapping): rejected by the network reader
    path = tmp_path / "radii.h5"
    with h5py.File(_write(tmp_path, pair(), 2), "r") as src, h5py.File(path, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v
        src.copy("frames", dst)
        dst["frames/0/radius"][...] = [0.1, 0.1]
    r = run_cli("forces", path, "-o", tmp_path / "f.h5")
    assert r.returncode == 2 and "radius" in r.stderr.lower() or "r_i + r_j" in r.stderr, r.stderr
    r = run_cli("forces", path, "-o", tmp_path / "f.h5", "--mu", "-1")
    assert r.returncode == 2 and "--mu" in r.stderr
    # a steady-state selection that keeps no frame is named, and writes nothing
    r = run_cli("forces", _write(tmp_path, pair(), 2), "-o", tmp_path / "ss.h5", "--strain-min", "0.5")
    assert r.returncode == 2 and "--strain-min 0.5" in r.stderr and not (tmp_path / "ss.h5").exists()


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


def test_a_dual_that_does_not_converge_is_never_read_as_unjammed():
    """On the hard network another guess leaves the dual at its iteration limit with
    max |M F| ~ 1e-3; polished, that F collapsed to zero and was reported `unjammed`
    (a jammed network: cone solves it).  Not converged is a failure, and the fallback
    solves it."""
    frame = read_network(ROOT / "tests/data/hard_mu1_3d.h5").frames[0]
    basis = contact_basis(frame)
    guess = random_guess(basis, 1.0, np.random.default_rng(1))
    sol = ForceBalance(basis, mu=1.0, method="dual").solve(guess)
    assert sol.status == "solved" and "iteration limit" in sol.message and "cone fallback" in sol.message
    assert_valid(sol, basis, 1.0)


@pytest.mark.parametrize("mu", [1.0, INF])
def test_cvxpy_model_is_the_same_projection_on_the_hard_case(mu):
    """The readable cvxpy model and our Clarabel model: the projection is unique (a
    strictly convex objective), so both reach one status and one F.  (The dual on this
    network stalls and falls back to cone: see the test above; on the crystals all three
    return the uniform solution as its own projection.)"""
    frame = read_network(ROOT / "tests/data/hard_mu1_3d.h5").frames[0]
    basis = contact_basis(frame)
    guess = random_guess(basis, mu, np.random.default_rng(225))
    methods = ("cvxpy", "cone")
    sols = {m: ForceBalance(basis, mu=mu, method=m).solve(guess) for m in methods}
    assert {s.status for s in sols.values()} == {"solved"}, {m: s.message for m, s in sols.items()}
    for s in sols.values():
        assert_valid(s, basis, mu)
    scale = np.abs(guess).max()
    for m in methods[1:]:
        np.testing.assert_allclose(sols["cvxpy"].F, sols[m].F, atol=1e-6 * scale)


# ------------------------------------------------------------------ warm starts

@pytest.mark.parametrize("dim, mu", [(2, 1.0), (3, 1.0), (3, float("inf"))])
def test_dual_warm_started_from_the_previous_frame_finds_the_same_projection(lammps_runs, dim, mu):
    """Consecutive AQS frames, both jammed, the second with contacts lost and gained: the
    dual started from the first frame's multipliers converges to the same F as from zero
    (the projection is unique), and both polish to an admissible balanced solution."""
    from analysis.forces.friction import contact_norm_mean
    from analysis.forces.methods.dual import solve_dual
    from analysis.forces.polish import polish

    folder = lammps_runs[(dim, 1)]
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim)
    friction = Friction(dim, mu)
    rng = np.random.default_rng(11)
    pairs = [
        (a, b) for a, b in zip(net.frames, net.frames[1:])
        if {tuple(p) for p in a.contacts.tolist()} - {tuple(p) for p in b.contacts.tolist()}
        and {tuple(p) for p in b.contacts.tolist()} - {tuple(p) for p in a.contacts.tolist()}]
    tested = 0
    for a, b in pairs:
        ba, bb = contact_basis(a), contact_basis(b)
        Ma, Mb = equilibrium_matrix(ba), equilibrium_matrix(bb)
        F0a = random_guess(ba, mu, rng)
        Fa, _, _, state, lam = solve_dual(Ma, F0a, friction, ba.n_contacts)
        if state != "converged" or contact_norm_mean(Fa, dim, ba.n_contacts) < 1e-3:
            continue                                   # the first frame must carry force
        # the second frame's guess: the first's on the contacts both have, fresh on the new
        index = {tuple(p): k for k, p in enumerate(a.contacts.tolist())}
        F0b = random_guess(bb, mu, rng).reshape(dim, -1)
        for k, p in enumerate(b.contacts.tolist()):
            if tuple(p) in index:
                F0b[:, k] = F0a.reshape(dim, -1)[:, index[tuple(p)]]
        F0b = F0b.ravel()
        cold = solve_dual(Mb, F0b, friction, bb.n_contacts)
        warm = solve_dual(Mb, F0b, friction, bb.n_contacts, lam0=lam)
        assert cold[3] == warm[3] == "converged"
        scale = contact_norm_mean(F0b, dim, bb.n_contacts)
        if contact_norm_mean(cold[0], dim, bb.n_contacts) < 1e-3 * scale:
            continue                                   # the second must carry force too
        np.testing.assert_allclose(warm[0], cold[0], atol=1e-6 * scale)
        for F in (cold[0], warm[0]):
            Fp, res, _, ok, note = polish(F, Mb, bb, friction, 1.0)
            mean = contact_norm_mean(Fp, dim, bb.n_contacts)
            sol = SimpleNamespace(status="solved", message=note, F=Fp, rel_residual=res / mean)
            assert ok, note
            assert_valid(sol, bb, mu)
        tested += 1
        if tested == 2:
            break
    assert tested >= 1, f"no pair of consecutive jammed frames with contacts lost and gained ({len(pairs)} pairs)"


# ------------------------------------------------------------------ the AMG preconditioner

@pytest.mark.parametrize("mu", [1.0, float("inf")])
def test_amg_preconditioned_dual_finds_the_same_projection(lammps_runs, mu):
    """The preconditioner changes the path, not the answer: on real 2D AQS frames (rattlers:
    empty rows of M) the AMG-preconditioned dual and polish reach the same status and the
    same F as the plain dual (the projection is unique), admissible and balanced."""
    folder = lammps_runs[(2, 1)]
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", 2)
    solved = 0
    for frame in net.frames[::3]:
        basis = contact_basis(frame)
        guess = random_guess(basis, mu, np.random.default_rng(4))
        plain = ForceBalance(basis, mu=mu, precondition="none").solve(guess)
        amg = ForceBalance(basis, mu=mu, precondition="amg")
        assert amg.precondition
        sol = amg.solve(guess)
        assert sol.status == plain.status, (sol.message, plain.message)
        if sol.status == "solved":
            assert_valid(sol, basis, mu)
            np.testing.assert_allclose(sol.F, plain.F, atol=1e-6 * sol.scale)
            solved += 1
    assert solved >= 1


def test_auto_preconditions_large_2d_networks_only():
    big = contact_basis(triangular_lattice(120, 120))       # 14 400 discs, 43 200 contacts
    assert ForceBalance(big, mu=1.0).precondition
    assert not ForceBalance(contact_basis(triangular_lattice()), mu=1.0).precondition
    assert not ForceBalance(contact_basis(fcc_lattice()), mu=1.0).precondition
    sol = ForceBalance(big, mu=1.0).solve(random_guess(big, 1.0, np.random.default_rng(0)))
    assert_valid(sol, big, 1.0)
    # the preconditioner acts: its iteration count does not grow with the size (27-42 at
    # 10^4-10^5 discs), the plain dual's does as sqrt(C) (~700 at 10^4: docs/performance.md)
    assert sol.iterations < 200
    with pytest.raises(ValueError, match="precondition"):
        ForceBalance(big, mu=1.0, precondition="ilu")


# ----------------------------------------------------------------------------- mu = 0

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


def test_mu_0_on_the_command_line(tmp_path):
    net = tmp_path / "lattice.h5"
    write_network(net, Network(dim=2, frames=[triangular_lattice()]))
    r = run_cli("forces", net, "-o", tmp_path / "f.h5", "--mu", "0")
    assert r.returncode == 0, r.stderr
    assert read_forces(tmp_path / "f.h5").frames[0].attrs["status"] == "solved"
    r = run_cli("forces", net, "-o", tmp_path / "g.h5", "--mu", "-0.1")
    assert r.returncode == 2 and ">= 0" in r.stderr


# ------------------------------------------------------------------ the method registry

class ConeTwice:
    """A method added as docs/architecture.md says (a class and a registry line): Clarabel's
    projection applied to its own answer.  A Euclidean projection is idempotent, so it
    must return the cone method's answer."""

    summary = "cone, then cone again from its answer"
    linear_coulomb = True

    def __init__(self, problem):
        from analysis.forces.methods.cone import Cone
        self.cone = Cone(problem)

    def solve(self, guess):
        first = self.cone.solve(guess)
        if first.failure:
            return first
        second = self.cone.solve(first.F)
        second.iterations += first.iterations
        return second


def test_a_method_is_one_class_and_one_registry_line(monkeypatch):
    """ForceBalance dispatches through the registry and the CLI's --method lists it; the
    scene schema names no method (workflow/rules/common.smk checks against the registry)."""
    from analysis.cli import build_parser
    from analysis.forces import methods

    monkeypatch.setitem(methods.REGISTRY, "cone-twice", (__name__, "ConeTwice"))
    basis = contact_basis(zigzag_chain())
    guess = random_guess(basis, 0.8, np.random.default_rng(5))
    twice = ForceBalance(basis, mu=0.8, method="cone-twice").solve(guess)
    once = ForceBalance(basis, mu=0.8, method="cone").solve(guess)
    assert_valid(twice, basis, 0.8)
    np.testing.assert_allclose(twice.F, once.F, atol=1e-7 * once.mean_force)

    forces = build_parser()._subparsers._group_actions[0].choices["forces"]
    action = next(a for a in forces._actions if "--method" in a.option_strings)
    assert tuple(action.choices) == methods.names() and "cone-twice" in action.choices
    assert "cone, then cone again" in action.help

    schema = yaml.safe_load((ROOT / "workflow/schemas/scene.schema.yaml").read_text())["properties"]
    for method in (schema["forces"]["properties"]["method"],
                   schema["accuracy"]["properties"]["forces"]["items"]["properties"]["method"]):
        assert "enum" not in method


def test_linear_coulomb_is_refused_by_a_method_that_cannot_take_it_naming_those_that_can():
    basis = contact_basis(fcc_lattice())
    with pytest.raises(OptionError, match="needs method cone, cvxpy, nullspace, direct"):
        ForceBalance(basis, mu=1.0, method="dual", coulomb="linear")
