"""Force balance ("BCM") on one contact network: find F with M F = 0 and every contact
force admissible (f_n >= 0, Coulomb), starting from an initial guess F0 that sets the
force scale, as in the paper.

Methods (``method=``):

* ``dual`` (default) and ``cone`` solve the same projection
  ``min |F - F0|^2  s.t.  M F = 0, F_c in K_mu`` (3D Coulomb: the exact second-order
  cone).  ``dual``: L-BFGS on the smooth dual, whose iterates are admissible exactly
  (first order; one sparse product with M and M^T and a closed-form cone projection per
  step).  ``cone``: Clarabel's interior-point method through its own API (cvxpy's
  canonicalisation of the vectorised model costs little, the KKT factorisations cost
  the time: see ``benchmarks/force_cost.py``); it also takes the paper's linearised
  3D Coulomb set (``coulomb="linear"``).
* ``cvxpy``: the same projection written as a readable cvxpy model, solved by Clarabel
  (``analysis.forces.cvxpy_model``: the one to edit for other contact laws).
* ``nullspace``: the paper's null-space method.  An orthonormal basis X of null(M) from
  a dense SVD (so M X = 0 to rounding), then the coefficients x of F = X x from the
  bound-constrained minimisation of the paper's energy E' (its auxiliary variables
  y >= 0 eliminated: min_y |g - y|^2 = |min(g, 0)|^2), started at x0 = X^T F0.
* ``direct``: the paper's direct minimisation of <F|M^T M|F> (plus the same Coulomb
  energy for finite mu) with the bounds f_n >= 0, started at F0.

The paper minimised with MATLAB's reflective Newton method; ``nullspace`` and
``direct`` use scipy's L-BFGS-B, a bound-constrained quasi-Newton method, instead.

Every method ends with the same polish (``polish``): contacts whose force vanishes at
the scale are set to zero, contacts on the Coulomb surface keep their direction, and a
minimum-norm correction inside that structure removes the residual, so that a stored
solution has max per-particle residual <= ``rtol`` x mean contact force with the
constraints holding to the same relative tolerance.  A solution that cannot be
polished so is reported as ``numerical-failure``, never as ``solved``.

Statuses: ``solved``; ``unjammed`` (the only balanced forces at the given scale are
zero: the mean contact force of the answer collapses below ``UNJAMMED`` = 1e-8 of the
guess's, as below jamming); ``infeasible`` (the solver
certified the constraints infeasible; F = 0 is always admissible, so this signals a
solver problem and comes with its message); ``numerical-failure`` (with the solver's
message).
"""

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import get_blas_funcs
from threadpoolctl import threadpool_limits

from analysis.forces.equilibrium import (
    contact_force_magnitude,
    equilibrium_matrix,
    max_residual,
)
from analysis.forces.friction import Friction, project_cone
from analysis.io import checks

METHODS = ("dual", "cone", "cvxpy", "nullspace", "direct")
RTOL = 1e-12             # stored solutions: residual and violations <= RTOL x <f_c>
UNJAMMED = 1e-8          # <f_c> of a solver's answer below UNJAMMED x scale: only F = 0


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
        return self.status in ("solved", "unjammed")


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


# ----------------------------------------------------------------------------- methods

def clarabel_settings(tol, max_iter=200):
    import clarabel
    s = clarabel.DefaultSettings()
    s.verbose = False
    s.tol_gap_abs = s.tol_gap_rel = tol
    s.tol_feas = tol
    s.tol_ktratio = max(tol, 1e-8)
    s.max_iter = max_iter
    return s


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


class ConeSolver:
    """The projection problem for one network, set up once and solved for many F0."""

    def __init__(self, M, friction, C, tol=1e-10):
        self.M, self.friction, self.C, self.tol = M, friction, C, tol
        self.A, self.b, self.cones = cone_problem(M, friction, C)
        self.P = sp.identity(friction.dim * C, format="csc")

    def solve(self, F0):
        import clarabel
        solver = clarabel.DefaultSolver(self.P, -F0, self.A, self.b, self.cones,
                                        clarabel_settings(self.tol))
        sol = solver.solve()
        status = str(sol.status)
        return np.asarray(sol.x), status, int(sol.iterations)


