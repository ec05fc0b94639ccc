"""What the figures show, computed from networks and force solutions: contact numbers,
series along the strain, force distributions and power-law fits, g(r) and gaps, stress
correlations, jamming thresholds, marginal stability, the DEM comparison, and the
records of the accuracy and protocol studies.

Imports ``analysis.io``, ``analysis.forces``, ``analysis.rigidity`` and itself; never
figures.
"""

from analysis._api import lazy_api

__getattr__, __dir__, __all__ = lazy_api(__name__, {
    "contacts": ["contact_number", "ContactNumber", "rattlers", "fabric_anisotropy"],
    "strain_series": ["strain_series"],
    "force_series": ["force_series", "bcm_jamming"],
    "backbone_series": ["backbone_series", "overconstrained_overlap", "jaccard"],
    "force_distribution": ["force_distribution", "ForceDistribution"],
    "power_law": ["fit_power_law", "PowerLawFit"],
    "pair_correlation": ["radial_distribution", "gap_statistics"],
    "stress_correlation": ["stress_correlation"],
    "jamming": ["jamming_transition", "jamming_bracket", "isostatic_transition", "quasistatic_transition",
                "percolation_transition", "inertial_number", "summarize_transitions"],
    "stability": ["marginal_strain", "table_row"],
    "ensemble_stats": ["null_space_zero", "random_angle_baseline"],
    "dem_compare": ["compare_dem", "lost_contacts"],
    "solution_spread": ["spread_components", "SpreadComponents", "frame_values"],
})
