"""The contact-rule scan (Z_all at every gap from stored positions) and the pre-registered
calibration rule of docs/claims.md."""

import numpy as np
import pytest

from analysis.io.arrays import network_frame
from analysis.io.neighbours import gap_contacts
from analysis.io.network import Network, write_network
from analysis.io.table import read_table, table_of
from analysis.observables.contact_scan import (
    SCAN_GAPS,
    calibrate_gap,
    column_name,
    contact_scan,
    crossing_gap,
    gaps_of,
    local_exponent,
    relative_gaps,
    steady_z,
)
from tests.conftest import run_cli
from tests.networks import fcc_lattice, triangular_lattice


def _random_packing(dim, n, seed, tilt_fraction):
    """Random positions of 50:50 bidisperse particles in a sheared box: pair gaps of every
    size, none at a grid gap exactly."""
    rng = np.random.default_rng(seed)
    radius = np.where(np.arange(n) % 2, 0.7, 0.5)
    L = np.full(dim, (n * 0.6) ** (1.0 / dim) * 1.2)
    pos = rng.uniform(0, 1, (n, dim)) * L
    return network_frame(pos, radius, L, tilt_fraction * L[0])


@pytest.mark.parametrize("dim,tilt", [(2, 0.0), (2, 0.37), (3, -0.21), (3, 0.5)])
def test_scan_counts_equal_the_gap_rule_at_every_gap(dim, tilt):
    """Two independent counts: one search at the largest gap, cumulated, against the gap
    rule's own search at each gap (the network import's contacts)."""
    f = _random_packing(dim, 300, 7 + dim, tilt)
    scan = contact_scan([f], SCAN_GAPS)
    for h in SCAN_GAPS:
        c, _ = gap_contacts(f.position, f.radius, f.box_lengths, f.box_tilt, h)
        assert scan[column_name(h)][0] == pytest.approx(2.0 * len(c) / f.n_particles, abs=0)
    z = [scan[column_name(h)][0] for h in SCAN_GAPS]
    assert np.all(np.diff(z) >= 0) and z[-1] > z[0]        # more pairs pass a larger gap


def test_lattices_switch_on_at_their_nearest_neighbour_gap():
    """Triangular discs and FCC spheres at a nearest-neighbour gap g: Z_all = 0 for h <= g
    and the lattice's 6 / 12 above, up to h = 1e-2 (the next shell is far)."""
    g = 2.5e-4
    tri = triangular_lattice(radius=0.5 / (1 + g))
    fcc = fcc_lattice(radius=1 / np.sqrt(8) / (1 + g))
    for frame, z_lattice in ((tri, 6.0), (fcc, 12.0)):
        scan = contact_scan([frame], SCAN_GAPS)
        for h in SCAN_GAPS:
            assert scan[column_name(h)][0] == (z_lattice if h > g * 1.0001 else 0.0), h
        np.testing.assert_allclose(relative_gaps(frame, 1e-2), g, rtol=1e-9)


def test_overlapping_pairs_count_at_zero_gap():
    f = triangular_lattice(radius=0.51)                    # 2 % overlaps
    assert contact_scan([f], [0.0])[column_name(0.0)][0] == 6.0
    assert np.all(relative_gaps(f, 0.0) < 0)


def test_scan_table_round_trips_through_the_cli(tmp_path):
    frames = [_random_packing(2, 200, s, 0.1 * s) for s in range(3)]
    for k, f in enumerate(frames):
        f.strain = 0.1 * k
    net = tmp_path / "net.h5"
    write_network(net, Network(dim=2, frames=frames))
    out = tmp_path / "scan.csv"
    r = run_cli("contact-scan", net, "-o", out, "--gaps", "3e-4,0,1e-5")
    assert r.returncode == 0, r.stderr
    t = read_table(out)
    assert gaps_of(t) == [0.0, 1e-5, 3e-4]
    np.testing.assert_array_equal(t["strain"], [0.0, 0.1, 0.2])
    ref = contact_scan(frames, [0.0, 1e-5, 3e-4])
    for h in (0.0, 1e-5, 3e-4):
        np.testing.assert_array_equal(t[column_name(h)], ref[column_name(h)])


@pytest.mark.parametrize("gaps", ["1e-5,-1", "1e-5,,2e-5", "nan", "1e-5,1e-5", "x"])
def test_bad_gap_lists_are_one_line_and_exit_2(tmp_path, gaps):
    net = tmp_path / "net.h5"
    write_network(net, Network(dim=2, frames=[_random_packing(2, 50, 1, 0.0)]))
    r = run_cli("contact-scan", net, "-o", tmp_path / "scan.csv", "--gaps", gaps)
    assert r.returncode == 2
    assert "--gaps" in r.stderr and not (tmp_path / "scan.csv").exists()


def _synthetic_scan(a, b, strains=np.linspace(0, 1, 31)):
    """A scan whose every frame has Z_all(h) = a + b log10 h (h > 0), and a - 9 b at h = 0."""
    gaps = list(SCAN_GAPS)
    rows = {"strain": strains, "n_particles": np.full(strains.size, 100.0)}
    for h in gaps:
        rows[column_name(h)] = np.full(strains.size, a + b * (np.log10(h) if h > 0 else -9))
    return table_of(rows)


