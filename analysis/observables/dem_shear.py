"""The DEM shear protocol's observables per density (the dem_shear figure): the seed
means of Z (2C/N and the single-pass Z) and <f_c> along the strain, each seed's inertial
number and its jamming strain (``quasistatic_transition``: where I falls below the
quasistatic limit), the density's jamming strain (the mean over the seeds that jam)."""

from dataclasses import dataclass

import numpy as np

from analysis.observables.grouping import mean_by_density
from analysis.observables.jamming import dem_inertial_number, quasistatic_transition


@dataclass(frozen=True)
class DemShearDensity:
    """One density: ``strain`` (the seeds' common grid), ``z_all``, ``z_single_pass`` and
    ``mean_force`` (seed means on it), ``n_seeds``, ``inertial`` (each seed's I along its
    own strain), ``transitions`` (each seed's Transition) and ``jamming_strain`` (the mean
    over the seeds where it was found; NaN if none)."""

    strain: np.ndarray
    z_all: np.ndarray
    z_single_pass: np.ndarray
    mean_force: np.ndarray
    n_seeds: int
    inertial: list
    transitions: list
    jamming_strain: float

    @property
    def inertial_geomean(self):
        """The seeds' geometric mean of I on the common strain grid."""
        n = len(self.strain)
        return np.exp(np.mean(np.log(np.array([I[:n] for I in self.inertial])), axis=0))


def dem_shear_study(series, phis, dim, shear_rate):
    """{phi: DemShearDensity} of the DEM shear series of every run (densities ``phis``)
    at ``shear_rate``.  Z over all particles (2C/N) and with discs of < D + 1 contacts
    dropped once: the iterative (D+1)-core of these frictional networks is empty at most
    strains."""
    inertial = [dem_inertial_number(s, dim, shear_rate) for s in series]
    z = mean_by_density(series, phis, "z_all")
    zsp = mean_by_density(series, phis, "z_single_pass")
    fc = mean_by_density(series, phis, "mean_force")
    out = {}
    for phi, (strain, z_mean, _, n) in z.items():
        runs = [(s, I) for s, I, p in zip(series, inertial, phis) if p == phi]
        transitions = [quasistatic_transition(s["strain"], I) for s, I in runs]
        found = [t.strain for t in transitions if t.kind == "found"]
        out[phi] = DemShearDensity(strain, z_mean, zsp[phi][1], fc[phi][1], n, [I for _, I in runs], transitions,
                                   float(np.mean(found)) if found else float("nan"))
    return out
