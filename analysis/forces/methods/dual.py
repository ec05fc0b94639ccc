"""Method ``dual`` (the default): the projection  min |F - F0|^2  s.t.  M F = 0, F_c in K_mu
by L-BFGS on its smooth dual, whose iterates are admissible exactly (first order; one
sparse product with M and M^T and a closed-form cone projection per step); optionally
preconditioned by algebraic multigrid on M M^T."""

import numpy as np
import scipy.sparse as sp
from scipy.linalg import get_blas_funcs
from threadpoolctl import threadpool_limits

from analysis.forces.friction import contact_norm_mean, contacts_view, project_cone
from analysis.forces.methods.base import UNJAMMED_RATIO, Attempt
from analysis.io.statuses import NUMERICAL_FAILURE


def project_admissible(F, friction, D, C):
    """Every contact force projected onto its admissible set (component-major)."""
    f = contacts_view(F, D, C)
    if friction.is_cone or friction.frictionless or (D == 2 and np.isfinite(friction.mu)):
        return project_cone(f, friction.mu).T.ravel()
    if not np.isfinite(friction.mu):
        out = f.copy()
        out[:, 0] = np.maximum(out[:, 0], 0.0)
        return out.T.ravel()
    raise ValueError("method dual: the linearised 3D Coulomb set is not supported; use --coulomb exact")


# 2D networks from this many contacts get the AMG preconditioner under precondition="auto":
# below it one V-cycle costs more than the iterations it saves, and in 3D (6 x 6 blocks)
# it saves 5x the iterations but costs more per iteration than it saves (measured:
# docs/performance.md, "The dual's preconditioner")
AMG_MIN_CONTACTS_2D = 20_000


def amg_inverse(A, rows_per_particle):
    """An approximate (A A^T)^-1 as a function of a vector: one V-cycle of smoothed-
    aggregation algebraic multigrid (pyamg) on A A^T + delta I, aggregated by particle
    (blocks of its force and torque rows), with one constant vector per row kind as the
    near-null space (uniform translations).  A A^T is the dual's Hessian wherever no
    contact is at the edge of its cone: the elastic operator of the network, whose
    condition number grows with the system's linear size; multigrid inverts it at a cost
    linear in N.  delta = 1e-8 x mean diagonal lifts the zero rows of rattlers and the
    translations."""
    import pyamg

    P = (A @ A.T).tocsr()
    P = (P + 1e-8 * max(float(P.diagonal().mean()), 1e-300) * sp.identity(P.shape[0], format="csr")).tocsr()
    R = rows_per_particle
    near_null = np.zeros((P.shape[0], R))
    for k in range(R):
        near_null[k::R, k] = 1.0
    solver = pyamg.smoothed_aggregation_solver(P.tobsr(blocksize=(R, R)), B=near_null, symmetry="symmetric",
                                               max_coarse=500)
    cycle = solver.aspreconditioner(cycle="V")
    return lambda q: cycle @ q


