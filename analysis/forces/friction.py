"""The admissible set of one contact force: f_n >= 0 and the Coulomb condition.

A contact force in its local basis is ``(f_n, f_t1[, f_t2])``.  The set is a convex cone:

* ``mu = inf``: ``f_n >= 0`` only (the paper's infinite-friction limit; f_t is free);
* ``mu = 0``: frictionless, ``f_n >= 0`` and ``f_t = 0`` (the interaction of the AQS
  packings themselves; a polyhedral set, so never the second-order cone);
* 2D, finite mu: ``|f_t| <= mu f_n``, exactly the two linear inequalities of the paper;
* 3D, finite mu, ``coulomb="exact"``: the second-order cone ``|f_t| <= mu f_n``;
* 3D, finite mu, ``coulomb="linear"``: the paper's linearisation
  ``|f_theta| <= mu f_n, |f_phi| <= mu f_n - f_theta, |f_phi| <= mu f_n + f_theta``
  (a square inside the circle: it forbids some forces the exact cone allows).

Linear sets are ``A_rows @ f >= 0`` (same rows for every contact); the exact cone is
handled in closed form.  Everything here is vectorised over contacts: ``f`` is (C, D).
"""

from dataclasses import dataclass

import numpy as np

from analysis.io import checks


@dataclass(frozen=True)
class Friction:
    dim: int
    mu: float = float("inf")
    coulomb: str = "exact"      # "exact" | "linear" (3D only; 2D is exact and linear at once)

    def __post_init__(self):
        checks.friction(self.mu, "mu")
        checks.choice(self.coulomb, "coulomb", ("exact", "linear"))

    @property
    def is_cone(self):
        """True when the set is the exact second-order cone (3D, finite mu > 0)."""
        return self.dim == 3 and np.isfinite(self.mu) and self.mu > 0 and self.coulomb == "exact"

    @property
    def frictionless(self):
        return self.mu == 0

    @property
    def rows(self):
        """(m, D) rows a_k with the set {f: a_k . f >= 0} (None for the exact 3D cone)."""
        mu = self.mu
        if not np.isfinite(mu):
            return np.eye(self.dim)[:1]
        if mu == 0:       # f_n >= 0 and each tangential component >= 0 and <= 0
            e = np.eye(self.dim)
            return np.vstack([e[:1]] + [row for d in range(1, self.dim) for row in (e[d:d + 1], -e[d:d + 1])])
        if self.dim == 2:
            return np.array([[mu, -1.0], [mu, 1.0]])
        if self.is_cone:
            return None
        return np.array([[mu, -1, 0], [mu, 1, 0],
                         [mu, -1, -1], [mu, -1, 1], [mu, 1, -1], [mu, 1, 1]], float)

    def distance(self, f):
        """Euclidean distance of each contact force (C, D) to the set (a lower bound
        for the polyhedral 3D set: the largest distance to one of its half-spaces)."""
        f = np.asarray(f, float)
        if self.is_cone or self.mu == 0 or (self.dim == 2 and np.isfinite(self.mu)):
            return _cone_distance(f[:, 0], np.linalg.norm(f[:, 1:], axis=1), self.mu)
        A = self.rows
        g = f @ A.T / np.linalg.norm(A, axis=1)
        return np.maximum(0.0, -g.min(axis=1))

    def penalty(self, f):
        """sum_c dist_c^2 and its gradient (C, D): the paper's energy with the auxiliary
        variables y >= 0 eliminated (min_y>=0 |g - y|^2 = |min(g, 0)|^2)."""
        f = np.asarray(f, float)
        if self.is_cone:
            proj = project_cone(f, self.mu)
            d = f - proj
            return float(np.sum(d * d)), 2.0 * d
        A = self.rows
        g = np.minimum(f @ A.T, 0.0)
        return float(np.sum(g * g)), 2.0 * g @ A


def _cone_distance(x, r, mu):
    """Distance of (x, r) (r >= 0) to {r <= mu x}: 0 inside, |p| in the polar cone."""
    if not np.isfinite(mu):
        return np.maximum(0.0, -x)
    inside = (r <= mu * x) & (x >= 0)      # x >= 0: at mu = 0 the set is the ray f_t = 0
    polar = x + mu * r <= 0
    d = (r - mu * x) / np.sqrt(1.0 + mu * mu)
    return np.where(inside, 0.0, np.where(polar, np.hypot(x, r), d))


def project_cone(f, mu):
    """Euclidean projection of each (f_n, f_t...) onto {|f_t| <= mu f_n}."""
    f = np.asarray(f, float)
    x = f[:, 0]
    ft = f[:, 1:]
    r = np.linalg.norm(ft, axis=1)
    c = 1.0 / np.sqrt(1.0 + mu * mu)
    s = mu * c
    along = x * c + r * s                 # p . e with e = (cos a, sin a), tan a = mu
    out = np.zeros_like(f)
    inside = (r <= mu * x) & (x >= 0)      # x >= 0: at mu = 0 the set is the ray f_t = 0
    between = ~inside & (along > 0)
    out[inside] = f[inside]
    unit = np.divide(ft, r[:, None], out=np.zeros_like(ft), where=r[:, None] > 0)
    out[between, 0] = along[between] * c
    out[between, 1:] = (along[between] * s)[:, None] * unit[between]
    return out


def contacts_view(F, D, C):
    """A component-major force vector (D*C,) as per-contact rows (C, D) (a view)."""
    return F.reshape(D, C).T


def contact_norm_mean(F, D, C):
    """Mean |F_c| of a component-major force vector."""
    return float(np.sqrt(np.sum(F.reshape(D, C) ** 2, axis=0)).mean())
