"""Rigidity of a 2D frictional contact network: pebble game, clusters, percolation.

``rigidity(frame)`` maps each contact to two bonds (one constraint on the relative
translation, one on the relative rotation: the Methods' mapping) or, for a contact at
the Coulomb limit of a force solution (``sliding``), one bond (Henkes et al. 2016), and
plays the (3,3) pebble game (``analysis.rigidity.pebble_game``).  The result holds the
independent / redundant bond counts, the rigid cluster of every site and contact, the
over-constrained sites, and percolation flags (``analysis.rigidity.percolation``) of the largest
rigid cluster and of the over-constrained region.

Periodic boxes.  A rigid cluster that wraps the box cannot rotate, so it needs 3n - 2
independent bonds, not the 3n - 3 of the (3,3) count: the count overstates the rigidity
of wrapping clusters.  For each wrapping cluster one of its redundant bonds is in fact
independent, or, with none to spare, the cluster is floppy.  Both counts are reported
(``n_redundant`` and ``n_redundant_periodic``), and percolation with both cluster sets.
"""

import time
from dataclasses import dataclass, field

import numpy as np

from analysis.io.geometry import box_matrix
from analysis.rigidity.pebble_game import pebble_game
from analysis.rigidity.percolation import (
    flat_flags,
    lattice_shifts,
    subset_percolation,
    wrapping_components,
)


@dataclass
class Rigidity:
    n_sites: int
    n_contacts: int
    n_bonds: int
    n_independent: int
    n_redundant: int
    n_redundant_periodic: int          # with the wrapping-cluster correction
    n_clusters: int                    # rigid clusters (>= 3 discs)
    site_cluster: np.ndarray           # (N,) rigid cluster of each disc, -1 floppy
    contact_cluster: np.ndarray        # (C,) rigid cluster of each contact, -1 floppy
    overconstrained: np.ndarray        # (N,) bool: rigid + stressed discs
    independent: np.ndarray            # (B,) bool per bond
    bond_contact: np.ndarray           # (B,) contact of each bond
    cluster_sizes: np.ndarray          # (n_clusters,) discs per cluster
    cluster_wraps: np.ndarray          # (n_clusters,) bool
    free_pebbles: int
    percolation: dict = field(default_factory=dict)            # (3,3) count
    percolation_periodic: dict = field(default_factory=dict)   # wrapping correction
    timings: dict = field(default_factory=dict)                # seconds per stage

    def flags(self):
        """Flat attrs: percolates_<rigid|stressed>_<direction>[_<definition>] (+ _periodic)."""
        out = {}
        for tag, table in (("", self.percolation), ("_periodic", self.percolation_periodic)):
            for what, defs in table.items():
                out.update({k + tag: v for k, v in flat_flags(defs, f"percolates_{what}").items()})
        return out


