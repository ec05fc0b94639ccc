"""Observables of the figures on inputs with known answers: power-law fits, force
distributions, g(r) and gaps, stability criteria, ensemble baselines, stress
correlations, anisotropies, jamming thresholds."""

from types import SimpleNamespace

import numpy as np
import pytest
from networks import fcc_lattice, triangular_lattice

from analysis.forces.equilibrium import stress_anisotropy
from analysis.io.arrays import network_frame
from analysis.io.geometry import minimum_image
from analysis.io.neighbours import pairs_within
from analysis.observables.contacts import fabric_anisotropy
from analysis.observables.ensemble_stats import null_space_zero, random_angle_baseline
from analysis.observables.force_distribution import force_distribution
from analysis.observables.jamming import (
    isostatic_transition,
    jamming_transition,
    percolation_transition,
)
from analysis.observables.pair_correlation import (
    gap_statistics,
    gaps,
    radial_distribution,
)
from analysis.observables.power_law import fit_power_law, sample_power_law
from analysis.observables.stability import StabilityRow, marginal_strain, strain_windows
from analysis.observables.stress_correlation import stress_correlation

# --- power laws -----------------------------------------------------------------------

@pytest.mark.parametrize("a", [0.4, 1.7, -0.45, -1.0, 3.0])
def test_power_law_fit_recovers_exponent(a):
    rng = np.random.default_rng(7)
    x = sample_power_law(a, 1e-4, 1.0, 5000, rng)
    fit = fit_power_law(x, 1e-4, 1.0)
    assert fit.n_samples == 5000
    assert abs(fit.exponent - a) < 4 * fit.error
    assert 0 < fit.error < 0.1


def test_power_law_error_scales_as_inverse_sqrt_n_and_ignores_out_of_range():
    rng = np.random.default_rng(3)
    small = fit_power_law(sample_power_law(0.5, 0.01, 1, 1000, rng), 0.01, 1)
    big = fit_power_law(sample_power_law(0.5, 0.01, 1, 16000, rng), 0.01, 1)
    assert big.error / small.error == pytest.approx(0.25, rel=0.1)
    # samples outside the range (here a different law) do not bias the fit
    mixed = np.concatenate([sample_power_law(0.5, 0.01, 1, 8000, rng),
                            sample_power_law(-2.0, 1.0, 10.0, 8000, rng)])
    fit = fit_power_law(mixed, 0.01, 0.99)
    assert fit.n_total == 16000 and abs(fit.exponent - 0.5) < 4 * fit.error


def test_power_law_too_few_samples_and_bad_range():
    assert not fit_power_law([0.1, 0.2], 0.01, 1).ok
    with pytest.raises(ValueError, match="0 < lo < hi"):
        fit_power_law([0.1], 0.0, 1.0)


# --- force distributions ---------------------------------------------------------------

def test_force_distribution_exponents_zeros_and_normalisation():
    rng = np.random.default_rng(11)
    theta = 0.6
    solutions = []
    for s in range(4):
        f = sample_power_law(theta, 1e-6, 1.0, 20000, rng) * 10.0 ** s  # arbitrary scale
        solutions.append(np.concatenate([f, np.zeros(500)]))
    fd = force_distribution(solutions)
    assert fd.n_solutions == 4 and fd.n_zero == 2000
    assert fd.zero_fraction == pytest.approx(2000 / 82000)
    # each solution divided by its own mean: the pooled mean is 1 up to the zeros' share
    assert fd.forces.mean() == pytest.approx(82000 / 80000, rel=0.01)
    for fit in (fd.theta, fd.theta_b):
        assert abs(fit.exponent - theta) < 4 * fit.error
    x, p = fd.histogram(bins=50)
    assert np.sum(p * np.diff(np.linspace(0, fd.forces.max(), 51))) == pytest.approx(1.0)
    # an unjammed frame (F = 0) contributes no distribution
    assert force_distribution([np.zeros(10)]).n_solutions == 0


# --- pair correlations and gaps --------------------------------------------------------

