"""Force balance ("BCM") on one contact network: find F with M F = 0 and every contact
force admissible (f_n >= 0, Coulomb), starting from an initial guess F0 that sets the
force scale, as in the paper.

Methods (``method=``, the registry ``analysis.forces.methods``; one module each):

* ``dual`` (default) and ``cone`` solve the same projection
  ``min |F - F0|^2  s.t.  M F = 0, F_c in K_mu`` (3D Coulomb: the exact second-order
  cone).  ``dual``: L-BFGS on the smooth dual, whose iterates are admissible exactly
  (first order; one sparse product with M and M^T and a closed-form cone projection per
  step).  ``cone``: Clarabel's interior-point method through its own API (cvxpy's
  canonicalisation of the vectorised model costs little, the KKT factorisations cost
  the time: see ``benchmarks/force_cost.py``); it also takes the paper's linearised
  3D Coulomb set (``coulomb="linear"``).
* ``cvxpy``: the same projection written as a readable cvxpy model, solved by Clarabel
  (``analysis.forces.methods.cvxpy_model``: the one to edit for other contact laws).
* ``nullspace``: the paper's null-space method.  An orthonormal basis X of null(M) from
  a dense SVD (so M X = 0 to rounding), then the coefficients x of F = X x from the
  bound-constrained minimisation of the paper's energy E' (its auxiliary variables
  y >= 0 eliminated: min_y |g - y|^2 = |min(g, 0)|^2), started at x0 = X^T F0.
* ``direct``: the paper's direct minimisation of <F|M^T M|F> (plus the same Coulomb
  energy for finite mu) with the bounds f_n >= 0, started at F0.

The paper minimised with MATLAB's reflective Newton method; ``nullspace`` and
``direct`` use scipy's L-BFGS-B, a bound-constrained quasi-Newton method, instead.

Every method ends with the same polish (``analysis.forces.polish``): contacts whose force vanishes at
the scale are set to zero, contacts on the Coulomb surface keep their direction, and a
minimum-norm correction inside that structure removes the residual, so that a stored
solution has max per-particle residual <= ``rtol`` x mean contact force with the
constraints holding to the same relative tolerance.  A solution that cannot be
polished so is reported as ``numerical-failure``, never as ``solved``.

Statuses: ``solved``; ``unjammed`` (the only balanced forces at the given scale are
zero: the mean contact force of the answer collapses below ``UNJAMMED_RATIO`` = 1e-8 of the
guess's, as below jamming); ``infeasible`` (the solver
certified the constraints infeasible; F = 0 is always admissible, so this signals a
solver problem and comes with its message); ``numerical-failure`` (with the solver's
message).
"""

import time
from dataclasses import dataclass, field

import numpy as np
from threadpoolctl import threadpool_limits

from analysis.forces.equilibrium import (
    contact_force_magnitude,
    equilibrium_matrix,
    max_residual,
)
from analysis.forces.friction import Friction
from analysis.forces.methods import method_class, names
from analysis.forces.methods.base import UNJAMMED_RATIO, Problem
from analysis.forces.methods.dual import AMG_MIN_CONTACTS_2D
from analysis.forces.methods.paper import null_space_dimension
from analysis.forces.polish import RTOL, polish
from analysis.io import checks
from analysis.io.statuses import NUMERICAL_FAILURE, RESULTS, SOLVED, UNJAMMED

__all__ = [
    "RTOL",
    "UNJAMMED_RATIO",
    "ForceBalance",
    "ForceSolution",
    "null_space_dimension",
    "random_guess",
]


@dataclass
class ForceSolution:
    """One force solution and how it was obtained (scipy.optimize-style result)."""

    status: str
    message: str
    F: np.ndarray | None            # component-major (D*C,), None unless solved/unjammed
    residual: float = float("nan")          # max per-particle |force|, |torque|/R
    rel_residual: float = float("nan")      # residual / <f_c> (or / scale when F = 0)
    violation: float = float("nan")         # max distance of a contact force to K_mu
    residual_unpolished: float = float("nan")
    mean_force: float = float("nan")        # <f_c> = mean |F_ij| over all contacts
    scale: float = float("nan")             # <|F0_c|>, the force scale of the guess
    timings: dict = field(default_factory=dict)   # seconds: setup, solve, polish, total
    iterations: int = 0

    @property
    def ok(self):
        return self.status in RESULTS


