"""Force and torque balance on a contact network: local bases, the matrix M, residuals.

Conventions (the network format's, used by every force module):

* ``n = branch / |branch|`` points from particle i to particle j of a contact.
* The force on i from j is ``F_ij = -f_n n + f_t`` with ``f_n >= 0`` repulsive and
  ``f_t`` perpendicular to n; the force on j is ``-F_ij``.
* Unknowns per contact are D components in the contact's local orthonormal basis
  ``(n, t_1[, t_2])``: 2D ``t = (-n_y, n_x)``; 3D the spherical-polar unit vectors
  ``theta-hat, phi-hat`` of n, as in the paper (``n x theta-hat = phi-hat``).
  A force vector is stored component-major, ``F = [f_n (C), f_t1 (C), f_t2 (C)]``:
  the first C entries are the normal forces, as in the paper's |F>.

Lever arms.  Torques act at the contact point ``c = x_i + a_i n = x_j - a_j n`` with
``a_i = R_i - delta/2``, ``a_j = R_j - delta/2`` and overlap ``delta = R_i + R_j - |b|``
(the centre of the overlap region, LAMMPS's granular convention).  Because
``a_i + a_j = |b|`` both particles see the force at the *same* point, so each contact
exerts zero net force and zero net moment about any point (Newton's third law in its
strong form), also across Lees-Edwards images where only the branch vector is known.
The paper's lever arm ``R_i`` misses this by ``delta n x f_t`` per contact.

Rows of M: per particle D force rows and D(D-1)/2 torque rows; the torque rows are
divided by the particle's radius so that every row is in force units (this scales
rows only: the solution set M F = 0 is unchanged, and residuals read as forces).
"""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


class ForceInputError(ValueError):
    """A frame cannot be given a force balance (no contacts, degenerate contact, ...)."""


@dataclass(frozen=True)
class ContactBasis:
    """Geometry of the contacts of one frame, as the force modules need it."""

    dim: int
    n_particles: int
    contacts: np.ndarray     # (C, 2)
    normal: np.ndarray       # (C, D) unit n, i -> j
    tangents: np.ndarray     # (D-1, C, D) unit tangent vectors
    lever_i: np.ndarray      # (C,) a_i
    lever_j: np.ndarray      # (C,) a_j
    branch: np.ndarray       # (C, D)
    radius: np.ndarray       # (N,)

    @property
    def n_contacts(self):
        return self.contacts.shape[0]

    @property
    def rows_per_particle(self):
        return self.dim * (self.dim + 1) // 2


def tangent_basis(normal):
    """Local tangent unit vectors of unit normals (C, D) -> (D-1, C, D)."""
    n = np.asarray(normal, float)
    if n.shape[1] == 2:
        return np.stack([np.column_stack([-n[:, 1], n[:, 0]])])
    theta = np.arctan2(np.hypot(n[:, 0], n[:, 1]), n[:, 2])
    phi = np.arctan2(n[:, 1], n[:, 0])   # 0 on the z axis, where theta-hat, phi-hat stay orthonormal
    st, ct, sp_, cp = np.sin(theta), np.cos(theta), np.sin(phi), np.cos(phi)
    theta_hat = np.column_stack([ct * cp, ct * sp_, -st])
    phi_hat = np.column_stack([-sp_, cp, np.zeros_like(phi)])
    return np.stack([theta_hat, phi_hat])


def contact_basis(frame, where="frame"):
    """The contact geometry of a frame; ForceInputError for frames without a force problem."""
    if frame.n_contacts == 0:
        raise ForceInputError(f"{where}: the frame has no contacts; there is no force network to solve")
    b = np.asarray(frame.branch, float)
    length = np.linalg.norm(b, axis=1)
    bad = np.flatnonzero(~(length > 1e-12 * np.max(frame.radius)))
    if bad.size:
        k = int(bad[0])
        i, j = frame.contacts[k]
        raise ForceInputError(f"{where}: contact {k} = ({i}, {j}) has a zero-length branch vector; "
                              f"its normal direction is undefined")
    i, j = frame.contacts[:, 0], frame.contacts[:, 1]
    ri, rj = frame.radius[i], frame.radius[j]
    normal = b / length[:, None]
    return ContactBasis(dim=frame.dim, n_particles=frame.n_particles,
                        contacts=np.asarray(frame.contacts, np.int64), normal=normal,
                        tangents=tangent_basis(normal),
                        lever_i=0.5 * (length + ri - rj), lever_j=0.5 * (length + rj - ri),
                        branch=b, radius=np.asarray(frame.radius, float))


def _torque_axes(basis):
    """Per contact: torque on i per unit of each tangential component, divided by a_i.

    2D: n x t = 1 (a scalar torque).  3D: n x theta-hat = phi-hat, n x phi-hat = -theta-hat.
    Returns (D-1, C, n_torque) arrays.
    """
    if basis.dim == 2:
        return np.ones((1, basis.n_contacts, 1))
    theta_hat, phi_hat = basis.tangents
    return np.stack([phi_hat, -theta_hat])


