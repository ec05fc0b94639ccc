"""The force methods (analysis/forces/methods): one registry, the same projection by
independent solvers, each other's constraints satisfied."""

import numpy as np
import pytest
import yaml

from analysis.forces.balance import ForceBalance, random_guess
from analysis.forces.equilibrium import contact_basis, equilibrium_matrix
from analysis.io.checks import OptionError
from analysis.io.network import read_network
from tests.conftest import ROOT
from tests.forces.solutions import assert_valid, last_frame
from tests.networks import fcc_lattice, zigzag_chain

INF = float("inf")


@pytest.mark.parametrize("dim", [2, 3])
def test_methods_agree_and_satisfy_each_others_constraints(lammps_runs, dim):
    frame = last_frame(lammps_runs[(dim, 1)], dim)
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
    frame = last_frame(lammps_runs[(3, 1)], 3)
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