def rigidity(frame, sliding=None):
    """The rigidity analysis of one 2D frame (``sliding``: (C,) bool, one bond each)."""
    if frame.dim != 2:
        raise ValueError("rigidity: the (3,3) pebble game is for 2D disc packings; the frame is 3D")
    C, N = frame.n_contacts, frame.n_particles
    contacts = np.asarray(frame.contacts, np.int64).reshape(-1, 2)
    sliding = np.zeros(C, bool) if sliding is None else np.asarray(sliding, bool)
    per = np.where(sliding, 1, 2)
    bond_contact = np.repeat(np.arange(C), per)
    bonds = contacts[bond_contact]
    game = pebble_game(N, bonds)
    independent, overconstrained, site_cluster, n_clusters, pebbles = game
    t0 = time.perf_counter()
    same = (site_cluster[contacts[:, 0]] == site_cluster[contacts[:, 1]]) & (site_cluster[contacts[:, 0]] >= 0)
    contact_cluster = np.where(same, site_cluster[contacts[:, 0]], -1)
    sizes = np.bincount(site_cluster[site_cluster >= 0], minlength=n_clusters)

    shifts = lattice_shifts(frame, contacts)
    # which rigid clusters wrap the box (a cycle of their contacts with a lattice shift)
    in_cluster = contact_cluster >= 0
    comp, _, rank = wrapping_components(N, contacts[in_cluster], shifts[in_cluster])
    cluster_wraps = np.zeros(n_clusters, bool)
    has = site_cluster >= 0
    np.logical_or.at(cluster_wraps, site_cluster[has], rank[comp[has]] > 0)   # any cycle shift
    bond_cluster = contact_cluster[bond_contact]
    redundant_in = np.bincount(bond_cluster[(~independent) & (bond_cluster >= 0)], minlength=n_clusters)
    spare = cluster_wraps & (redundant_in > 0)
    floppy_when_periodic = cluster_wraps & (redundant_in == 0)
    n_redundant = int((~independent).sum())

    H = box_matrix(frame.box_lengths, frame.box_tilt)
    frac = np.linalg.solve(H, frame.position.T).T
    frac -= np.floor(frac)
    tol = 2 * frame.radius.max() / frame.box_lengths.min()
    stressed = np.flatnonzero(overconstrained)

    def table(valid):
        sizes_ok = np.where(valid, sizes, 0)
        if sizes_ok.size and sizes_ok.max() > 0:
            rigid_sites = np.flatnonzero(site_cluster == int(np.argmax(sizes_ok)))
        else:
            rigid_sites = np.zeros(0, np.int64)
        return {"rigid": subset_percolation(frame, frac, tol, rigid_sites, contacts, shifts),
                "stressed": subset_percolation(frame, frac, tol, stressed, contacts, shifts)}

    count = table(np.ones(n_clusters, bool))
    periodic = table(~floppy_when_periodic) if floppy_when_periodic.any() else count
    timings = {**game.timings, "percolation": time.perf_counter() - t0}
    return Rigidity(n_sites=N, n_contacts=C, n_bonds=len(bonds),
                    n_independent=int(independent.sum()), n_redundant=n_redundant,
                    n_redundant_periodic=n_redundant - int(spare.sum()),
                    n_clusters=int(n_clusters), site_cluster=site_cluster,
                    contact_cluster=contact_cluster, overconstrained=overconstrained,
                    independent=independent, bond_contact=bond_contact, cluster_sizes=sizes,
                    cluster_wraps=cluster_wraps, free_pebbles=int(pebbles),
                    percolation=count, percolation_periodic=periodic, timings=timings)


def load_compiled():
    """Load the compiled (numba) pebble game and percolation, compiling them the first
    time, by analysing a tiny lattice: no frame's timers then include it.  Returns the
    seconds it took (~0.5 s from numba's cache, ~10 s compiling)."""
    from analysis.rigidity.lattices import diluted_triangular

    t0 = time.perf_counter()
    rigidity(diluted_triangular(4, 4))
    return time.perf_counter() - t0


def sliding_contacts(force_normal, force_tangential, mu, rtol=1e-9):
    """Contacts at the Coulomb limit |f_t| >= mu f_n (1 - rtol) of one force solution."""
    fn = np.asarray(force_normal, float)
    ft = np.linalg.norm(np.asarray(force_tangential, float), axis=-1)
    return (fn > 0) & (ft >= mu * fn * (1 - rtol))


# The paper's Fig. 5(c): discs of rigid clusters smaller than 5 count as floppy.
SMALL_CLUSTER = 5
FLOPPY, RIGID, OVERCONSTRAINED = 0, 1, 2


def in_large_cluster(site_cluster, min_size=SMALL_CLUSTER):
    """Per disc: is it in a rigid cluster of at least ``min_size`` discs?"""
    cluster = np.asarray(site_cluster)
    big = cluster >= 0
    if big.any():
        sizes = np.bincount(cluster[big])
        big[big] = sizes[cluster[big]] >= min_size
    return big


def disc_classes(site_cluster, overconstrained, min_size=SMALL_CLUSTER):
    """Per disc: OVERCONSTRAINED (2), RIGID (1, in a rigid cluster of >= ``min_size``
    discs) or FLOPPY (0), from a rigidity frame's ``site_cluster`` and ``overconstrained``."""
    big = in_large_cluster(site_cluster, min_size)
    return np.where(np.asarray(overconstrained, bool), OVERCONSTRAINED, np.where(big, RIGID, FLOPPY))