def _lbfgsb(fun, x0, bounds=None, max_iter=20000):
    from scipy.optimize import minimize
    res = minimize(fun, x0, jac=True, method="L-BFGS-B", bounds=bounds,
                   options={"maxiter": max_iter, "maxfun": 4 * max_iter, "ftol": 0.0,
                            "gtol": 0.0, "maxcor": 30})
    return res.x, f"L-BFGS-B: {res.message}", int(res.nit)


def _contacts_view(F, D, C):
    """Component-major (D*C,) -> per contact (C, D)."""
    return F.reshape(D, C).T


def _solve_nullspace(ns, F0, friction, C):
    D = friction.dim
    X = ns.basis
    if X.shape[1] == 0:
        return np.zeros(D * C), "null space is {0}", 0

    def energy(x):
        F = X @ x
        e, g = friction.penalty(_contacts_view(F, D, C))
        return e, X.T @ g.T.ravel()

    x, msg, nit = _lbfgsb(energy, X.T @ F0)
    return X @ x, msg, nit


def _solve_direct(M, F0, friction, C):
    D = friction.dim
    H = (M.T @ M).tocsr()
    bounds = [(0.0, None)] * C + [(None, None)] * ((D - 1) * C)
    finite = np.isfinite(friction.mu)

    def energy(F):
        HF = H @ F
        e, g = F @ HF, 2.0 * HF
        if finite:
            ep, gp = friction.penalty(_contacts_view(F, D, C))
            e, g = e + ep, g + gp.T.ravel()
        return e, g

    x0 = F0.copy()
    x0[:C] = np.maximum(x0[:C], 0.0)
    return _lbfgsb(energy, x0, bounds=bounds)


def contact_norm_mean(F, D, C):
    """Mean |F_c| of a component-major force vector."""
    return float(np.sqrt(np.sum(F.reshape(D, C) ** 2, axis=0)).mean())


def _project(F, friction, D, C):
    """Every contact force projected onto its admissible set (component-major)."""
    f = _contacts_view(F, D, C)
    if friction.is_cone or friction.frictionless or (D == 2 and np.isfinite(friction.mu)):
        from analysis.forces.friction import project_cone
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


def _solve_dual(M, F0, friction, C, tol=1e-11, max_iter=20000, memory=20, lam0=None, inverse=None):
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
    F = _project(v, friction, D, C)
    g = -(A @ F)
    S, Y, R = [], [], []
    evals = 1
    nit = 0
    dot = np.dot
    axpy = get_blas_funcs("axpy", dtype=np.float64)      # y += a x, in place
    mean_cap = UNJAMMED * contact_norm_mean(F0, D, C)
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
            Ft = _project(v - t * w, friction, D, C)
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


# ----------------------------------------------------------------------------- polish

def min_norm_solution(A, r, target, inverse=None):
    """Minimum-norm delta with |A delta - r|_inf <= target (A sparse, r in its range).

    LSQR from zero converges to the minimum-norm solution of a consistent system; the
    residual it has to remove is small (the solver's), so a few hundred iterations
    usually do.  With ``inverse`` (an approximate (A A^T)^-1, ``amg_inverse``): conjugate
    gradients on A A^T y = r preconditioned by it, delta = A^T y (the same minimum-norm
    solution; its residual is CG's).  Where these stall (ill-conditioned, near-isostatic
    networks): a dense least-squares solve for small systems, else regularised normal
    equations factorised once with iterative refinement on the true residual.
    """
    delta = np.zeros(A.shape[1])
    res = np.asarray(r, float).copy()
    if inverse is not None:
        # A A^T + delta I as amg_inverse regularises it: A A^T is singular (translations,
        # empty rows), and the preconditioner's 1/delta on its null space would break CG
        n = A.shape[0]
        lift = 1e-8 * max(float(A.multiply(A).sum()) / n, 1e-300)
        normal = spla.LinearOperator((n, n), matvec=lambda y: A @ (A.T @ y) + lift * y, dtype=float)
        precond = spla.LinearOperator((n, n), matvec=inverse, dtype=float)
    for _ in range(4):
        if np.linalg.norm(res, np.inf) <= target:
            return delta
        # |res|_inf <= |res|_2: a 2-norm 10x below the target is enough (the loop checks
        # the true residual); asking 1e-3x cost 2.5-3x the iterations for nothing
        rel = 0.1 * target / max(np.linalg.norm(res), 1e-300)
        if inverse is not None:
            step = A.T @ spla.cg(normal, res, rtol=rel, atol=0.0, maxiter=1000, M=precond)[0]
        else:
            step = spla.lsqr(A, res, atol=0.0, btol=rel, iter_lim=max(1000, 2 * A.shape[1]))[0]
        delta += step
        res = r - A @ delta
    if np.linalg.norm(res, np.inf) <= target:
        return delta
    if A.shape[1] <= 3000:
        delta += np.linalg.lstsq(A.toarray(), res, rcond=None)[0]
        return delta
    AAt = (A @ A.T).tocsc()
    eps = 1e-12 * max(float(AAt.diagonal().max()), 1e-300)
    lu = spla.splu((AAt + eps * sp.identity(AAt.shape[0], format="csc")).tocsc())
    for _ in range(20):
        if np.linalg.norm(res, np.inf) <= target:
            break
        delta += A.T @ lu.solve(res)
        res = r - A @ delta
    return delta


