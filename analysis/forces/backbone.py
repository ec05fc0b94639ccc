"""The load-bearing backbone: the contacts that carry a non-zero normal force in at least
one admissible balanced solution (M F = 0, f_n >= 0, Coulomb), in 2D and 3D.

The admissible balanced forces form a convex cone K; its support S (the contacts with
f_n > 0 somewhere in K) is found by rounds of one conic program each, on forces in the
box |F components| <= 1 (K is a cone: every solution scales into the box, so the box
excludes nothing; the ratio r_c of a contact below is its f_n over the largest force
component of the same solution):

    round k:  maximise  sum_{c in U_k} t_c - (eps / 2C) |F|^2
              over F in K, |F| <= 1,  0 <= t_c <= f_n,c,  t_c <= CAP,

with U_k the contacts not yet found.  The cap makes any load above CAP count in full, so
one solution loads every contact it can without trading one against another (the
average of one solution per contact loads each at r_c / |S|); the small quadratic term
makes the program strictly convex, which keeps the interior-point solver accurate on
nearly degenerate networks (a linear program there has no interior: the contacts
outside S are zero in every solution).  The contacts a round loads above IN are then
**certified** before they count: the sum of the rounds' solutions, with f_n of every
contact not found set to zero, is polished like every force solution (balance to 1e-12
of the mean force, every contact admissible); a contact counts only where the polished
solution still loads it above IN of its largest component.  A contact the solver loads
only within its tolerance does not survive the polish.

The rounds stop when a round certifies nothing new.  That round's optimum Q bounds
every contact left out: a contact with ratio r <= CAP is alone a feasible point of value
at least min(r^2 / (2 eps D), r / 2) (scale its solution by alpha <= 1: the gain alpha r
against the cost alpha^2 (eps / 2C) |F|^2 <= alpha^2 eps D / 2), so r <= max(sqrt(2 eps
D Q), 2 Q); a contact with r > CAP would give Q > CAP - eps D / 2.  A frame is
``solved`` only when that bound is <= EXCLUDE:

    a contact is out only when no admissible solution loads it above EXCLUDE = 1e-5 of
    that solution's largest force component, and in only when a certified solution loads
    it above IN = 1e-8 of its own.

A contact loadable only between the two may fall either way, and where the solver cannot
separate them the frame is a ``numerical-failure`` (it says the bound it reached).  At
mu = inf a contact whose f_n is zero in every solution is out although its f_t is
unbounded: the backbone is about normal forces.  The tests check the exclusions contact
by contact with an independent solver (each f_n maximised alone by HiGHS), and contacts
that can be loaded only at 1e-2, 1e-3, 1e-4 and 3e-5 of the largest force.
"""

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from analysis.forces.balance import clarabel_settings, cone_problem, polish
from analysis.forces.equilibrium import contact_basis, equilibrium_matrix, max_residual
from analysis.forces.friction import Friction
from analysis.io import checks

IN = 1e-8          # f_n,c > IN in a round's certified solution (box |F| <= 1): in the backbone
EXCLUDE = 1e-5     # a contact left out cannot carry more than this of the largest force
REGULARISE = 1e-4  # eps: the strictly convex program's (eps / 2C) |F|^2
CAP = 1e-3         # t_c <= CAP: any load above CAP counts in full (> eps D / 2: module docstring)
MAX_ROUNDS = 100   # each round certifies >= 1 new contact; measured: 2 rounds on AQS frames


@dataclass
class Backbone:
    """The backbone of one frame."""

    status: str                 # solved | unjammed (empty backbone) | numerical-failure
    message: str
    contact: np.ndarray         # (C,) bool: carries f_n > 0 in some admissible solution
    particle: np.ndarray        # (N,) bool: touches a backbone contact
    t: np.ndarray               # (C,) largest f_n,c over the rounds' solutions (box |F| <= 1)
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


