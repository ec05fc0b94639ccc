"""Figures and their tables: each function only plots what ``analysis.observables`` (or
the other stages) computed, and writes the PNG and its CSV atomically.

May import every other subpackage; none of them imports figures.
"""

from analysis._api import lazy_api

__getattr__, __dir__, __all__ = lazy_api(__name__, {
    "strain": ["z_stress_figure", "dem_figure", "dem_shear_figure", "force_strain_figure"],
    "forces": ["force_distributions_figure", "ensemble_figure", "anisotropy_figure",
               "stress_correlation_figure", "methods_figure"],
    "thresholds": ["phase_diagram_figure", "marginal_stability_figure"],
    "rigidity": ["percolation_figure", "overlay_figure"],
    "backbone": ["backbone_figure"],
    "accuracy": ["accuracy_figure"],
    "protocol": ["protocol_figure"],
})