def _structure(f, friction, tau):
    """Per contact: orthonormal basis (D, k_c) of the directions the polish may move in.

    ``apex`` (k = 0): a force of size <= tau on or past the boundary: set to zero.
    Linear sets: active rows (a . f <= tau) become equalities (the face through f).
    Exact cone: a force within tau of the surface moves in the cone's tangent plane
    at f (a first-order move: it leaves the cone by |delta|^2 / |f| only, removed by
    the final projection).  ``None``: interior, all D directions free.
    """
    C, D = f.shape
    mag = np.linalg.norm(f, axis=1)
    small = mag <= tau
    bases = [None] * C
    if friction.is_cone:
        r = np.linalg.norm(f[:, 1:], axis=1)
        margin = friction.mu * f[:, 0] - r
        near = margin <= tau * np.sqrt(1 + friction.mu ** 2)
        apex = small & near                    # a tiny force at (or past) the surface: zero
        surface = ~apex & near & (r > 0)
        for c in np.flatnonzero(surface):
            u = f[c, 1:] / r[c]
            outward = np.concatenate([[-friction.mu], u]) / np.sqrt(1 + friction.mu ** 2)
            _, _, vt = np.linalg.svd(outward[None, :])
            bases[c] = vt[1:].T
    else:
        A = friction.rows
        g = f @ A.T / np.linalg.norm(A, axis=1)
        active = g <= tau
        apex = small & active.any(axis=1)
        for c in np.flatnonzero(~apex & active.any(axis=1)):
            rows = A[active[c]]
            _, s, vt = np.linalg.svd(rows)
            rank = int(np.sum(s > 1e-12 * s[0]))
            bases[c] = vt[rank:].T if rank < D else np.zeros((D, 0))
    return apex, bases


def _basis_matrix(apex, bases, C, D):
    """Sparse B (D*C, K): F = B z with z the free coordinates of every contact."""
    rows, cols, vals = [], [], []
    k = 0
    for c in range(C):
        if apex[c]:
            continue
        Bc = bases[c]
        if Bc is None:
            for a in range(D):
                rows.append(a * C + c)
                cols.append(k)
                vals.append(1.0)
                k += 1
            continue
        for m in range(Bc.shape[1]):
            for a in range(D):
                if Bc[a, m] != 0.0:
                    rows.append(a * C + c)
                    cols.append(k)
                    vals.append(Bc[a, m])
            k += 1
    return sp.csr_matrix((vals, (rows, cols)), shape=(D * C, k))


def _admissible(G, friction, D, C):
    """G with each contact force projected onto its admissible set (exact cone only;
    faces of linear sets are kept exactly by the polish's structure)."""
    if not friction.is_cone:
        return G
    f = project_cone(_contacts_view(G, D, C), friction.mu)
    return f.T.ravel()


