"""The DEM shear protocol's observables per density (analysis/observables/dem_shear.py)
on series whose answer is known: the inertial number's quasistatic limit per seed, the
density's jamming strain over the seeds that jam, the seed means and the geometric mean
of I."""

import numpy as np
import pytest

from analysis.io.table import Table
from analysis.observables.dem_shear import dem_shear_study
from analysis.observables.jamming import QUASISTATIC_I


def _series(jam_at, z0=3.0, pressure_jammed=100.0):
    strain = np.round(np.arange(0, 0.31, 0.01), 10)
    return Table({"strain": strain, "pressure": np.where(strain >= jam_at, pressure_jammed, 1e-6),
                  "z_all": z0 + 5.0 * strain, "z_single_pass": z0 + 6.0 * strain,
                  "mean_force": np.where(strain >= jam_at, 1.0, 1e-3)})


def test_jamming_strain_is_the_mean_over_the_seeds_that_jam():
    series = [_series(0.1), _series(0.2), _series(np.inf), _series(0.05)]
    study = dem_shear_study(series, [0.6, 0.6, 0.6, 0.62], 3, 1e-3)
    d = study[0.6]
    assert d.n_seeds == 3 and [t.kind for t in d.transitions] == ["found", "found", "never"]
    assert d.jamming_strain == pytest.approx(0.15)
    assert study[0.62].jamming_strain == pytest.approx(0.05)
    np.testing.assert_allclose(d.z_all, 3.0 + 5.0 * d.strain)
    np.testing.assert_allclose(d.mean_force, np.mean([s["mean_force"] for s in series[:3]], axis=0))


def test_inertial_number_is_the_rate_over_the_pressure_time_and_its_geomean_over_seeds():
    # 3D: I = rate d / sqrt(P / rho), d = 1, rho = 6 / pi: P = 100 gives I = 1e-3 sqrt(6 / (100 pi))
    d = dem_shear_study([_series(0.0), _series(0.0, pressure_jammed=400.0)], [0.6, 0.6], 3, 1e-3)[0.6]
    one, two = (1e-3 * np.sqrt(6 / np.pi / P) for P in (100.0, 400.0))
    assert d.inertial[0][1] == pytest.approx(one) and d.inertial[1][1] == pytest.approx(two)
    assert d.inertial_geomean[1] == pytest.approx(np.sqrt(one * two))
    assert one < QUASISTATIC_I and [t.kind for t in d.transitions] == ["from-start", "from-start"]
    assert np.isnan(d.jamming_strain)
