"""On inputs with known answers: the Table 1 criteria, strain windows and the marginal strain (analysis.observables.stability)."""

import numpy as np
import pytest

from analysis.observables.stability import StabilityRow, marginal_strain, strain_windows

# --- stability ---------------------------------------------------------------------------

def test_stability_criteria_on_table_1_rows():
    row = StabilityRow("0.61", 0.4574, 0.0, 1.7242, 0.0, 0.773, 0.0)
    assert row.theta_bound == pytest.approx(0.1863, abs=1e-4)
    assert row.theta_b_bound == pytest.approx(0.0852, abs=1e-4)
    assert row.stable == 1.0 and row.stable_b == 1.0
    marginal = StabilityRow("x", 0.45, 0.0, 0.2, 0.0, 0.05, 0.0)
    assert marginal.stable == 0.0 and marginal.stable_b == 0.0
    assert np.isnan(StabilityRow("y", 0.45, 0, np.nan, 0, 0.1, 0).stable)


def test_marginal_strain_and_windows():
    start = np.array([0.0, 0.1, 0.2, 0.3, 0.4])
    assert marginal_strain(start, [0, 1, 0, 1, 1]) == 0.3
    assert marginal_strain(start, [1, 1, 1, 1, 1]) == 0.0
    assert np.isnan(marginal_strain(start, [1, 1, 1, 1, 0]))
    assert np.isnan(marginal_strain(start, [1, np.nan, 1, 1, np.nan]))
    w = strain_windows([0.3, 0.1, 0.2, 0.0, 0.5, 0.4, 0.6], 3)
    assert [list(x) for x in w] == [[3, 1, 2], [0, 5], [4, 6]]
