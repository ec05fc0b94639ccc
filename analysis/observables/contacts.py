"""Contact numbers of a contact network (the rattler conventions of the mean contact
number Z) and the fabric anisotropy; which pairs are contacts is decided in
``analysis.io`` (the gap rule, ``analysis.io.neighbours.gap_contacts``)."""

from dataclasses import dataclass

import numpy as np

# The Z conventions of a strain series (ContactNumber's fields), with their labels: the
# same names are the columns of series.csv.
Z_CONVENTIONS = {"z": "Z, (D+1)-core: < D + 1 contacts removed iteratively",
                 "z_single_pass": "Z, particles with < D + 1 contacts dropped once",
                 "z_core2": "Z, 2-core: < 2 contacts removed iteratively",
                 "z_all": "Z_all = 2C/N, every particle"}


def rattlers(n_particles, contacts, dim, min_contacts=None):
    """Boolean mask of rattlers: particles left with fewer than ``min_contacts``
    (default dim + 1) contacts after iteratively removing such particles and their
    contacts (the ``min_contacts``-core of the contact graph is what remains)."""
    min_contacts = dim + 1 if min_contacts is None else int(min_contacts)
    contacts = np.asarray(contacts, dtype=np.int64).reshape(-1, 2)
    alive_contact = np.ones(len(contacts), bool)
    rattler = np.zeros(n_particles, bool)
    while True:
        degree = np.bincount(contacts[alive_contact].ravel(), minlength=n_particles)
        new = (degree < min_contacts) & ~rattler
        if not new.any():
            return rattler
        rattler |= new
        alive_contact &= ~(rattler[contacts[:, 0]] | rattler[contacts[:, 1]])


@dataclass(frozen=True)
class ContactNumber:
    """Mean contact numbers of one configuration.

    ``z``: over non-rattlers, particles with < dim + 1 contacts removed iteratively
    (the frictionless rattler rule: the (D+1)-core);
    ``z_single_pass``: the mean contact number of the particles with >= dim + 1
    contacts, each counted with all its contacts (dropped once, without iterating);
    ``z_core2``: the same as ``z`` with the frictional threshold, particles with < 2
    contacts removed iteratively (with friction two opposed contacts can balance);
    ``z_all``: 2 C / N over every particle and contact.
    """

    z: float
    z_single_pass: float
    z_core2: float
    z_all: float
    n_rattlers: int
    n_contacts: int          # contacts between non-rattlers (of the (D+1)-core)


def _core_z(n_particles, contacts, dim, min_contacts):
    """(Z of the min_contacts-core, its contacts, its rattlers)."""
    rattler = rattlers(n_particles, contacts, dim, min_contacts)
    kept = ~(rattler[contacts[:, 0]] | rattler[contacts[:, 1]])
    n_kept = int(kept.sum())
    n_live = n_particles - int(rattler.sum())
    return (2.0 * n_kept / n_live if n_live else 0.0), n_kept, int(rattler.sum())


def contact_number(n_particles, contacts, dim):
    contacts = np.asarray(contacts, dtype=np.int64).reshape(-1, 2)
    z, n_kept, n_rattlers = _core_z(n_particles, contacts, dim, dim + 1)
    z_core2, _, _ = _core_z(n_particles, contacts, dim, 2)
    z_all = 2.0 * len(contacts) / n_particles if n_particles else 0.0
    degree = np.bincount(contacts.ravel(), minlength=n_particles)
    enough = degree >= dim + 1
    z_single = float(degree[enough].mean()) if enough.any() else 0.0
    return ContactNumber(z=z, z_single_pass=z_single, z_core2=z_core2, z_all=z_all,
                         n_rattlers=n_rattlers, n_contacts=n_kept)


def fabric_anisotropy(branch):
    """(l_1 - l_D) / (l_1 + ... + l_D) of the fabric tensor <n (x) n> over contacts
    (eigenvalues l_1 >= ... >= l_D): 0 for an isotropic network, 1 when every contact
    points one way; the same form as the stress anisotropy (NaN without contacts)."""
    b = np.asarray(branch, float)
    if b.shape[0] == 0:
        return float("nan")
    n = b / np.linalg.norm(b, axis=1, keepdims=True)
    ev = np.linalg.eigvalsh(n.T @ n / n.shape[0])
    return float((ev[-1] - ev[0]) / ev.sum())
