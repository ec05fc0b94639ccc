"""What every force-balance method receives and returns (the registry's contract)."""

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from analysis.forces.friction import Friction

# <f_c> of an answer below UNJAMMED_RATIO x the guess's: the projection is F = 0 (unjammed)
UNJAMMED_RATIO = 1e-8


@dataclass(frozen=True)
class Problem:
    """One frame's projection problem  min |F - F0|^2  s.t.  M F = 0, F_c in K_mu,
    at unit force scale, as ``ForceBalance`` hands it to a method."""

    M: sp.csr_matrix          # the equilibrium matrix (D(D+1)/2 rows per particle)
    friction: Friction        # the admissible set of one contact force
    basis: object             # the frame's ContactBasis (rows_per_particle, dim, ...)
    tol: float                # the solver tolerance (Clarabel's; the dual uses its own)
    precondition: bool        # use the AMG preconditioner where the method has one

    @property
    def n_contacts(self):
        return self.basis.n_contacts


@dataclass
class Attempt:
    """A method's answer to one guess, before the common polish.

    ``failure`` is None when ``F`` is an answer to polish, else the status to report
    ("infeasible" or "numerical-failure") with ``F`` None."""

    F: np.ndarray | None
    failure: str | None
    message: str
    iterations: int = 0
