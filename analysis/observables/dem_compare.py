"""DEM forces against the force-balance (BCM) solution started from them (SI Fig. S2).

``compare_dem(frame, forces_frame)`` takes a network frame carrying the DEM's
``force_normal`` / ``force_tangential`` and the force file's frame solved from them
(``--guess network``), and returns per-contact pairs (f_n, |f_t|) with their Pearson
correlation and median relative difference.  Contacts of the AQS network that the DEM
lost are classified as in SI section 2 by ``lost_contacts``: those of rattlers (discs
left with fewer than D + 1 contacts in the AQS network) and the others (contacts the
DEM's friction could not keep).
"""

from dataclasses import dataclass

import numpy as np

from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.observables.contacts import rattlers
from analysis.io.statuses import SOLVED

# The DEM figure's table (``dem_rows``; analysis.figures.strain.dem_figure writes it, the
# claims table reads it): one row per compared frame.
DEM_COLUMNS = ("system", "contacts", "bcm_status", "dem_mean_normal", "corr_normal", "corr_tangential",
               "median_rel_normal", "median_rel_tangential")


def dem_rows(comparisons, labels):
    """The DEM table (``DEM_COLUMNS``): per compared frame its label, contacts, BCM's
    status, the DEM mean normal force, the correlations and median relative differences."""
    return [[label, c.dem_normal.size, c.status, c.dem_normal.mean(), c.corr_normal,
             c.corr_tangential, c.median_rel_normal, c.median_rel_tangential]
            for c, label in zip(comparisons, labels)]


@dataclass(frozen=True)
class DemComparison:
    dem_normal: np.ndarray
    bcm_normal: np.ndarray
    dem_tangential: np.ndarray      # |f_t|
    bcm_tangential: np.ndarray
    corr_normal: float
    corr_tangential: float
    median_rel_normal: float        # median |f_bcm - f_dem| / <f_n dem>
    median_rel_tangential: float
    status: str = SOLVED          # the force solution's status


def _stats(a, b, scale):
    if a.size < 2 or np.std(a) == 0 or np.std(b) == 0:
        return float("nan"), float("nan")
    return float(np.corrcoef(a, b)[0, 1]), float(np.median(np.abs(a - b)) / scale)


def compare_dem(frame, forces_frame):
    if frame.force_normal is None:
        raise ValueError("the network frame carries no DEM forces (force_normal)")
    if forces_frame.normal.shape[0] == 0:
        raise ValueError(f"the force solution is {forces_frame.status}: nothing to compare")
    if not np.array_equal(forces_frame.contacts, frame.contacts):
        raise ValueError("the force file's contacts are not the network frame's")
    dn = np.asarray(frame.force_normal, float)
    dt = np.linalg.norm(np.asarray(frame.force_tangential, float), axis=1)
    bn = forces_frame.normal[0]
    bt = np.linalg.norm(forces_frame.tangential[0], axis=1)
    scale = float(dn.mean())
    cn, mn = _stats(dn, bn, scale)
    ct, mt = _stats(dt, bt, scale)
    return DemComparison(dn, bn, dt, bt, cn, ct, mn, mt, str(forces_frame.status))


def lost_contacts(aqs_frame, dem_frame):
    """(lost contacts (K, 2), of which rattler contacts (K,) bool): AQS contacts absent
    from the DEM network."""
    dem = {tuple(c) for c in dem_frame.contacts.tolist()}
    lost = np.array([c for c in aqs_frame.contacts.tolist() if tuple(c) not in dem],
                    np.int64).reshape(-1, 2)
    ratt = rattlers(aqs_frame.n_particles, aqs_frame.contacts, aqs_frame.dim)
    return lost, ratt[lost[:, 0]] | ratt[lost[:, 1]] if len(lost) else np.zeros(0, bool)


def dem_comparisons(networks, forces):
    """compare_dem on the last frame of each DEM run: its network file and the BCM force
    file solved on that network."""
    return [compare_dem(read_network(net).frames[-1], read_forces(fp).frames[-1]) for net, fp in zip(networks, forces)]
