"""Contact-force distributions P(f) and their small-force exponents.

Forces are pooled over solutions and frames after dividing each solution by its own
mean <f_c> (the scale of a force solution is arbitrary: it is set by the initial guess).
Contacts that carry no load (|F_c| <= LOAD_BEARING x <f_c>) are counted separately: they
are an atom at f = 0, not part of a power law.  theta (P(f) ~ f^theta for f < <f_c>) and
theta_b (the smallest-force regime, the SI's buckling exponent) are maximum-likelihood
fits on fixed ranges of f / <f_c>, given by the scene and shown on the figures.
"""

from dataclasses import dataclass

import numpy as np

from analysis.forces.ensemble import LOAD_BEARING
from analysis.observables.power_law import PowerLawFit, fit_power_law
from analysis.io.statuses import SOLVED

THETA_RANGE = (0.05, 0.7)       # f / <f_c>: the power-law regime below the mean
THETA_B_RANGE = (1e-4, 0.02)    # the smallest forces


@dataclass(frozen=True)
class ForceDistribution:
    forces: np.ndarray          # load-bearing |F_c| / <f_c>, pooled
    n_zero: int                 # contacts carrying no load
    n_solutions: int
    theta: PowerLawFit
    theta_b: PowerLawFit

    @property
    def zero_fraction(self):
        total = self.forces.size + self.n_zero
        return self.n_zero / total if total else float("nan")

    def histogram(self, bins=40, log=False, f_min=1e-5):
        """(bin centres, density) of P(f/<f_c>); log=True: logarithmic bins from f_min."""
        f = self.forces
        if f.size == 0:
            return np.empty(0), np.empty(0)
        if log:
            edges = np.geomspace(f_min, max(f.max(), 2 * f_min), bins + 1)
            centres = np.sqrt(edges[1:] * edges[:-1])
        else:
            edges = np.linspace(0.0, f.max(), bins + 1)
            centres = 0.5 * (edges[1:] + edges[:-1])
        counts, _ = np.histogram(f, edges)
        density = counts / (f.size * np.diff(edges))
        return centres, density


def force_magnitudes(normal, tangential):
    """|F_c| per contact of each solution: (S, C) from f_n (S, C) and f_t (S, C, D)."""
    return np.hypot(np.asarray(normal, float), np.linalg.norm(np.asarray(tangential, float), axis=-1))


def force_distribution(solutions, theta_range=THETA_RANGE, theta_b_range=THETA_B_RANGE):
    """Pool |F_c| of every solution (an iterable of 1-D arrays, one per solution)."""
    pooled, n_zero, n_sol = [], 0, 0
    for mag in solutions:
        mag = np.asarray(mag, float).ravel()
        mean = mag.mean() if mag.size else 0.0
        if not mean > 0:
            continue                    # F = 0 (unjammed): no distribution to speak of
        n_sol += 1
        bearing = mag > LOAD_BEARING * mean
        n_zero += int((~bearing).sum())
        pooled.append(mag[bearing] / mean)
    f = np.concatenate(pooled) if pooled else np.empty(0)
    return ForceDistribution(f, n_zero, n_sol, fit_power_law(f, *theta_range),
                             fit_power_law(f, *theta_b_range))


def solved_magnitudes(force_file_frames):
    """|F_c| of every stored solution of the solved frames of a read force file."""
    out = []
    for f in force_file_frames:
        if f.status == SOLVED:
            out += list(force_magnitudes(f.normal, f.tangential))
    return out
