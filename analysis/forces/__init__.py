"""Force balance ("BCM") on a contact network: the equilibrium matrix and local bases,
the admissible sets (f_n >= 0, Coulomb), the solvers, ensembles of solutions, the
load-bearing backbone.

Imports ``analysis.io`` and itself only (never rigidity, observables or figures).
"""

from analysis._api import lazy_api

__getattr__, __dir__, __all__ = lazy_api(__name__, {
    "ensemble": ["frame_forces", "FrameForces", "mean_pairwise_angle"],
    "balance": ["ForceBalance", "ForceSolution", "null_space_dimension"],
    "friction": ["Friction"],
    "backbone": ["backbone", "Backbone"],
    "equilibrium": ["ForceInputError", "contact_basis", "equilibrium_matrix", "max_residual",
                    "particle_residuals", "pressure_tensor", "stress_anisotropy"],
})
