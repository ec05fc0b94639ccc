"""On inputs with known answers: g(r), near-contact gaps and the pair search (analysis.observables.pair_correlation)."""

from types import SimpleNamespace

import numpy as np
import pytest

from analysis.io.arrays import network_frame
from analysis.io.geometry import minimum_image
from analysis.io.neighbours import pairs_within
from analysis.observables.pair_correlation import (
    gap_statistics,
    gaps,
    radial_distribution,
)
from tests.networks import fcc_lattice, triangular_lattice
from tests.observables.samples import sample_power_law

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