def polish(F, M, basis, friction, scale, rtol=RTOL, taus=(1e-9, 1e-7, 1e-11, 1e-5), inverse=None):
    """Snap F onto the exact solution set; returns (F, residual, violation, ok, note).
    ``inverse``: an approximate (M M^T)^-1 for the minimum-norm steps (``min_norm_solution``)."""
    D, C = basis.dim, basis.n_contacts

    def quality(G):
        mean = contact_force_magnitude(G, basis).mean()
        res = max_residual(G, basis)
        viol = float(friction.distance(_contacts_view(G, D, C)).max())
        return mean, res, viol

    best = None
    candidates = [(f"polished (structure threshold {tau:g} x scale)", None, tau) for tau in taus]
    candidates += [("solver solution as it is (polish did not improve it)", np.array(F, float), None)]
    for note, G, tau in candidates:
        for _ in range(1 if tau is None else 6):
            if tau is not None:
                G = np.array(F, float) if G is None else G    # iterate from the last move
                apex, bases = _structure(_contacts_view(G, D, C), friction, tau * scale)
                B = _basis_matrix(apex, bases, C, D)
                z = B.T @ G
                Mr = (M @ B).tocsr()
                z += min_norm_solution(Mr, -(Mr @ z), 0.1 * rtol * max(np.abs(z).mean(), 1e-300), inverse)
                G = _admissible(B @ z, friction, D, C)
            mean, res, viol = quality(G)
            if mean == 0.0:
                return G, 0.0, 0.0, True, "all contact forces vanish"
            if best is None or max(res, viol) / mean < best[0]:
                best = (max(res, viol) / mean, G, res, viol)
            if res <= rtol * mean and viol <= rtol * mean:
                return G, res, viol, True, note
    rel, G, res, viol = best
    return G, res, viol, False, (f"polish failed: best residual {res:.3g}, violation {viol:.3g} "
                                 f"({rel:.3g} x <f_c>)")


# ----------------------------------------------------------------------------- driver

_CLARABEL_FAIL = {"PrimalInfeasible": "infeasible", "AlmostPrimalInfeasible": "infeasible",
                  "DualInfeasible": "numerical-failure", "AlmostDualInfeasible": "numerical-failure"}