@pytest.mark.parametrize("dim", [2, 3])
def test_pairs_within_matches_brute_force_in_a_strongly_tilted_box(dim):
    rng = np.random.default_rng(dim)
    L = np.array([6.0, 5.0, 7.0][:dim])
    tilt = 0.5 * L[0]
    x = rng.random((300, dim)) * L
    pairs, r = pairs_within(x, L, tilt, 1.3)
    i, j = np.triu_indices(len(x), 1)
    d = np.linalg.norm(minimum_image(x[j] - x[i], L, tilt), axis=1)
    want = {(a, b) for a, b, dd in zip(i, j, d) if dd <= 1.3}
    assert {tuple(p) for p in pairs} == want
    np.testing.assert_allclose(np.sort(r), np.sort(d[d <= 1.3]), rtol=0, atol=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_ideal_gas_g_is_one(dim):
    rng = np.random.default_rng(5)
    L = np.array([12.0] * dim)
    x = rng.random((4000 if dim == 3 else 3000, dim)) * L
    rdf = radial_distribution(x, L, 0.25 * L[0], r_max=3.0, bins=6)
    assert np.all(np.abs(rdf.g[1:] - 1.0) < 0.05)


@pytest.mark.parametrize("frame, z", [(fcc_lattice(n=4), 12), (triangular_lattice(8, 8), 6)])
def test_lattice_g_first_shell_integrates_to_coordination(frame, z):
    nn = np.linalg.norm(frame.branch, axis=1).min()
    rdf = radial_distribution(frame.position, frame.box_lengths, frame.box_tilt,
                              r_max=1.2 * nn, bins=240)
    dr = rdf.r[1] - rdf.r[0]
    lo, hi = rdf.r - dr / 2, rdf.r + dr / 2
    shell = (4 * np.pi / 3 * (hi ** 3 - lo ** 3) if frame.dim == 3 else np.pi * (hi ** 2 - lo ** 2))
    assert np.sum(rdf.density * rdf.g * shell) == pytest.approx(z, rel=1e-12)
    assert rdf.r[np.argmax(rdf.g)] == pytest.approx(nn, abs=dr)


def test_gaps_are_exact_in_float64_far_from_the_origin():
    h_true = 3e-8                   # below float32's resolution at coordinates ~ 40
    x = np.array([[40.0, 40.0], [40.0 + 1.0 * (1 + h_true), 40.0], [43.0, 41.5]])
    frame = network_frame(x, [0.5, 0.5, 0.5], [50.0, 50.0])
    h = gaps(frame, 1e-3)
    assert h.size == 1 and h[0] == pytest.approx(h_true, rel=1e-6)


def test_gap_exponent_of_a_lattice_with_power_law_gaps():
    # pairs of discs with gaps drawn from h^(-0.4): gamma_g = 0.4 recovered
    rng = np.random.default_rng(2)
    h = sample_power_law(-0.4, 1e-5, 0.05, 4000, rng)
    x = np.zeros((2 * h.size, 2))
    x[0::2, 0] = 3.0 * np.arange(h.size) % 300 + 1
    x[0::2, 1] = 3.0 * (np.arange(h.size) // 100) + 1
    x[1::2] = x[0::2] + np.column_stack([1.0 + h, np.zeros(h.size)])
    # only positions, radii and the box matter: a Frame is not needed
    frame = SimpleNamespace(position=x, radius=np.full(len(x), 0.5), box_lengths=np.array([300.0, 123.0]),
                            box_tilt=0.0, n_particles=len(x))
    stats = gap_statistics([frame], gap_range=(1e-5, 0.05))
    assert stats.fit.n_samples == 4000
    assert abs(stats.gamma_g - 0.4) < 4 * stats.gamma_g_error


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


# --- ensembles -----------------------------------------------------------------------------

def test_random_angle_baselines():
    rng = np.random.default_rng(0)
    # uniform components: cos = E[x]^2 / E[x^2] = 3/4 (the paper's 41.4 deg)
    a = random_angle_baseline(rng.random(100000), 4000, n_vectors=24, rng=rng)
    assert a == pytest.approx(np.degrees(np.arccos(0.75)), abs=0.3)
    # exponential components: cos = 1/2
    a = random_angle_baseline(rng.exponential(size=100000), 4000, n_vectors=24, rng=rng)
    assert a == pytest.approx(60.0, abs=0.5)


def test_null_space_zero_of_a_noisy_line():
    rng = np.random.default_rng(4)
    x = np.linspace(0.57, 0.64, 8)
    y = 2.0 * (x - 0.55) + rng.normal(0, 0.002, x.size)
    fit = null_space_zero(x, y)
    assert abs(fit.zero - 0.55) < 4 * fit.zero_error and fit.zero_error < 0.01
    assert np.isnan(null_space_zero([0.6], [0.1]).zero)


# --- stress correlation -----------------------------------------------------------------------

def test_stress_correlation_uncorrelated_and_plane_wave():
    rng = np.random.default_rng(9)
    L = np.array([10.0, 10.0, 10.0])
    x = rng.random((3000, 3)) * L
    noise = stress_correlation(x, rng.normal(size=3000), L, 3.0, r_max=4.0, bins=8)
    assert np.all(np.abs(noise.correlation) < 5 / np.sqrt(noise.n_pairs))
    # s = cos(k y) is periodic in the tilted box; averaged over directions C = sin(kr)/(kr)
    k = 2 * np.pi / L[1]
    wave = stress_correlation(x, np.cos(k * x[:, 1]), L, 3.0, r_max=4.0, bins=8)
    kr = k * wave.distance
    np.testing.assert_allclose(wave.correlation, np.sin(kr) / kr, atol=0.05)


# --- anisotropies -------------------------------------------------------------------------------

def test_stress_anisotropy_isotropic_and_uniaxial():
    assert stress_anisotropy(np.eye(3)) == pytest.approx(0.0, abs=1e-15)
    assert stress_anisotropy(np.diag([1.0, 0.0, 0.0])) == pytest.approx(1.0)
    assert stress_anisotropy(np.diag([2.0, 1.0])) == pytest.approx(-1 / 3)   # 2D, as printed
    R = np.linalg.qr(np.random.default_rng(0).normal(size=(3, 3)))[0]     # rotation invariant
    P = np.diag([3.0, 2.0, 1.0])
    assert stress_anisotropy(R @ P @ R.T) == pytest.approx(stress_anisotropy(P))


def test_fabric_anisotropy_of_crystals_and_a_chain():
    assert fabric_anisotropy(triangular_lattice(6, 6).branch) == pytest.approx(0.0, abs=1e-12)
    assert fabric_anisotropy(fcc_lattice(3).branch) == pytest.approx(0.0, abs=1e-12)
    assert fabric_anisotropy(np.array([[1.0, 0.0], [-2.0, 0.0]])) == pytest.approx(1.0)
    assert np.isnan(fabric_anisotropy(np.empty((0, 3))))


# --- jamming thresholds --------------------------------------------------------------------------

def test_jamming_transition_on_synthetic_steps():
    strain = np.linspace(0, 1, 101)
    f = np.where(strain < 0.2, 1e-12, 1.0 + 0.1 * np.sin(30 * strain))
    t = jamming_transition(strain, f)
    assert t.kind == "found" and t.strain == pytest.approx(0.2)
    f_nan = np.where(strain < 0.3, np.nan, 2.0)        # unsolved frames before the jump
    assert jamming_transition(strain, f_nan).strain == pytest.approx(0.3)
    assert jamming_transition(strain, np.ones(101)).kind == "from-start"
    assert jamming_transition(strain, np.zeros(101)).kind == "never"


def test_isostatic_transition():
    strain = np.linspace(0, 1, 11)
    assert isostatic_transition(strain, 3.0 + 2 * strain, 3).strain == pytest.approx(0.5)
    assert isostatic_transition(strain, np.full(11, 4.5), 3).kind == "from-start"
    assert isostatic_transition(strain, np.full(11, 3.0), 2).kind == "from-start"
    assert isostatic_transition(strain, np.zeros(11), 2).kind == "never"


def test_percolation_transition_counts_unknown_frames_as_not_percolating():
    strain = np.linspace(0, 1, 6)
    assert percolation_transition(strain, [0, np.nan, 0, 1, 0, 1]).strain == pytest.approx(0.6)
    assert percolation_transition(strain, [1, 0, 0, 0, 0, 0]).kind == "from-start"
    assert percolation_transition(strain, [np.nan] * 6).kind == "never"
