"""The force-balance projection as a cvxpy model (``--method cvxpy``): the one to read and
change.

    minimise   |F - F0|^2
    subject to M F = 0                       force and torque balance on every particle
               f_n >= 0, |f_t| <= mu f_n      each contact (3D: the exact second-order cone)

``F`` is component-major like every force vector here: ``F[:C]`` the normal forces,
``F[C:2C]`` (and ``F[2C:]`` in 3D) the tangential components in each contact's basis.
The model is built once per frame with the guess as a ``cp.Parameter`` and solved by
Clarabel for every guess; the answer then gets the same polish and statuses as every
other method (``analysis.forces.balance``).

To change the physics, edit :func:`contact_constraints`: it returns a list of cvxpy
constraints on ``f``.  For example, to cap every normal force at ``f_max`` (in units of
the guess's mean contact force, which the solve works at), append::

    constraints.append(f[:C] <= f_max)

The polish that follows restores balance to machine precision inside the standard set
(f_n >= 0, Coulomb); a constraint outside it (cohesion, f_n < 0) needs the polish and
``Friction`` changed the same way.  It is slower than ``dual`` and ``cone`` (cvxpy's
canonicalisation, see docs/performance.md) and gives the same answer.
"""

import numpy as np

from analysis.forces.methods.base import Attempt
from analysis.io.statuses import INFEASIBLE, NUMERICAL_FAILURE

_STATUS = {"infeasible": INFEASIBLE, "infeasible_inaccurate": INFEASIBLE,
           "unbounded": NUMERICAL_FAILURE, "unbounded_inaccurate": NUMERICAL_FAILURE}


def contact_constraints(cp, f, friction, C):
    """The admissible set of every contact force, as cvxpy constraints."""
    D, mu = friction.dim, friction.mu
    fn = f[:C]
    ft = [f[(k + 1) * C:(k + 2) * C] for k in range(D - 1)]
    if not np.isfinite(mu):
        constraints = [fn >= 0]                            # mu = inf: f_t is free
    elif friction.is_cone:
        constraints = [cp.SOC(mu * fn, cp.vstack(ft), axis=0)]    # 3D: |f_t| <= mu f_n exactly
    else:                                                  # 2D, or the paper's 3D linearisation
        parts = [fn] + ft
        constraints = [sum(a[d] * parts[d] for d in range(D) if a[d] != 0) >= 0 for a in friction.rows]
    return constraints


class CvxpyProjection:
    """The projection of a guess onto the admissible balanced forces of one frame."""

    summary = "the same projection as a readable cvxpy model, solved by Clarabel"
    linear_coulomb = True

    def __init__(self, problem):
        import cvxpy as cp  # ~1 s to import: only when this method is chosen

        M, friction, C = problem.M, problem.friction, problem.n_contacts
        self.cp, self.tol = cp, problem.tol
        self.f = cp.Variable(friction.dim * C)
        self.guess = cp.Parameter(friction.dim * C)
        balance = M[np.diff(M.indptr) > 0]                 # rows of particles without contacts are empty
        self.problem = cp.Problem(cp.Minimize(cp.sum_squares(self.f - self.guess)),
                                  [balance @ self.f == 0] + contact_constraints(cp, self.f, friction, C))

    def solve(self, guess):
        cp = self.cp
        self.guess.value = np.asarray(guess, float)
        try:
            self.problem.solve(solver=cp.CLARABEL, tol_gap_abs=self.tol, tol_gap_rel=self.tol,
                               tol_feas=self.tol, tol_ktratio=max(self.tol, 1e-8), max_iter=200)
        except cp.error.SolverError as err:
            return Attempt(None, NUMERICAL_FAILURE, f"cvxpy: {err}")
        status = self.problem.status
        iterations = int(self.problem.solver_stats.num_iters or 0)
        if status in _STATUS or self.f.value is None:
            return Attempt(None, _STATUS.get(status, NUMERICAL_FAILURE), f"cvxpy + Clarabel: {status}",
                           iterations)
        return Attempt(np.asarray(self.f.value, float), None, f"cvxpy + Clarabel: {status}", iterations)