class ForceBalance:
    """Force balance on one frame's contact basis, with reusable set-up for ensembles.

    ``fb = ForceBalance(basis, mu=1.0, method="dual"); sol = fb.solve(F0)``.

    ``precondition`` (method dual): "amg" (``amg_inverse``, built once per frame and
    shared by its solutions and the polish), "none", or "auto": amg for 2D networks of at
    least AMG_MIN_CONTACTS_2D contacts, where it is measured faster.
    """

    def __init__(self, basis, mu=float("inf"), method="dual", coulomb="exact", tol=1e-10,
                 rtol=RTOL, precondition="auto"):
        checks.choice(method, "method", names())
        checks.choice(precondition, "precondition", ("auto", "amg", "none"))
        tol = checks.tolerance(tol, "tol")
        mu = checks.friction(mu, "mu")
        cls = method_class(method)
        if coulomb == "linear" and basis.dim == 3 and np.isfinite(mu) and mu > 0 and not cls.linear_coulomb:
            linear = ", ".join(m for m in names() if method_class(m).linear_coulomb)
            raise checks.OptionError("coulomb", coulomb, f"exact with method {method}",
                                     f"coulomb linear: method {method} projects onto the exact cone; "
                                     f"the linearised 3D Coulomb set needs method {linear}")
        t0 = time.perf_counter()
        self.basis, self.method, self.rtol = basis, method, rtol
        self.friction = Friction(basis.dim, float(mu), coulomb)
        self.M = equilibrium_matrix(basis)
        self.C = basis.n_contacts
        self.precondition = precondition == "amg" or (
            precondition == "auto" and basis.dim == 2 and self.C >= AMG_MIN_CONTACTS_2D)
        self.problem = Problem(self.M, self.friction, basis, tol, self.precondition)
        self._solvers = {method: cls(self.problem)}
        self.setup_time = time.perf_counter() - t0

    def solve(self, F0):
        """Solve from the initial guess F0.  A method with a ``fallback`` (``dual``: the
        interior-point ``cone`` solve of the same projection) retries with it when it
        fails: on nearly degenerate admissible sets (a thin cone of solutions, e.g. close
        to the frictional jamming threshold) the dual's L-BFGS can stall where Clarabel
        still converges."""
        sol = self._solve(F0, self.method)
        fallback = getattr(self._solvers[self.method], "fallback", None)
        if fallback and sol.status == NUMERICAL_FAILURE:
            first = sol
            sol = self._solve(F0, fallback)
            sol.message = f"{self.method} failed ({first.message}); {fallback} fallback: {sol.message}"
            for k, v in first.timings.items():
                if k in ("solve", "polish"):
                    sol.timings[k] = sol.timings.get(k, 0.0) + v
        return sol

    @property
    def null_space_dim(self):
        """D_ns when the method computed it (nullspace), else None."""
        return getattr(self._solvers[self.method], "null_space_dim", None)

    def _solver(self, method):
        """The method's per-frame solver, set up at its first use (its time is set-up)."""
        if method not in self._solvers:
            t0 = time.perf_counter()
            self._solvers[method] = method_class(method)(self.problem)
            self.setup_time += time.perf_counter() - t0
        return self._solvers[method]

    def _solve(self, F0, method):
        D, C = self.basis.dim, self.C
        solver = self._solver(method)
        F0 = np.asarray(F0, float).reshape(D * C)
        if not np.all(np.isfinite(F0)):
            raise ValueError("initial guess has non-finite entries")
        scale = float(contact_force_magnitude(F0, self.basis).mean())
        if not scale > 0:
            raise ValueError("initial guess is zero: it sets the force scale and must not vanish")
        t0 = time.perf_counter()
        guess = F0 / scale         # solve at unit scale: results are scale-invariant
        attempt = solver.solve(guess)
        F, status_msg, nit = attempt.F, attempt.message, attempt.iterations
        if attempt.failure:
            return ForceSolution(attempt.failure, status_msg, None, scale=scale, iterations=nit,
                                 timings={"setup": self.setup_time, "solve": time.perf_counter() - t0})
        t1 = time.perf_counter()
        unpolished = max_residual(F, self.basis) if np.all(np.isfinite(F)) else float("nan")
        if not np.all(np.isfinite(F)):
            return ForceSolution(NUMERICAL_FAILURE, f"{status_msg}; non-finite forces", None,
                                 scale=scale, iterations=nit)
        if contact_force_magnitude(F, self.basis).mean() <= UNJAMMED_RATIO:
            # the projection collapsed: the forces left are the solver's rounding
            F, res, viol, ok, note = np.zeros(D * C), 0.0, 0.0, True, "forces collapse to zero"
        else:
            with threadpool_limits(limits=1, user_api="blas"):
                F, res, viol, ok, note = polish(F, self.M, self.basis, self.friction, 1.0, self.rtol,
                                                inverse=getattr(solver, "polish_inverse", None))
        t2 = time.perf_counter()
        mean = float(contact_force_magnitude(F, self.basis).mean())
        timings = {"setup": self.setup_time, "solve": t1 - t0, "polish": t2 - t1,
                   "total": self.setup_time + t2 - t0}
        common = dict(scale=scale, timings=timings, iterations=nit,
                      residual_unpolished=unpolished * scale)
        if not ok:
            return ForceSolution(NUMERICAL_FAILURE, f"{status_msg}; {note}", None,
                                 residual=res * scale, rel_residual=res / mean,
                                 violation=viol * scale, mean_force=mean * scale, **common)
        if mean == 0.0:
            return ForceSolution(UNJAMMED, f"{status_msg}; only F = 0 is balanced at this scale",
                                 np.zeros(D * C), residual=0.0, rel_residual=0.0, violation=0.0,
                                 mean_force=0.0, **common)
        return ForceSolution(SOLVED, f"{status_msg}; {note}", F * scale, residual=res * scale,
                             rel_residual=res / mean, violation=viol * scale,
                             mean_force=mean * scale, **common)


def random_guess(basis, mu, rng):
    """A random initial guess at unit scale: f_n uniform in (0, 2); f_t of random direction,
    magnitude uniform in (0, min(mu, 1) f_n) (inside the cone for finite mu)."""
    D, C = basis.dim, basis.n_contacts
    fn = rng.uniform(0.0, 2.0, C)
    direction = rng.normal(size=(D - 1, C))
    direction /= np.linalg.norm(direction, axis=0)
    ft = direction * (min(float(mu), 1.0) * fn * rng.uniform(0.0, 1.0, C))
    return np.concatenate([fn, ft.ravel()])