def equilibrium_matrix(basis):
    """Sparse M (rows_per_particle * N, D * C) with M F = net force and torque/R per particle.

    Row ``p * R + alpha`` (R = rows per particle): alpha < D force components,
    alpha >= D torque components divided by R_p.
    """
    D, C, R = basis.dim, basis.n_contacts, basis.rows_per_particle
    i, j = basis.contacts[:, 0], basis.contacts[:, 1]
    rows, cols, vals = [], [], []
    c = np.arange(C)

    def add(particle, comp, col, value):
        rows.append(particle * R + comp)
        cols.append(col)
        vals.append(value)

    # normal column: -n on i, +n on j
    for a in range(D):
        add(i, a, c, -basis.normal[:, a])
        add(j, a, c, basis.normal[:, a])
    axes = _torque_axes(basis)
    for k in range(D - 1):
        col = (k + 1) * C + c
        t = basis.tangents[k]
        for a in range(D):
            add(i, a, col, t[:, a])
            add(j, a, col, -t[:, a])
        for a in range(axes.shape[2]):
            add(i, D + a, col, axes[k][:, a] * basis.lever_i / basis.radius[i])
            add(j, D + a, col, axes[k][:, a] * basis.lever_j / basis.radius[j])
    M = sp.coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                      shape=(R * basis.n_particles, D * C))
    return M.tocsr()


def split(F, basis):
    """Component-major vector (D*C,) -> (f_n (C,), f_t local (D-1, C))."""
    F = np.asarray(F, float).reshape(basis.dim, basis.n_contacts)
    return F[0], F[1:]


def tangential_lab(F, basis):
    """Lab-frame tangential force vectors f_t (C, D) of a component-major F."""
    _, ft = split(F, basis)
    return np.einsum("kc,kcd->cd", ft, basis.tangents)


def force_on_i(F, basis):
    """Lab-frame force F_ij on particle i of each contact (C, D)."""
    fn, _ = split(F, basis)
    return -fn[:, None] * basis.normal + tangential_lab(F, basis)


def from_lab(force_normal, force_tangential, basis):
    """Component-major F from f_n and lab-frame f_t (the network file's optional datasets)."""
    ft = np.einsum("cd,kcd->kc", np.asarray(force_tangential, float), basis.tangents)
    return np.concatenate([np.asarray(force_normal, float), ft.ravel()])


def particle_residuals(F, basis):
    """Net force (N, D) and net torque / radius (N, D(D-1)/2) on every particle.

    Computed from lab-frame vectors and lever arms, independently of M.
    """
    D, N = basis.dim, basis.n_particles
    i, j = basis.contacts[:, 0], basis.contacts[:, 1]
    f_i = force_on_i(F, basis)
    force = np.zeros((N, D))
    np.add.at(force, i, f_i)
    np.add.at(force, j, -f_i)
    arm_i = basis.lever_i[:, None] * basis.normal           # centre i -> contact point
    arm_j = -basis.lever_j[:, None] * basis.normal          # centre j -> contact point
    if D == 2:
        cross = lambda a, f: (a[:, 0] * f[:, 1] - a[:, 1] * f[:, 0])[:, None]  # noqa: E731
        torque = np.zeros((N, 1))
    else:
        cross = np.cross
        torque = np.zeros((N, 3))
    np.add.at(torque, i, cross(arm_i, f_i))
    np.add.at(torque, j, cross(arm_j, -f_i))
    return force, torque / basis.radius[:, None]


def max_residual(F, basis):
    """Largest per-particle |net force| or |net torque| / R."""
    force, torque = particle_residuals(F, basis)
    return float(max(np.linalg.norm(force, axis=1).max(), np.linalg.norm(torque, axis=1).max()))


def contact_force_magnitude(F, basis):
    """|F_ij| per contact."""
    fn, ft = split(F, basis)
    return np.sqrt(fn ** 2 + np.sum(ft ** 2, axis=0))


def pressure_tensor(F, basis, volume):
    """Contact part of the pressure tensor, LAMMPS's sign (compression > 0):
    P = (1/V) sum_c (x_i - x_j) (x) F_ij = (1/V) sum_c b (x) (f_n n - f_t).

    With torque balance its antisymmetric part vanishes (sum_c |b| n x f_t = 0).
    """
    return -np.einsum("ca,cb->ab", basis.branch, force_on_i(F, basis)) / volume


def stress_anisotropy(P):
    """The paper's stress anisotropy from the eigenvalues P1 > P2 (> P3) of P (compression > 0).

    3D (Methods): (P1 - P3) / (P1 + P2 + P3).  2D (SI, as printed): (P2 - P1) / (P1 + P2),
    which is <= 0; its magnitude is the anisotropy.
    """
    ev = np.sort(np.linalg.eigvalsh(0.5 * (P + P.T)))[::-1]
    if P.shape[0] == 3:
        return float((ev[0] - ev[2]) / ev.sum())
    return float((ev[1] - ev[0]) / ev.sum())
