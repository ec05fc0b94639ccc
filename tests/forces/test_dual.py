"""Method dual (analysis/forces/methods/dual.py): a stalled dual is never read as
unjammed; warm starts and the AMG preconditioner find the same projection."""

from types import SimpleNamespace

import numpy as np
import pytest

from analysis.forces.balance import ForceBalance, random_guess
from analysis.forces.equilibrium import contact_basis, equilibrium_matrix
from analysis.forces.friction import Friction
from analysis.io.lammps_dump import import_lammps
from analysis.io.network import read_network
from tests.conftest import ROOT
from tests.forces.solutions import assert_valid
from tests.networks import fcc_lattice, pair, triangular_lattice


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
