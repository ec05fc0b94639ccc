"""The load-bearing backbone: the contacts that carry a non-zero normal force in at least
one admissible balanced solution (M F = 0, f_n >= 0, Coulomb), in 2D and 3D.

The admissible balanced forces form a convex cone K; its support S (the contacts with
f_n > 0 somewhere in K) is found by rounds of one conic program each (Clarabel):

    round k:  maximise  sum_{c in U_k} t_c - (eps / 2C) |F|^2
              over F in K,  0 <= t_c <= f_n,c,  t_c <= CAP,

with U_k the contacts not yet found.  The cap makes any load above CAP count in full, so
one solution loads every contact it can without trading one against another; the small
quadratic term makes the program strictly convex and bounded, which keeps the
interior-point solver accurate on nearly degenerate networks (a linear program there
has no interior: the contacts outside S are zero in every solution).  The contacts a
round loads above IN of its largest force component are then **certified** before they
count: the sum of the rounds' solutions, with f_n of every contact not found set to
zero, is polished like every force solution (balance to 1e-12 of the mean force, every
contact admissible); a contact counts only where the polished solution still loads it
above IN of its largest component.  A contact the solver loads only within its
tolerance does not survive the polish.

The ratio r_c of a contact is the largest f_n,c / (largest force component) over K.
A round's optimum Q bounds the ratio of every contact it looks at: the solution that
loads c at r_c, scaled by alpha >= 0 (its components are at most alpha), is feasible
with t_c = min(CAP, alpha r_c) and a cost of at most alpha^2 eps D / 2 (|F|^2 <= D C
alpha^2); its best alpha gives r_c^2 / (2 eps D) when r_c^2 <= eps D CAP and at least
CAP / 2 otherwise, so r_c <= sqrt(2 eps D Q) whenever Q < CAP / 2.  The same holds
for a relaxation of the next round: the balance of only the particles that the contacts
not yet found touch, over only those particles' contacts (any admissible solution,
restricted to them, is feasible there at no greater cost).  That small program is
solved first after each round that certifies contacts; on AQS frames its bound is as
tight as the full round's (the contacts left out are out by their own particles'
balance: rattlers, two-contact particles), so a jammed frame takes one full round.  The
rounds stop when a bound is <= EXCLUDE (nothing left can carry more), or when a round
certifies nothing new (then, after one solve at a 100x tighter tolerance, the frame is
a ``numerical-failure`` naming the bound it reached):

    a contact is out only when no admissible solution loads it above EXCLUDE = 1e-5 of
    that solution's largest force component, and in only when a certified solution
    loads it above IN = 1e-8 of its own.

A contact loadable only between the two may fall either way.  At mu = inf a contact
whose f_n is zero in every solution is out although its f_t is unbounded: the backbone
is about normal forces.  The tests check the exclusions contact by contact with an
independent solver (each f_n maximised alone by HiGHS) on real AQS frames and on a force
amplifier (a toggle in a crystal) whose one contact can be loaded only at 1e-2, 1e-3 or
1e-4 of the largest force.
"""

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from analysis.forces.equilibrium import contact_basis, equilibrium_matrix, max_residual
from analysis.forces.friction import Friction
from analysis.forces.methods.cone import clarabel_settings, cone_problem
from analysis.forces.polish import polish
from analysis.io import checks
from analysis.io.statuses import NUMERICAL_FAILURE, SOLVED, UNJAMMED

IN = 1e-8          # f_n,c > IN x (largest component) in a certified solution: in the backbone
EXCLUDE = 1e-5     # a contact left out cannot carry more than this of the largest force
REGULARISE = 1e-4  # eps: the strictly convex program's (eps / 2C) |F|^2
CAP = 1e-3         # t_c <= CAP: any load above CAP counts in full (module docstring)
MAX_ROUNDS = 100   # each round certifies >= 1 new contact; measured: 2 rounds on AQS frames


@dataclass
class Backbone:
    """The backbone of one frame."""

    status: str                 # solved | unjammed (empty backbone) | numerical-failure
    message: str
    contact: np.ndarray         # (C,) bool: carries f_n > 0 in some admissible solution
    particle: np.ndarray        # (N,) bool: touches a backbone contact
    t: np.ndarray               # (C,) largest f_n,c / (largest component) of the rounds' solutions
    certificate: np.ndarray | None   # polished admissible balanced F, f_n > 0 on the backbone
    rel_residual: float         # the certificate's max particle residual / its mean |F_c|
    wall_time_s: float
    rounds: int = 0             # conic programs solved
    exclusion_bound: float = float("nan")   # V of the last round: no contact out is loadable above it

    @property
    def n_contacts(self):
        return int(self.contact.sum())

    @property
    def n_particles(self):
        return int(self.particle.sum())

    @property
    def z(self):
        """Mean contact number of the backbone particles (2 C_b / N_b; 0 when empty)."""
        return 2.0 * self.n_contacts / self.n_particles if self.n_particles else 0.0