def test_calibration_recovers_a_known_crossing():
    """Z linear in log10 h: the interpolation is exact, so h_s = 10^((target - a)/b), and
    h_c* is the geometric mean over seeds."""
    target = 5.175
    seeds = [(6.5, 0.4), (6.6, 0.4), (6.4, 0.35)]
    cal = calibrate_gap([_synthetic_scan(a, b) for a, b in seeds], target)
    expect = [10 ** ((target - a) / b) for a, b in seeds]
    np.testing.assert_allclose(cal.per_seed, expect, rtol=1e-12)
    assert cal.ok and cal.h_star == pytest.approx(10 ** np.mean(np.log10(expect)), rel=1e-12)
    assert cal.log10_error == pytest.approx(np.std(np.log10(expect), ddof=1) / np.sqrt(3), rel=1e-12)
    assert cal.h_used == float(f"{cal.h_star:.2g}")


def test_calibration_uses_the_steady_window_only():
    """Frames before the last third of the strain do not move h_c*."""
    strains = np.linspace(0, 1, 31)
    t = _synthetic_scan(6.5, 0.4, strains)
    cols = dict(t.columns)
    early = strains < 2.0 / 3.0 - 1e-9
    for h in SCAN_GAPS:
        cols[column_name(h)] = np.where(early, 0.0, t[column_name(h)])
    assert calibrate_gap([table_of(cols)], 5.175).h_star == pytest.approx(
        calibrate_gap([t], 5.175).h_star, rel=1e-12)
    gaps, z = steady_z(table_of(cols))
    assert z[gaps == 1e-4][0] == pytest.approx(6.5 - 4 * 0.4)


def test_calibration_fails_when_the_grid_does_not_bracket_the_target():
    high = _synthetic_scan(9.0, 0.1)       # above the target at every positive gap
    cal = calibrate_gap([_synthetic_scan(6.5, 0.4), high], 5.175)
    assert not cal.ok and np.isnan(cal.h_star) and np.isnan(cal.per_seed[1])
    assert np.isnan(crossing_gap([0, 1e-5, 1e-4], [1.0, 2.0, 3.0], 3.5))


def test_local_exponent_of_a_power_law_and_a_plateau():
    gaps = np.array([0, 1e-5, 1e-4, 1e-3])
    mid, slope = local_exponent(gaps, 2.0 + 7.0 * gaps ** 0.4, 2.0)
    np.testing.assert_allclose(slope, 0.4, rtol=1e-9)
    mid, slope = local_exponent(gaps, np.array([2.0, 3.0, 3.0, 3.0]), 2.0)
    np.testing.assert_allclose(slope, 0.0, atol=1e-12)


def test_overlap_scale_of_a_compressed_lattice():
    """Triangular discs of radius 0.51 at spacing 1 overlap by 1 - 1/1.02 of the contact
    distance, every one of the 6N/2 contacts."""
    from analysis.observables.contact_scales import overlap_scale
    f = triangular_lattice(radius=0.51)
    s = overlap_scale(f)
    assert s.n_contacts == 3 * f.n_particles
    for v in (s.median, s.p10, s.p90, s.mean):
        assert v == pytest.approx(1 - 1 / 1.02, rel=1e-9)


def test_near_contact_load_counts_the_band_and_its_share_of_the_force():
    """A random packing's contacts up to gap 3e-3 with random forces (a third of them 0):
    the band (1e-5, 1e-3], its load-bearing contacts and its share of sum f_n."""
    from analysis.forces.ensemble import LOAD_BEARING
    from analysis.observables.contact_scales import near_contact_load, relative_contact_gaps
    rng = np.random.default_rng(3)
    f = _random_packing(2, 200, 5, 0.2)
    frame = network_frame(f.position, f.radius, f.box_lengths, f.box_tilt, gap=3e-3)
    h = relative_contact_gaps(frame)
    assert np.all(h < 3e-3) and h.size > 10
    normal = rng.uniform(0, 1, h.size)
    normal[::3] = 0.0                                        # some contacts carry nothing
    band = (h > 1e-5) & (h <= 1e-3)
    x = near_contact_load(frame, normal, 1.0, 1e-5, 1e-3)
    assert x.n_contacts == h.size and x.n_near == band.sum()
    assert x.n_near_loaded == np.sum(band & (normal > LOAD_BEARING))
    assert x.force_share == pytest.approx(normal[band].sum() / normal.sum())


def test_gap_needed_inverts_z_along_the_strain():
    """Z_all(strain, h) = a + b log10 h + c strain: the gap at which a point (strain, z)
    is reached is 10^((z - a - c strain) / b); beyond the grid it is NaN."""
    from analysis.observables.contact_scan import gap_needed
    strains = np.linspace(0, 1, 11)
    rows = {"strain": strains, "n_particles": np.full(11, 50.0)}
    for h in SCAN_GAPS:
        rows[column_name(h)] = 3.0 + 0.3 * (np.log10(h) if h > 0 else -9) + 2.0 * strains
    t = table_of(rows)
    (h,) = gap_needed([t], 0.3, 2.5)
    assert h == pytest.approx(10 ** ((2.5 - 3.0 - 0.6) / 0.3), rel=1e-9)
    assert np.isnan(gap_needed([t], 0.3, 9.0)[0])
