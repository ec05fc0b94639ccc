"""The load-bearing backbone: the contacts that carry a non-zero normal force in at least
one admissible balanced solution (M F = 0, f_n >= 0, Coulomb), in 2D and 3D.

The admissible balanced forces form a convex cone K; its support S (the contacts with
f_n > 0 somewhere in K) is what one conic program finds:

    maximise  sum_c t_c - (eps / 2C) |F|^2   subject to   F in K,  t_c <= f_n,c,  t_c <= 1.

Without the small quadratic term the optimal t is unique and is the indicator of S (K
is a cone: solutions that each load one contact of S scale and sum into one with
f_n >= 1 on all of S, while t_c <= f_n,c = 0 elsewhere in every solution), but F is
unbounded along K and the interior-point solver loses accuracy on nearly degenerate
networks (the accuracy sweep's hard case: t spread over (0, 1), no convergence at
mu = inf).  With it (eps = REGULARISE = 1e-4) the problem is strictly convex and bounded;
every contact of S still gets t_c > 0 (raising f_n,c from 0 gains 1 per unit and costs
nothing to first order), contacts outside S get t_c <= 0.  The tolerance this states:
a contact is counted in when t_c > IN = 1e-6, i.e. when it can carry a normal force of
at least ~1e-6 of the cap while the whole network's forces stay of order one; a contact
that can only be loaded at forces ~1e4 sqrt(C) times larger elsewhere would be counted
out.  Inclusion is certified exactly: the solver's F, polished like every force
solution (balance to 1e-12 of the mean force, every contact admissible), keeps f_n > 0
on every backbone contact and 0 on the others, or the frame is a ``numerical-failure``.
At mu = inf a contact whose f_n is zero in every solution is out although its f_t is
unbounded: the backbone is about normal forces.  The tests check the exclusions contact
by contact with an independent solver (each f_n maximised alone).
"""

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from analysis.forces.balance import _clarabel_settings, cone_problem, polish
from analysis.forces.equilibrium import contact_basis, equilibrium_matrix, max_residual
from analysis.forces.friction import Friction

IN = 1e-6              # t_c > IN: in the backbone (module docstring)
REGULARISE = 1e-4      # eps of the bounded, strictly convex program


@dataclass
class Backbone:
    """The backbone of one frame."""

    status: str                 # solved | unjammed (empty backbone) | numerical-failure
    message: str
    contact: np.ndarray         # (C,) bool: carries f_n > 0 in some admissible solution
    particle: np.ndarray        # (N,) bool: touches a backbone contact
    t: np.ndarray               # (C,) the program's t (> 0 on the backbone, <= 0 off it)
    certificate: np.ndarray | None   # polished admissible balanced F, f_n > 0 on the backbone
    rel_residual: float         # the certificate's max particle residual / its mean |F_c|
    wall_time_s: float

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


def _empty(frame, status, message, t0, t=None):
    C, N = frame.n_contacts, frame.n_particles
    return Backbone(status, message, np.zeros(C, bool), np.zeros(N, bool),
                    np.zeros(C) if t is None else t, None, float("nan"), time.perf_counter() - t0)


def backbone(frame, mu=float("inf"), coulomb="exact", tol=1e-9, where="frame"):
    """The load-bearing backbone of one frame at friction ``mu`` (see module docstring)."""
    import clarabel

    t0 = time.perf_counter()
    if frame.n_contacts == 0:
        return _empty(frame, "unjammed", "no contacts", t0)
    basis = contact_basis(frame, where)
    D, C = basis.dim, basis.n_contacts
    friction = Friction(D, float(mu), coulomb)
    M = equilibrium_matrix(basis)
    A_F, b_F, cones = cone_problem(M, friction, C)
    # variables x = (F (D C, component-major), t (C)); s = b - A x in the cones
    A = sp.hstack([A_F, sp.csc_matrix((A_F.shape[0], C))])
    eye = sp.identity(C, format="csc")
    pick_fn = sp.hstack([eye, sp.csc_matrix((C, (D - 1) * C))])
    below_fn = sp.hstack([-pick_fn, eye])                      # f_n - t >= 0
    at_most_1 = sp.hstack([sp.csc_matrix((C, D * C)), eye])    # 1 - t >= 0
    A = sp.vstack([A, below_fn, at_most_1]).tocsc()
    b = np.concatenate([b_F, np.zeros(C), np.ones(C)])
    cones = cones + [clarabel.NonnegativeConeT(2 * C)]
    q = np.concatenate([np.zeros(D * C), -np.ones(C)])
    P = sp.block_diag([REGULARISE / C * sp.identity(D * C), sp.csc_matrix((C, C))], format="csc")
    sol = clarabel.DefaultSolver(P, q, A, b, cones, _clarabel_settings(tol)).solve()
    status = str(sol.status)
    x = np.asarray(sol.x)
    if status not in ("Solved", "AlmostSolved") or not np.all(np.isfinite(x)):
        return _empty(frame, "numerical-failure", f"Clarabel: {status}", t0)
    t = x[D * C:]
    contact = t > IN
    if not contact.any():
        return _empty(frame, "unjammed", f"Clarabel: {status}; no contact carries force", t0, t)
    # certify: polish the solver's F (balance to machine precision, admissible), which must
    # keep every backbone contact loaded
    F = x[:D * C].copy()
    F[:C][~contact] = 0.0                                   # not in the support: zero force
    for k in range(1, D):
        F[k * C:(k + 1) * C][~contact] = 0.0
    scale = float(np.mean(np.linalg.norm(F.reshape(D, C)[:, contact], axis=0)))
    F, res, _, ok, note = polish(F / scale, M, basis, friction, 1.0)
    fn = F[:C]
    if not ok or np.any(fn[contact] <= 0):
        lost = int(np.sum(fn[contact] <= 0))
        return Backbone("numerical-failure", f"Clarabel: {status}; certificate failed ({note}; "
                        f"{lost} backbone contacts unloaded)", contact, _particles(frame, contact),
                        t, None, float("nan"), time.perf_counter() - t0)
    mean = float(np.mean(np.linalg.norm(F.reshape(D, C), axis=0)))
    return Backbone("solved", f"Clarabel: {status}; certificate {note}", contact, _particles(frame, contact), t,
                    F * scale, max_residual(F, basis) / mean, time.perf_counter() - t0)


def _particles(frame, contact):
    out = np.zeros(frame.n_particles, bool)
    out[np.asarray(frame.contacts)[contact].ravel()] = True
    return out
