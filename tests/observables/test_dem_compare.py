"""The DEM comparison's table (analysis.observables.dem_compare.dem_rows)."""

import numpy as np
import pytest

from analysis.observables.dem_compare import DEM_COLUMNS, DemComparison, dem_rows


def test_the_dem_table_has_one_row_per_comparison_in_its_declared_columns():
    f = np.array([1.0, 2.0, 3.0])
    same = DemComparison(f, f.copy(), 0.5 * f, 0.5 * f, 1.0, 1.0, 0.0, 0.0)
    failed = DemComparison(f, np.zeros(0), 0.5 * f, np.zeros(0), np.nan, np.nan, np.nan, np.nan, "unjammed")
    rows = dem_rows([same, failed], ["3D phi 0.61", "3D phi 0.56"])
    table = [dict(zip(DEM_COLUMNS, r)) for r in rows]
    assert all(len(r) == len(DEM_COLUMNS) for r in rows)
    assert table[0]["system"] == "3D phi 0.61" and table[0]["contacts"] == 3 and table[0]["bcm_status"] == "solved"
    assert table[0]["dem_mean_normal"] == pytest.approx(2.0) and table[0]["corr_normal"] == 1.0
    assert table[1]["bcm_status"] == "unjammed" and np.isnan(table[1]["corr_tangential"])