def _box_program(M, friction, C):
    """Clarabel data (A, b, cones) over x = (F, t): F in K, |F components| <= 1,
    0 <= t <= f_n and t <= CAP.  f_n >= 0 is in K, but at small mu only as the sum of
    the rows mu f_n -+ f_t >= 0, which a solver's tolerance then lets f_n miss by tol / mu:
    it is added as a row of its own."""
    import clarabel

    D = friction.dim
    A_F, b_F, cones = cone_problem(M, friction, C)
    eye = sp.identity(D * C, format="csr")
    pad = sp.csr_matrix((A_F.shape[0], C))
    tee = sp.identity(C, format="csr")
    none = sp.csr_matrix((C, D * C))
    rows = [sp.hstack([A_F, pad]),
            sp.hstack([eye, sp.csr_matrix((D * C, C))]),          # F <= 1
            sp.hstack([-eye[C:], sp.csr_matrix(((D - 1) * C, C))]),  # -f_t <= 1
            sp.hstack([-eye[:C], sp.csr_matrix((C, C))]),          # -f_n <= 0
            sp.hstack([-eye[:C], tee]),                            # t - f_n <= 0
            sp.hstack([none, tee]),                                # t <= CAP
            sp.hstack([none, -tee])]                               # -t <= 0
    A = sp.vstack(rows).tocsc()
    b = np.concatenate([b_F, np.ones(D * C), np.ones((D - 1) * C), np.zeros(C), np.zeros(C),
                        np.full(C, CAP), np.zeros(C)])
    return A, b, cones + [clarabel.NonnegativeConeT(2 * D * C + 3 * C)]


def backbone(frame, mu=float("inf"), coulomb="exact", tol=1e-9, where="frame"):
    """The load-bearing backbone of one frame at friction ``mu`` (see module docstring)."""
    import clarabel

    t0 = time.perf_counter()
    friction = Friction(frame.dim, checks.friction(mu, "mu"), coulomb)
    tol = checks.tolerance(tol, "tol")
    if frame.n_contacts == 0:
        return _empty(frame, "unjammed", "no contacts", t0)
    basis = contact_basis(frame, where)
    D, C = basis.dim, basis.n_contacts
    M = equilibrium_matrix(basis)
    A, b, cones = _box_program(M, friction, C)
    P = sp.block_diag([(REGULARISE / C) * sp.identity(D * C), sp.csc_matrix((C, C))], format="csc")
    settings = clarabel_settings(tol)
    found = np.zeros(C, bool)
    best = np.zeros(C)                     # largest f_n,c of the rounds' solutions
    certificate = np.zeros(D * C)          # exactly balanced, admissible, loads every contact found
    note = ""
    for rounds in range(1, MAX_ROUNDS + 1):
        q = np.zeros((D + 1) * C)
        q[D * C:][~found] = -1.0
        sol = clarabel.DefaultSolver(P, q, A, b, cones, settings).solve()
        status = str(sol.status)
        x = np.asarray(sol.x)[:D * C]
        if status not in ("Solved", "AlmostSolved") or not np.all(np.isfinite(x)):
            return _empty(frame, "numerical-failure", f"round {rounds}: Clarabel {status}", t0, best, rounds)
        fn = x[:C]
        np.maximum(best, fn, out=best)
        # the round's optimum Q (the larger of the primal value and the dual bound) bounds
        # the ratio of every contact not yet found (module docstring)
        optimum = float(max(-sol.obj_val, -sol.obj_val_dual, 0.0))
        bound = float(max(np.sqrt(2.0 * REGULARISE * D * optimum), 2.0 * optimum))
        candidates = ~found & (fn > IN)
        if not candidates.any():
            break
        G, ok, note = _certify(certificate + x, found | candidates, M, basis, friction)
        new = candidates & ok
        if not new.any():        # loaded only within the solver's tolerance: left to V
            break
        found |= new
        certificate = G
        if found.all():
            bound = 0.0
            break
    else:
        return _empty(frame, "numerical-failure", f"{MAX_ROUNDS} rounds did not end", t0, best, rounds)
    if not found.all() and bound > EXCLUDE:
        return _empty(frame, "numerical-failure", f"round {rounds}: the contacts not found can carry up to "
                      f"{bound:.3g} > EXCLUDE = {EXCLUDE:g} of the largest force, but no solution loading "
                      f"them could be certified", t0, best, rounds, bound)
    if not found.any():
        return _empty(frame, "unjammed", f"no contact carries force (optimum {bound:.2g}; "
                      f"{rounds} round)", t0, best, rounds, bound)
    mean = float(np.mean(np.linalg.norm(certificate.reshape(D, C), axis=0)))
    return Backbone("solved", f"{rounds} rounds, exclusion bound {bound:.2g}; certificate {note}",
                    found, _particles(frame, found), best, certificate,
                    max_residual(certificate, basis) / mean, time.perf_counter() - t0, rounds, bound)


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
    if not ok:
        return F, np.zeros(C, bool), note
    G = G / np.abs(G).max()
    return G, G[:C] > IN, note


def _particles(frame, contact):
    out = np.zeros(frame.n_particles, bool)
    out[np.asarray(frame.contacts)[contact].ravel()] = True
    return out
