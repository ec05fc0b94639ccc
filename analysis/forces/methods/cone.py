"""Method ``cone``: the projection  min |F - F0|^2  s.t.  M F = 0, F_c in K_mu  as a conic
quadratic programme for Clarabel (zero cone for balance; per contact a second-order cone
(3D exact Coulomb) or the linear rows of the set (2D, mu = inf, mu = 0, the paper's 3D
linearisation)).  Also the data and settings the backbone's LPs share."""

import functools

import numpy as np
import scipy.sparse as sp

from analysis.forces.methods.base import Attempt
from analysis.io.statuses import INFEASIBLE, NUMERICAL_FAILURE


def clarabel_settings(tol, max_iter=200, fast_kkt=False):
    """Clarabel's settings at tolerance ``tol``.  ``fast_kkt``: faer's supernodal LDL^T
    (where this Clarabel build has it) and no iterative refinement of the KKT solves; the
    stopping tests are Clarabel's own either way, so a "Solved" meets ``tol`` (used by the
    backbone: docs/performance.md, "The backbone's conic programs")."""
    import clarabel
    s = clarabel.DefaultSettings()
    s.verbose = False
    s.tol_gap_abs = s.tol_gap_rel = tol
    s.tol_feas = tol
    s.tol_ktratio = max(tol, 1e-8)
    s.max_iter = max_iter
    if fast_kkt:
        s.iterative_refinement_enable = False
        if _has_faer():
            s.direct_solve_method = "faer"
            s.max_threads = 1          # one job per core (the workflow's jobs are serial)
    return s


@functools.cache
def _has_faer():
    """Whether this Clarabel build solves with faer (Clarabel >= 0.10 built with it)."""
    import clarabel
    s = clarabel.DefaultSettings()
    s.verbose = False
    s.direct_solve_method = "faer"
    one = sp.csc_matrix(np.array([[-1.0]]))
    try:
        clarabel.DefaultSolver(sp.csc_matrix((1, 1)), np.ones(1), one, np.zeros(1),
                               [clarabel.NonnegativeConeT(1)], s)
    except Exception:        # Clarabel raises a bare Exception ("Bad settings") for an unknown method
        return False
    return True


def cone_problem(M, friction, C):
    """Clarabel data (A, b, cones) for  M F = 0, F_c in K_mu  (A x + s = b, s in K)."""
    import clarabel
    D = friction.dim
    eq = M[np.diff(M.indptr) > 0]          # rows of particles without contacts are empty
    blocks, cones = [eq], [clarabel.ZeroConeT(eq.shape[0])]
    idx = np.arange(C)
    if friction.is_cone:
        # s = (mu f_n, f_theta, f_phi) per contact, contact after contact
        rows = np.concatenate([3 * idx, 3 * idx + 1, 3 * idx + 2])
        cols = np.concatenate([idx, C + idx, 2 * C + idx])
        vals = np.concatenate([np.full(C, -friction.mu), -np.ones(2 * C)])
        blocks.append(sp.csr_matrix((vals, (rows, cols)), shape=(3 * C, D * C)))
        cones += [clarabel.SecondOrderConeT(3)] * C
    else:
        Arows = friction.rows
        m = Arows.shape[0]
        r, c, v = [], [], []
        for k in range(m):
            for a in range(D):
                if Arows[k, a] != 0:
                    r.append(k * C + idx)
                    c.append(a * C + idx)
                    v.append(np.full(C, -Arows[k, a]))
        blocks.append(sp.csr_matrix((np.concatenate(v), (np.concatenate(r), np.concatenate(c))),
                                    shape=(m * C, D * C)))
        cones.append(clarabel.NonnegativeConeT(m * C))
    A = sp.vstack(blocks).tocsc()
    return A, np.zeros(A.shape[0]), cones


# Clarabel's statuses that are no answer, and the status each is reported as
CLARABEL_FAILURES = {"PrimalInfeasible": INFEASIBLE, "AlmostPrimalInfeasible": INFEASIBLE,
                     "DualInfeasible": NUMERICAL_FAILURE, "AlmostDualInfeasible": NUMERICAL_FAILURE}


class Cone:
    """The projection as a conic QP solved by Clarabel's interior-point method through
    its own API: set up once per frame (the KKT structure), solved for many guesses."""

    summary = "the projection of the guess by Clarabel's interior-point method"
    linear_coulomb = True

    def __init__(self, problem):
        C, friction = problem.n_contacts, problem.friction
        self.tol = problem.tol
        self.A, self.b, self.cones = cone_problem(problem.M, friction, C)
        self.P = sp.identity(friction.dim * C, format="csc")

    def solve(self, guess):
        import clarabel
        solver = clarabel.DefaultSolver(self.P, -guess, self.A, self.b, self.cones,
                                        clarabel_settings(self.tol))
        sol = solver.solve()
        status, F = str(sol.status), np.asarray(sol.x)
        if status in CLARABEL_FAILURES or not np.all(np.isfinite(F)):
            return Attempt(None, CLARABEL_FAILURES.get(status, NUMERICAL_FAILURE),
                           f"Clarabel: {status}", int(sol.iterations))
        return Attempt(F, None, f"Clarabel: {status}", int(sol.iterations))
