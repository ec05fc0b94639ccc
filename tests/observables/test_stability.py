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


def test_the_strain_windows_table_lists_each_density_s_windows_in_order():
    """MarginalStudy.window_rows: one row per window (WINDOW_HEADER), densities ascending,
    each window's strain and Z range and its exponents with the two criteria."""
    from analysis.observables.stability import WINDOW_HEADER, MarginalStudy, StabilityRow

    row = StabilityRow("w", 0.4, 0.01, 0.6, 0.02, 0.5, 0.05)      # 1/0.4 - 2 = 0.5 < 0.6: stable
    windows = {0.62: [dict(strain_lo=0.0, strain_hi=0.1, z_lo=3.0, z_hi=4.0, row=row)],
               0.58: [dict(strain_lo=0.2, strain_hi=0.3, z_lo=2.0, z_hi=3.0, row=row),
                      dict(strain_lo=0.3, strain_hi=0.4, z_lo=3.0, z_hi=3.5, row=row)]}
    rows = MarginalStudy(windows, {}, 0.58, []).window_rows
    table = [dict(zip(WINDOW_HEADER, r)) for r in rows]
    assert all(len(r) == len(WINDOW_HEADER) for r in rows)
    assert [(t["phi"], t["strain_lo"]) for t in table] == [(0.58, 0.2), (0.58, 0.3), (0.62, 0.0)]
    assert table[0]["1/gamma_g-2"] == pytest.approx(0.5) and table[0]["stable"] == 1.0
    assert table[2]["1-2gamma_g"] == pytest.approx(0.2) and table[2]["stable_b"] == 1.0


def test_table_1_s_row_holds_both_criteria_beside_the_exponents():
    from analysis.observables.stability import TABLE_HEADER, StabilityRow, table_row

    row = dict(zip(TABLE_HEADER, table_row(StabilityRow("0.610", 0.45, 0.01, 0.2, 0.02, float("nan"), 0.1))))
    assert row["label"] == "0.610" and row["1/gamma_g-2"] == pytest.approx(1 / 0.45 - 2)
    assert row["stable"] == 0.0                       # theta 0.2 < 0.222
    assert row["1-2gamma_g"] == pytest.approx(0.1) and np.isnan(row["stable_b"])   # theta_b unknown