def _empty(frame, status, message, t0, t=None, rounds=0, bound=float("nan")):
    C, N = frame.n_contacts, frame.n_particles
    return Backbone(status, message, np.zeros(C, bool), np.zeros(N, bool),
                    np.zeros(C) if t is None else t, None, float("nan"), time.perf_counter() - t0,
                    rounds, bound)


def _program(M, friction, C):
    """Clarabel data (A, b, cones) over x = (F, t): F in K, 0 <= t <= f_n and t <= CAP.
    f_n >= 0 is in K, but at finite mu only as the sum of the rows mu f_n -+ f_t >= 0
    (2D, linearised 3D), which a solver's tolerance then lets f_n miss by tol / mu: it is
    added as a row of its own there (at mu = inf it is K's one row, and a duplicate row
    slows the interior-point method)."""
    import clarabel

    D = friction.dim
    A_F, b_F, cones = cone_problem(M, friction, C)
    pick_fn = sp.hstack([sp.identity(C), sp.csr_matrix((C, (D - 1) * C))]).tocsr()
    tee = sp.identity(C, format="csr")
    none = sp.csr_matrix((C, D * C))
    rows = [sp.hstack([A_F, sp.csr_matrix((A_F.shape[0], C))]),
            sp.hstack([-pick_fn, tee]),                            # t - f_n <= 0
            sp.hstack([none, tee]),                                # t <= CAP
            sp.hstack([none, -tee])]                               # -t <= 0
    b = [b_F, np.zeros(C), np.full(C, CAP), np.zeros(C)]
    if np.isfinite(friction.mu) and not friction.is_cone and not friction.frictionless:
        rows.append(sp.hstack([-pick_fn, sp.csr_matrix((C, C))]))  # -f_n <= 0 (mu = 0's rows have it)
        b.append(np.zeros(C))
    A = sp.vstack(rows).tocsc()
    return A, np.concatenate(b), cones + [clarabel.NonnegativeConeT(A.shape[0] - A_F.shape[0])]


def backbone(frame, mu=float("inf"), coulomb="exact", tol=1e-10, where="frame"):
    """The load-bearing backbone of one frame at friction ``mu`` (see module docstring)."""
    import clarabel

    t0 = time.perf_counter()
    friction = Friction(frame.dim, checks.friction(mu, "mu"), coulomb)
    tol = checks.tolerance(tol, "tol")
    if frame.n_contacts == 0:
        return _empty(frame, UNJAMMED, "no contacts", t0)
    basis = contact_basis(frame, where)
    D, C = basis.dim, basis.n_contacts
    M = equilibrium_matrix(basis)
    A, b, cones = _program(M, friction, C)
    P = sp.block_diag([(REGULARISE / C) * sp.identity(D * C), sp.csc_matrix((C, C))], format="csc")

    def solve(found, tol):
        """(F scaled to a largest component of 1, the bound on the ratio of every contact
        not in ``found``) of one round, or a failure message."""
        q = np.zeros((D + 1) * C)
        q[D * C:][~found] = -1.0
        sol = clarabel.DefaultSolver(P, q, A, b, cones, clarabel_settings(tol, fast_kkt=True)).solve()
        x = np.asarray(sol.x)[:D * C]
        if str(sol.status) not in ("Solved", "AlmostSolved") or not np.all(np.isfinite(x)):
            return None, None, f"Clarabel {sol.status}"
        return x / max(float(np.abs(x).max()), 1e-300), _exclusion_bound(sol, D), ""

    found = np.zeros(C, bool)
    scope = "a full round"                 # which program gave the exclusion bound
    best = np.zeros(C)                     # largest f_n,c / max |F| of the rounds' solutions
    certificate = np.zeros(D * C)          # exactly balanced, admissible, loads every contact found
    note = ""
    for rounds in range(1, MAX_ROUNDS + 1):
        for round_tol in (tol, tol * 1e-2):     # a bound above EXCLUDE from solver noise: once tighter
            x, bound, failure = solve(found, round_tol)
            if x is None:
                return _empty(frame, NUMERICAL_FAILURE, f"round {rounds}: {failure}", t0, best, rounds)
            np.maximum(best, x[:C], out=best)
            new = np.zeros(C, bool)
            if bound <= EXCLUDE:    # no contact left can carry more: the search ends here
                break
            candidates = ~found & (x[:C] > IN)
            if candidates.any():
                G, ok, note = _certify(certificate + x, found | candidates, M, basis, friction)
                new = candidates & ok
            if new.any():
                break
        if not new.any():        # the bound decides
            break
        found |= new
        certificate = G
        if found.all():
            bound, scope = 0.0, "every contact in"
            break
        local = _local_bound(M, basis, friction, found, tol)
        if local <= EXCLUDE:     # the contacts left out are out by their own particles' balance
            bound, scope = local, "their particles' balance alone"
            break
    else:
        return _empty(frame, NUMERICAL_FAILURE, f"{MAX_ROUNDS} rounds did not end", t0, best, rounds)
    if not found.all() and bound > EXCLUDE:
        return _empty(frame, NUMERICAL_FAILURE, f"round {rounds}: the contacts not found can carry up to "
                      f"{bound:.3g} > EXCLUDE = {EXCLUDE:g} of the largest force, but no solution loading "
                      f"them could be certified", t0, best, rounds, bound)
    if not found.any():
        return _empty(frame, UNJAMMED, f"no contact carries force (bound {bound:.2g}; "
                      f"{rounds} round)", t0, best, rounds, bound)
    mean = float(np.mean(np.linalg.norm(certificate.reshape(D, C), axis=0)))
    return Backbone(SOLVED, f"{rounds} rounds, exclusion bound {bound:.2g} ({scope}); certificate {note}",
                    found, _particles(frame, found), best, certificate,
                    max_residual(certificate, basis) / mean, time.perf_counter() - t0, rounds, bound)


