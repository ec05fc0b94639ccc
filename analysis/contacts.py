"""Contact numbers (rattler removal, the mean contact number Z) and the fabric anisotropy."""

from dataclasses import dataclass

import numpy as np


def rattlers(n_particles, contacts, dim):
    """Boolean mask of rattlers: particles left with fewer than dim + 1 contacts
    after iteratively removing such particles and their contacts."""
    contacts = np.asarray(contacts, dtype=np.int64).reshape(-1, 2)
    alive_contact = np.ones(len(contacts), bool)
    rattler = np.zeros(n_particles, bool)
    while True:
        degree = np.bincount(contacts[alive_contact].ravel(), minlength=n_particles)
        new = (degree < dim + 1) & ~rattler
        if not new.any():
            return rattler
        rattler |= new
        alive_contact &= ~(rattler[contacts[:, 0]] | rattler[contacts[:, 1]])


@dataclass(frozen=True)
class ContactNumber:
    """Mean contact numbers of one configuration.

    ``z``: over non-rattlers, rattlers removed iteratively (the project's Z);
    ``z_single_pass``: particles with < dim + 1 contacts dropped once, without
    iterating (a common looser convention, reported for comparison);
    ``z_all``: 2 C / N over every particle and contact.
    """

    z: float
    z_single_pass: float
    z_all: float
    n_rattlers: int
    n_contacts: int          # contacts between non-rattlers


def contact_number(n_particles, contacts, dim):
    rattler = rattlers(n_particles, contacts, dim)
    contacts = np.asarray(contacts, dtype=np.int64).reshape(-1, 2)
    kept = ~(rattler[contacts[:, 0]] | rattler[contacts[:, 1]])
    n_kept = int(kept.sum())
    n_live = n_particles - int(rattler.sum())
    z = 2.0 * n_kept / n_live if n_live else 0.0
    z_all = 2.0 * len(contacts) / n_particles if n_particles else 0.0
    degree = np.bincount(contacts.ravel(), minlength=n_particles)
    enough = degree >= dim + 1
    z_single = float(degree[enough].mean()) if enough.any() else 0.0
    return ContactNumber(z=z, z_single_pass=z_single, z_all=z_all,
                         n_rattlers=int(rattler.sum()), n_contacts=n_kept)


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