def solve_dual(M, F0, friction, C, tol=1e-11, max_iter=20000, memory=20, lam0=None, inverse=None):
    """The projection min |F - F0|^2 s.t. M F = 0, F in K through its dual.

    With F(lam) = P_K(F0 - M^T lam) (P_K: the exact per-contact projection), the dual
    phi(lam) = |F(lam)|^2 / 2 is convex and smooth with gradient -M F(lam): every iterate
    F(lam) is admissible exactly, and the balance residual M F is the only error.  phi is
    minimised by L-BFGS with a line search on the directional derivative alone (phi's
    own values lose the small changes to rounding near the optimum), until
    max |M F| <= tol x scale.

    ``lam0``: starting multipliers, one per row of M (a warm start; default 0).
    ``inverse``: an approximate (M M^T)^-1 (``amg_inverse``), the L-BFGS initial matrix
    in place of a multiple of the identity (every row of M is then kept).  Returns
    (F, message, iterations, state, the final multipliers per row of M).
    """
    D = friction.dim
    rows = np.diff(M.indptr) > 0
    if inverse is not None:
        rows[:] = True                    # the preconditioner works on whole particles
    A = M[rows].tocsr()
    AT = A.T.tocsr()
    lam = np.zeros(A.shape[0]) if lam0 is None else np.asarray(lam0, float)[rows].copy()
    # v = F0 - A^T lam is carried instead of lam (v += -t A^T d at each step), and the
    # accepted trial's A F is the next gradient: one product with A^T per iteration and
    # one with A per trial step, where each product streams the whole matrix from memory
    v = F0 - AT @ lam if lam0 is not None else F0.copy()
    F = project_admissible(v, friction, D, C)
    g = -(A @ F)
    S, Y, R = [], [], []
    evals = 1
    nit = 0
    dot = np.dot
    axpy = get_blas_funcs("axpy", dtype=np.float64)      # y += a x, in place
    mean_cap = UNJAMMED_RATIO * contact_norm_mean(F0, D, C)
    for nit in range(1, max_iter + 1):
        if np.abs(g).max() <= tol:
            break
        if contact_norm_mean(F, D, C) <= mean_cap:
            break                                  # the projection is F = 0 (unjammed)
        q = g.copy()                               # two-loop recursion: d = -H g
        alpha = []                                 # (axpy in place: the loop is memory-bound)
        for s_, y_, r_ in zip(reversed(S), reversed(Y), reversed(R)):
            a = r_ * dot(s_, q)
            alpha.append(a)
            axpy(y_, q, a=-a)
        if inverse is not None:
            q = inverse(q)
        elif S:
            q *= dot(S[-1], Y[-1]) / dot(Y[-1], Y[-1])
        for (s_, y_, r_), a in zip(zip(S, Y, R), reversed(alpha)):
            axpy(s_, q, a=a - r_ * dot(y_, q))
        d = -q
        h0 = dot(d, g)
        if h0 >= 0:                                # not a descent direction: restart
            S, Y, R = [], [], []
            d = -(inverse(g) if inverse is not None else g)
            h0 = dot(d, g)
        w = AT @ d

        def slope(t):
            Ft = project_admissible(v - t * w, friction, D, C)
            AFt = A @ Ft
            return -dot(d, AFt), Ft, AFt

        # h(t) = d . grad phi(lam + t d) grows with t (phi convex): bracket its zero
        lo, h_lo, hi, h_hi = 0.0, h0, None, None
        t = 1.0
        for _ in range(30):
            h, Ft, AFt = slope(t)
            evals += 1
            if abs(h) <= 0.5 * abs(h0):
                break
            if h < 0:
                lo, h_lo = t, h
                t = 2 * t if hi is None else 0.5 * (lo + hi)
            else:
                hi, h_hi = t, h
                t = lo - h_lo * (hi - lo) / (h_hi - h_lo)        # secant (h piecewise linear)
                if not lo < t < hi:
                    t = 0.5 * (lo + hi)
        step = t * d
        v -= t * w
        lam += step
        F = Ft
        g_new = -AFt
        y = g_new - g
        sy = dot(step, y)
        if sy > 1e-300:
            S.append(step)
            Y.append(y)
            R.append(1.0 / sy)
            if len(S) > memory:
                S.pop(0), Y.pop(0), R.pop(0)
        g = g_new
    converged = np.abs(g).max() <= tol
    state = "converged" if converged else ("forces collapse" if contact_norm_mean(F, D, C) <= mean_cap
                                           else "iteration limit")
    msg = (f"dual L-BFGS: {state} after {nit} iterations, "
           f"{evals} projections, max |M F| = {np.abs(g).max():.3g}")
    lam_rows = np.zeros(M.shape[0])
    lam_rows[rows] = lam
    return F, msg, nit, state, lam_rows


class Dual:
    """L-BFGS on the dual; falls back to ``cone`` where it stalls (``ForceBalance``)."""

    summary = "the projection of the guess by L-BFGS on its dual (default)"
    linear_coulomb = False
    fallback = "cone"     # nearly degenerate admissible sets: Clarabel still converges there

    def __init__(self, problem):
        self.M, self.friction, self.C = problem.M, problem.friction, problem.n_contacts
        # the AMG set-up is once per frame, shared by its solutions and the polish
        self.polish_inverse = (amg_inverse(self.M, problem.basis.rows_per_particle)
                               if problem.precondition else None)

    def solve(self, guess):
        with threadpool_limits(limits=1, user_api="blas"):
            F, message, nit, state, _ = solve_dual(self.M, guess, self.friction, self.C,
                                                   inverse=self.polish_inverse)
        if state == "iteration limit":
            # not converged: its F is no answer (polished, it can collapse to zero and
            # read as unjammed where the network is jammed)
            return Attempt(None, NUMERICAL_FAILURE, message, nit)
        return Attempt(F, None, message, nit)