def _local_bound(M, basis, friction, found, tol):
    """The exclusion bound of the contacts not ``found`` from a relaxation of the next
    round: only the balance of the particles they touch, only the contacts of those
    particles (the rest of the network's constraints dropped).  Any admissible solution,
    restricted to those contacts, is feasible there at no greater cost, so its optimum
    bounds the ratio of every contact left out as a full round's does (module
    docstring); on AQS frames it is as tight as the full round's, on a far smaller
    problem (docs/performance.md).  Returns inf where Clarabel gives no answer."""
    import clarabel

    D, C, R = basis.dim, basis.n_contacts, basis.rows_per_particle
    ij = basis.contacts
    touched = np.zeros(basis.n_particles, bool)
    touched[ij[~found].ravel()] = True
    local = np.flatnonzero(touched[ij[:, 0]] | touched[ij[:, 1]])
    rows = (np.flatnonzero(touched)[:, None] * R + np.arange(R)).ravel()
    cols = (np.arange(D)[:, None] * C + local).ravel()
    n = local.size
    A, b, cones = _program(M[rows][:, cols], friction, n)
    # the full program's regulariser (eps / C, C all contacts): the bound's cost argument holds
    P = sp.block_diag([(REGULARISE / C) * sp.identity(D * n), sp.csc_matrix((n, n))], format="csc")
    q = np.zeros((D + 1) * n)
    q[D * n:][~found[local]] = -1.0
    sol = clarabel.DefaultSolver(P, q, A, b, cones, clarabel_settings(tol, fast_kkt=True)).solve()
    return _exclusion_bound(sol, D) if str(sol.status) in ("Solved", "AlmostSolved") else float("inf")


def _exclusion_bound(sol, D):
    """The bound sqrt(2 eps D Q) on the ratio of every contact a program's objective
    counts, Q its optimum (the larger of the primal value and the dual bound; module
    docstring); inf where Q >= CAP / 2."""
    optimum = float(max(-sol.obj_val, -sol.obj_val_dual, 0.0))
    return float(np.sqrt(2.0 * REGULARISE * D * optimum)) if optimum < CAP / 2 else float("inf")


def _certify(F, support, M, basis, friction):
    """Polish F with the contacts outside ``support`` unloaded: (G scaled to a largest
    component of 1, the contacts it loads above IN, note).  G balances every particle
    to 1e-12 of the mean force and is admissible, so each contact it loads is certified;
    a contact loaded only within the solver's tolerance is unloaded by it."""
    D, C = basis.dim, basis.n_contacts
    F = F.reshape(D, C).copy()
    F[0, ~support] = 0.0
    if np.isfinite(friction.mu):      # f_n = 0 forces f_t = 0; at mu = inf f_t stays free
        F[1:, ~support] = 0.0
    F = F.ravel()
    scale = float(np.mean(np.linalg.norm(F.reshape(D, C)[:, support], axis=0)))
    G, _, _, ok, note = polish(F / scale, M, basis, friction, 1.0)
    if not ok or not np.any(G):          # (a polish that collapses F to zero certifies nothing)
        return F, np.zeros(C, bool), note
    G = G / np.abs(G).max()
    return G, G[:C] > IN, note


def _particles(frame, contact):
    out = np.zeros(frame.n_particles, bool)
    out[np.asarray(frame.contacts)[contact].ravel()] = True
    return out
