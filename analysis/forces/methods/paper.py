"""The paper's two methods (Methods, "Force balance"), with scipy's L-BFGS-B (a
bound-constrained quasi-Newton method) in place of MATLAB's reflective Newton method.

* ``nullspace``: an orthonormal basis X of null(M) from a dense SVD (so M X = 0 to
  rounding), then the coefficients x of F = X x from the bound-constrained minimisation of
  the paper's energy E' (its auxiliary variables y >= 0 eliminated:
  min_y |g - y|^2 = |min(g, 0)|^2), started at x0 = X^T F0.  O(C^3): small networks.
* ``direct``: the paper's direct minimisation of <F|M^T M|F> (plus the same Coulomb energy
  for finite mu) with the bounds f_n >= 0, started at F0.
"""

import numpy as np

from analysis.forces.friction import contacts_view
from analysis.forces.methods.base import Attempt


class NullSpace:
    """Orthonormal basis of null(M) (dense SVD), reusable for many initial guesses."""

    def __init__(self, M):
        A = M.toarray()
        A = A[np.any(A != 0, axis=1)]
        if A.shape[0] == 0:
            self.basis = np.eye(M.shape[1])
            return
        _, s, vt = np.linalg.svd(A, full_matrices=True)
        tol = max(A.shape) * np.finfo(float).eps * (s[0] if s.size else 1.0)
        rank = int(np.sum(s > tol))
        self.basis = vt[rank:].T.copy()
        self.singular_values = s

    @property
    def dimension(self):
        return self.basis.shape[1]


def null_space_dimension(M):
    """D_ns = D C - rank(M) from the singular values of M (dense: O(C^3))."""
    A = M.toarray()
    A = A[np.any(A != 0, axis=1)]
    if A.shape[0] == 0:
        return M.shape[1]
    s = np.linalg.svd(A, compute_uv=False)
    tol = max(A.shape) * np.finfo(float).eps * s[0]
    return int(M.shape[1] - np.sum(s > tol))


def lbfgsb(fun, x0, bounds=None, max_iter=20000):
    """L-BFGS-B run to its iteration limit (no tolerance: the residual decides); returns
    the lowest-energy point it evaluated.  At an exact minimum (zero energy and gradient,
    e.g. a cluster that carries no force) its update divides 0 by 0 and its trial points
    stop being finite: those are not evaluated (infinite energy), and the minimum found
    before them is the answer."""
    from scipy.optimize import minimize
    best = {"e": np.inf, "x": np.asarray(x0, float)}
    caller = np.geterr()

    def guarded(x):
        if not np.all(np.isfinite(x)):
            return np.inf, np.zeros_like(x)
        with np.errstate(**caller):                 # the energy keeps the caller's settings
            e, g = fun(x)
        if e < best["e"]:
            best["e"], best["x"] = e, x.copy()
        return e, g

    # Near that exact minimum the steps s and gradient changes y shrink to ~1e-157, and
    # scipy's inverse-Hessian operator (res.hess_inv, not used here) takes 1 / (s . y):
    # an overflow warning (scipy 1.17) about a result we discard.
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        res = minimize(guarded, x0, jac=True, method="L-BFGS-B", bounds=bounds,
                       options={"maxiter": max_iter, "maxfun": 4 * max_iter, "ftol": 0.0,
                                "gtol": 0.0, "maxcor": 30})
    return best["x"], f"L-BFGS-B: {res.message}", int(res.nit)


def solve_nullspace(ns, F0, friction, C):
    D = friction.dim
    X = ns.basis
    if X.shape[1] == 0:
        return np.zeros(D * C), "null space is {0}", 0

    def energy(x):
        F = X @ x
        e, g = friction.penalty(contacts_view(F, D, C))
        return e, X.T @ g.T.ravel()

    x, msg, nit = lbfgsb(energy, X.T @ F0)
    return X @ x, msg, nit


def solve_direct(M, F0, friction, C):
    D = friction.dim
    H = (M.T @ M).tocsr()
    bounds = [(0.0, None)] * C + [(None, None)] * ((D - 1) * C)
    finite = np.isfinite(friction.mu)

    def energy(F):
        HF = H @ F
        e, g = F @ HF, 2.0 * HF
        if finite:
            ep, gp = friction.penalty(contacts_view(F, D, C))
            e, g = e + ep, g + gp.T.ravel()
        return e, g

    x0 = F0.copy()
    x0[:C] = np.maximum(x0[:C], 0.0)
    return lbfgsb(energy, x0, bounds=bounds)


class Nullspace:
    """The paper's null-space method; its D_ns comes with it (``null_space_dim``)."""

    summary = "the paper's null-space method (dense SVD of M: small networks)"
    linear_coulomb = True

    def __init__(self, problem):
        self.friction, self.C = problem.friction, problem.n_contacts
        self.null_space = NullSpace(problem.M)
        self.null_space_dim = self.null_space.dimension

    def solve(self, guess):
        F, message, nit = solve_nullspace(self.null_space, guess, self.friction, self.C)
        return Attempt(F, None, message, nit)


class Direct:
    """The paper's direct minimisation of <F|M^T M|F> with f_n >= 0."""

    summary = "the paper's direct minimisation of |M F|^2"
    linear_coulomb = True

    def __init__(self, problem):
        self.M, self.friction, self.C = problem.M, problem.friction, problem.n_contacts

    def solve(self, guess):
        F, message, nit = solve_direct(self.M, guess, self.friction, self.C)
        return Attempt(F, None, message, nit)