class ForceBalance:
    """Force balance on one frame's contact basis, with reusable set-up for ensembles.

    ``fb = ForceBalance(basis, mu=1.0, method="dual"); sol = fb.solve(F0)``.

    ``precondition`` (method dual): "amg" (``amg_inverse``, built once per frame and
    shared by its solutions and the polish), "none", or "auto": amg for 2D networks of at
    least AMG_MIN_CONTACTS_2D contacts, where it is measured faster.
    """

    def __init__(self, basis, mu=float("inf"), method="dual", coulomb="exact", tol=1e-10,
                 rtol=RTOL, precondition="auto"):
        checks.choice(method, "method", METHODS)
        checks.choice(precondition, "precondition", ("auto", "amg", "none"))
        tol = checks.tolerance(tol, "tol")
        mu = checks.friction(mu, "mu")
        if method == "dual" and coulomb == "linear" and basis.dim == 3 and np.isfinite(mu) and mu > 0:
            raise checks.OptionError("coulomb", coulomb, "exact with method dual",
                                     "coulomb linear: method dual projects onto the exact cone; the "
                                     "linearised 3D Coulomb set needs method cone (or nullspace, direct)")
        t0 = time.perf_counter()
        self.basis, self.method, self.rtol = basis, method, rtol
        self.friction = Friction(basis.dim, float(mu), coulomb)
        self.M = equilibrium_matrix(basis)
        self.C = basis.n_contacts
        self.tol = tol
        self.precondition = precondition == "amg" or (
            precondition == "auto" and basis.dim == 2 and self.C >= AMG_MIN_CONTACTS_2D)
        self._inverse = None                       # built at the first dual solve
        self._cone = ConeSolver(self.M, self.friction, self.C, tol) if method == "cone" else None
        self._cvxpy = None
        if method == "cvxpy":
            # cvxpy takes ~1 s to import: only for this method
            from analysis.forces.cvxpy_model import CvxpyProjection
            self._cvxpy = CvxpyProjection(self.M, self.friction, self.C, tol)
        self._nullspace = NullSpace(self.M) if method == "nullspace" else None
        self.setup_time = time.perf_counter() - t0

    def solve(self, F0):
        """Solve from the initial guess F0.  ``dual`` falls back to the interior-point
        ``cone`` solve of the same projection when it fails: on nearly degenerate
        admissible sets (a thin cone of solutions, e.g. close to the frictional jamming
        threshold) the dual's L-BFGS can stall where Clarabel still converges."""
        sol = self._solve(F0, self.method)
        if self.method == "dual" and sol.status == "numerical-failure":
            if self._cone is None:
                t0 = time.perf_counter()
                self._cone = ConeSolver(self.M, self.friction, self.C, self.tol)
                self.setup_time += time.perf_counter() - t0
            first = sol
            sol = self._solve(F0, "cone")
            sol.message = f"dual failed ({first.message}); cone fallback: {sol.message}"
            for k, v in first.timings.items():
                if k in ("solve", "polish"):
                    sol.timings[k] = sol.timings.get(k, 0.0) + v
        return sol

    @property
    def null_space_dim(self):
        """D_ns when the method computed it (nullspace), else None."""
        return self._nullspace.dimension if self._nullspace is not None else None

    def _solve(self, F0, method):
        D, C = self.basis.dim, self.C
        if method == "dual" and self.precondition and self._inverse is None:
            t_amg = time.perf_counter()            # set-up, once per frame
            self._inverse = amg_inverse(self.M, self.basis.rows_per_particle)
            self.setup_time += time.perf_counter() - t_amg
        F0 = np.asarray(F0, float).reshape(D * C)
        if not np.all(np.isfinite(F0)):
            raise ValueError("initial guess has non-finite entries")
        scale = float(contact_force_magnitude(F0, self.basis).mean())
        if not scale > 0:
            raise ValueError("initial guess is zero: it sets the force scale and must not vanish")
        t0 = time.perf_counter()
        guess = F0 / scale         # solve at unit scale: results are scale-invariant
        status_msg = ""
        if method == "cone":
            F, status_msg, nit = self._cone.solve(guess)
            if status_msg in _CLARABEL_FAIL or not np.all(np.isfinite(F)):
                return ForceSolution(_CLARABEL_FAIL.get(status_msg, "numerical-failure"),
                                     f"Clarabel: {status_msg}", None, scale=scale, iterations=nit,
                                     timings={"setup": self.setup_time,
                                              "solve": time.perf_counter() - t0})
            status_msg = f"Clarabel: {status_msg}"
        elif method == "cvxpy":
            F, failure, status_msg, nit = self._cvxpy.solve(guess)
            if failure:
                return ForceSolution(failure, status_msg, None, scale=scale, iterations=nit,
                                     timings={"setup": self.setup_time,
                                              "solve": time.perf_counter() - t0})
        elif method == "dual":
            with threadpool_limits(limits=1, user_api="blas"):
                F, status_msg, nit, state, _ = _solve_dual(self.M, guess, self.friction, C, inverse=self._inverse)
            if state == "iteration limit":
                # not converged: its F is no answer (polished, it can collapse to zero and
                # read as unjammed where the network is jammed); solve() falls back to cone
                return ForceSolution("numerical-failure", status_msg, None, scale=scale, iterations=nit,
                                     timings={"setup": self.setup_time,
                                              "solve": time.perf_counter() - t0})
        elif method == "nullspace":
            F, status_msg, nit = _solve_nullspace(self._nullspace, guess, self.friction, C)
        else:
            F, status_msg, nit = _solve_direct(self.M, guess, self.friction, C)
        t1 = time.perf_counter()
        unpolished = max_residual(F, self.basis) if np.all(np.isfinite(F)) else float("nan")
        if not np.all(np.isfinite(F)):
            return ForceSolution("numerical-failure", f"{status_msg}; non-finite forces", None,
                                 scale=scale, iterations=nit)
        if contact_force_magnitude(F, self.basis).mean() <= UNJAMMED:
            # the projection collapsed: the forces left are the solver's rounding
            F, res, viol, ok, note = np.zeros(D * C), 0.0, 0.0, True, "forces collapse to zero"
        else:
            with threadpool_limits(limits=1, user_api="blas"):
                F, res, viol, ok, note = polish(F, self.M, self.basis, self.friction, 1.0, self.rtol,
                                                inverse=self._inverse if method == "dual" else None)
        t2 = time.perf_counter()
        mean = float(contact_force_magnitude(F, self.basis).mean())
        timings = {"setup": self.setup_time, "solve": t1 - t0, "polish": t2 - t1,
                   "total": self.setup_time + t2 - t0}
        common = dict(scale=scale, timings=timings, iterations=nit,
                      residual_unpolished=unpolished * scale)
        if not ok:
            return ForceSolution("numerical-failure", f"{status_msg}; {note}", None,
                                 residual=res * scale, rel_residual=res / mean,
                                 violation=viol * scale, mean_force=mean * scale, **common)
        if mean == 0.0:
            return ForceSolution("unjammed", f"{status_msg}; only F = 0 is balanced at this scale",
                                 np.zeros(D * C), residual=0.0, rel_residual=0.0, violation=0.0,
                                 mean_force=0.0, **common)
        return ForceSolution("solved", f"{status_msg}; {note}", F * scale, residual=res * scale,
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

