"""Finite-size thresholds (analysis.observables.finite_size) on pooled probabilities whose
crossing is known by construction: linear ramps P(x) = (x - a) / w, clipped to [0, 1]."""

import numpy as np
import pytest

from analysis.io.table import Table
from analysis.observables.finite_size import KINDS, nearest_density, size_thresholds


def _ramp(x, start, width):
    return np.clip((x - start) / width, 0.0, 1.0)


def _tables(start_rigid, start_stress, width):
    strain = np.linspace(0.0, 0.4, 401)
    z = np.linspace(2.0, 3.4, 141)
    by_strain = Table({"strain": strain, "percolates_rigid_all": _ramp(strain, start_rigid, width),
                       "percolates_stressed_all": _ramp(strain, start_stress, width)})
    by_z = Table({"z": z, "percolates_rigid_all": _ramp(z, 2.5 + start_rigid, width),
                  "percolates_stressed_all": _ramp(z, 2.5 + start_stress, width)})
    return by_strain, by_z


def test_each_size_density_and_kind_has_its_crossing_and_binomial_error():
    """P = 1/2 at start + w/2; P = 1/2 -+ 1/(2 sqrt n) at start + w (1/2 -+ 1/(2 sqrt n)),
    so the error is w / (2 sqrt n): it shrinks with the configurations, as it should."""
    percolation = {2000: {0.82: (*_tables(0.10, 0.15, 0.08), 16)},
                   20000: {0.82: (*_tables(0.12, 0.16, 0.04), 4)}}
    rows = {(t.N, t.kind): t for t in size_thresholds(percolation)}
    assert len(rows) == 2 * len(KINDS)
    for (N, kind), t in rows.items():
        start, width, n = {(2000, "rigid"): (0.10, 0.08, 16), (2000, "rigid + stress"): (0.15, 0.08, 16),
                           (20000, "rigid"): (0.12, 0.04, 4), (20000, "rigid + stress"): (0.16, 0.04, 4)}[(N, kind)]
        assert t.configurations == n and t.phi == 0.82
        assert t.strain.value == pytest.approx(start + width / 2, abs=1e-9)
        assert t.strain.error == pytest.approx(width / (2 * np.sqrt(n)), abs=1e-9)
        assert t.z.value == pytest.approx(2.5 + start + width / 2, abs=1e-9)
        assert len(t.row()) == 8


def test_the_density_nearest_is_taken_from_the_grid():
    percolation = {2000: {0.80: None, 0.83: None}, 20000: {0.80: None, 0.83: None}}
    assert nearest_density(percolation, 0.82) == 0.83 and nearest_density(percolation, 0.81) == 0.80
