"""The polish every method's answer gets: contacts whose force vanishes at the scale are
set to zero, contacts on the Coulomb surface keep their direction, and a minimum-norm
correction inside that structure removes the residual, so that a stored solution has max
per-particle residual <= rtol x mean contact force with the constraints holding to the
same relative tolerance."""

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from analysis.forces.equilibrium import contact_force_magnitude, max_residual
from analysis.forces.friction import contacts_view, project_cone

RTOL = 1e-12             # stored solutions: residual and violations <= RTOL x <f_c>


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
    f = project_cone(contacts_view(G, D, C), friction.mu)
    return f.T.ravel()


def polish(F, M, basis, friction, scale, rtol=RTOL, taus=(1e-9, 1e-7, 1e-11, 1e-5), inverse=None):
    """Snap F onto the exact solution set; returns (F, residual, violation, ok, note).
    ``inverse``: an approximate (M M^T)^-1 for the minimum-norm steps (``min_norm_solution``)."""
    D, C = basis.dim, basis.n_contacts

    def quality(G):
        mean = contact_force_magnitude(G, basis).mean()
        res = max_residual(G, basis)
        viol = float(friction.distance(contacts_view(G, D, C)).max())
        return mean, res, viol

    best = None
    candidates = [(f"polished (structure threshold {tau:g} x scale)", None, tau) for tau in taus]
    candidates += [("solver solution as it is (polish did not improve it)", np.array(F, float), None)]
    for note, G, tau in candidates:
        for _ in range(1 if tau is None else 6):
            if tau is not None:
                G = np.array(F, float) if G is None else G    # iterate from the last move
                apex, bases = _structure(contacts_view(G, D, C), friction, tau * scale)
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
