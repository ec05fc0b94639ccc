import numpy as np
import pytest

from analysis.io.geometry import box_matrix, cell_width, image_shift, minimum_image
from tests.conftest import two_disc_frame


def test_pair_across_sheared_boundary_2d():
    f = two_disc_frame(tilt=3.0)
    sep = f.position[1] - f.position[0]
    got = minimum_image(sep, f.box_lengths, f.box_tilt)
    np.testing.assert_allclose(got, [0.2, 0.5], atol=1e-12)
    # an orthogonal-box minimum image (ignoring the Lees-Edwards shift) is wrong here
    naive = sep - np.round(sep / f.box_lengths) * f.box_lengths
    assert np.linalg.norm(naive - [0.2, 0.5]) > 1.0
    n = image_shift([0.2, 0.5], sep, f.box_lengths, f.box_tilt)
    np.testing.assert_allclose(n, np.round(n), atol=1e-12)
    assert round(n[1]) == 1          # crossed the gradient (y) boundary once


def test_pair_across_sheared_boundary_3d():
    L, tilt = np.array([8.0, 9.0, 10.0]), -2.5       # tilt xz: flow x, gradient z
    xi = np.array([7.9, 4.0, 0.1])
    xj = xi + [0.3, -0.2, -0.4] + [tilt, 0, L[2]]    # j - c is the image in contact
    xj[0] %= L[0]
    got = minimum_image(xj - xi, L, tilt)
    np.testing.assert_allclose(got, [0.3, -0.2, -0.4], atol=1e-12)


@pytest.mark.parametrize("dim", [2, 3])
def test_minimum_image_is_shortest_of_all_images(dim):
    rng = np.random.default_rng(7)
    L = rng.uniform(4, 9, dim)
    for tilt in (0.0, 0.49 * L[0], -0.5 * L[0], 0.37 * L[0]):
        H = box_matrix(L, tilt)
        delta = rng.uniform(-2, 2, (200, dim)) * L
        got = minimum_image(delta, L, tilt)
        shifts = np.array(np.meshgrid(*[np.arange(-4, 5)] * dim)).reshape(dim, -1).T
        cands = delta[:, None, :] + shifts @ H.T
        best = np.min(np.linalg.norm(cands, axis=2), axis=1)
        np.testing.assert_allclose(np.linalg.norm(got, axis=1), best, rtol=1e-12)
        n = image_shift(got, delta, L, tilt)
        np.testing.assert_allclose(n, np.round(n), atol=1e-9)


@pytest.mark.parametrize("dim", [2, 3])
def test_cell_width_is_the_narrowest_face_distance_and_no_image_is_shorter(dim):
    """cell_width bounds every periodic image vector from below (so a pair closer than
    half of it has one nearest image), is the same for tilts one box length apart (the
    same lattice), and in 2D equals the slanted faces' distance lx ly / sqrt(ly^2 + t^2)
    or ly, whichever is smaller."""
    rng = np.random.default_rng(11)
    for _ in range(30):
        L = rng.uniform(2, 9, dim)
        tilt = rng.uniform(-2, 2) * L[0]
        width = cell_width(L, tilt)
        assert width == pytest.approx(cell_width(L, tilt + L[0]), rel=1e-12)
        H = box_matrix(L, tilt)
        shifts = np.array(np.meshgrid(*[np.arange(-6, 7)] * dim)).reshape(dim, -1).T
        shifts = shifts[np.any(shifts != 0, axis=1)]
        assert np.linalg.norm(shifts @ H.T, axis=1).min() >= width * (1 - 1e-12)
        if dim == 2:
            t = tilt - L[0] * np.round(tilt / L[0])
            expected = min(L[1], L[0] * L[1] / np.hypot(L[1], t))
            assert width == pytest.approx(expected, rel=1e-12)
