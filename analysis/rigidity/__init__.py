"""Rigidity of 2D frictional contact networks: the (3,3) pebble game, rigid clusters and
over-constrained regions, percolation through Lees-Edwards images and its statistics
over configurations, lattices with known answers.

Imports ``analysis.io`` and itself only (never forces, observables or figures).
"""

from analysis._api import lazy_api

__getattr__, __dir__, __all__ = lazy_api(__name__, {
    "clusters": ["rigidity", "Rigidity", "sliding_contacts", "load_compiled"],
    "pebble_game": ["pebble_game", "PebbleGame"],
    "percolation": ["percolation", "set_percolation"],
    "percolation_stats": ["percolation_statistics", "PercolationStats", "first_crossing"],
    "lattices": ["diluted_triangular"],
})
