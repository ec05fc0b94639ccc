"""The gap contact rule, its record in the network file, force balance across small
gaps, the Z conventions, and the compressed-fluid initial state."""

import h5py
import numpy as np
import pytest

from analysis.forces.balance import ForceBalance, random_guess
from analysis.forces.equilibrium import contact_basis, equilibrium_matrix
from analysis.io.geometry import box_matrix, minimum_image
from analysis.io.arrays import network_frame
from analysis.io.neighbours import gap_contacts
from analysis.io.network import (
    Frame,
    Network,
    NetworkFormatError,
    read_network,
    write_network,
)
from analysis.observables.contacts import contact_number, rattlers
from analysis.rigidity.lattices import diluted_triangular
from tests.conftest import TEMPLATES, run_lammps

H_C = 1e-4


def _pair_across_the_gradient_boundary(dim, tilt_fraction, separation):
    """Two particles whose closest image lies across the sheared (gradient) boundary, at
    centre distance ``separation``; returns (position, radius, lengths, tilt, branch)."""
    L = np.full(dim, 6.0)
    tilt = tilt_fraction * L[0]
    H = box_matrix(L, tilt)
    direction = np.zeros(dim)
    direction[0], direction[-1] = 0.6, 0.8                  # unit vector with a gradient part
    branch = separation * direction
    xi = np.full(dim, 2.0)
    xi[-1] = L[-1] - 0.3                                    # near the top of the box
    xj_image = xi + branch                                  # above the box
    shift = np.zeros(dim)
    shift[-1] = -1
    xj = xj_image + H @ shift                               # through the top: x moves by tilt
    xj[0] %= L[0]
    return np.array([xi, xj]), np.array([0.5, 0.5]), L, tilt, branch


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("tilt_fraction", [0.0, 0.3, 0.5, -0.5, -0.2, 0.7])
def test_gap_rule_across_lees_edwards_images_at_every_tilt(dim, tilt_fraction):
    """At 0.9 h_c a pair is a contact, with the branch through the image in contact; at
    1.1 h_c it is not (tilts past L/2 are what a flip leaves behind, -L/2)."""
    reach = 1.0
    pos, radius, L, tilt, branch = _pair_across_the_gradient_boundary(
        dim, tilt_fraction, reach * (1 + 0.9 * H_C))
    contacts, b = gap_contacts(pos, radius, L, tilt, H_C)
    assert contacts.tolist() == [[0, 1]]
    np.testing.assert_allclose(b[0], branch, atol=1e-12)
    pos, radius, L, tilt, _ = _pair_across_the_gradient_boundary(dim, tilt_fraction,
                                                                  reach * (1 + 1.1 * H_C))
    assert gap_contacts(pos, radius, L, tilt, H_C)[0].shape == (0, 2)
    # the overlap rule (h_c = 0) drops a pair with a positive gap, keeps an overlapping one
    assert gap_contacts(pos, radius, L, tilt, 0.0)[0].shape == (0, 2)
    pos, radius, L, tilt, _ = _pair_across_the_gradient_boundary(dim, tilt_fraction, 0.999)
    assert gap_contacts(pos, radius, L, tilt, 0.0)[0].tolist() == [[0, 1]]


@pytest.mark.parametrize("dim", [2, 3])
def test_gap_rule_equals_all_pairs_and_is_nested_in_h_c(dim):
    """Random dense configuration in a strongly tilted box: the rule's contacts are the
    all-pairs minimum-image answer, and a larger h_c only adds contacts."""
    rng = np.random.default_rng(7)
    L = np.full(dim, 5.0)
    tilt = 0.45 * L[0]
    n = 150 if dim == 3 else 60
    pos = rng.random((n, dim)) @ box_matrix(L, tilt).T
    radius = rng.uniform(0.3, 0.42, n)
    a, b = np.triu_indices(n, 1)
    d = np.linalg.norm(minimum_image(pos[b] - pos[a], L, tilt), axis=1)
    previous = set()
    for h in (0.0, 1e-3, 1e-2, 5e-2):
        contacts, branch = gap_contacts(pos, radius, L, tilt, h)
        expect = {(int(i), int(j)) for i, j in zip(a, b)
                  if d[np.flatnonzero((a == i) & (b == j))[0]] < (radius[i] + radius[j]) * (1 + h)}
        got = {tuple(map(int, c)) for c in contacts}
        assert got == expect
        assert previous <= got
        previous = got
        np.testing.assert_allclose(np.linalg.norm(branch, axis=1),
                                   [d[np.flatnonzero((a == i) & (b == j))[0]] for i, j in contacts])


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("L", [1200.0, 4000.0])
def test_gap_rule_finds_the_pairs_float32_rounding_would_push_out_in_a_large_box(dim, L):
    """The candidate search runs in float32.  At coordinates ~L a separation rounds by up
    to ~1e-7 L (1.2e-4 at the 10^6-disc box, L ~ 1200: more than a fixed 1e-4 margin).
    Among many pairs within the gap near the far corner, the ones float32 moves furthest
    out must still be contacts, and the ones just beyond the gap must not."""
    rng = np.random.default_rng(3)
    n, R, h = 200_000, 0.5, 1e-5
    a = L - 10 + 9 * rng.random((n, dim))
    u = rng.normal(size=(n, dim))
    u /= np.linalg.norm(u, axis=1)[:, None]
    for s, is_contact in ((2 * R * (1 + 0.5 * h), True), (2 * R * (1 + 2 * h), False)):
        b = a + s * u
        moved = np.linalg.norm(a.astype(np.float32).astype(float) - b.astype(np.float32).astype(float), axis=1)
        for k in np.argsort(moved)[-5:]:                     # the pairs rounding moves furthest out
            pos = np.array([a[k], b[k], np.full(dim, 10.0)])
            contacts, branch = gap_contacts(pos, np.full(3, R), np.full(dim, L), 0.3 * L, h)
            assert (contacts.tolist() == [[0, 1]]) == is_contact, (s, moved[k] - s)
            if is_contact:
                np.testing.assert_allclose(np.linalg.norm(branch[0]), s, rtol=1e-12)


def test_gap_rule_rejects_a_negative_gap():
    with pytest.raises(ValueError, match="gap"):
        gap_contacts(np.zeros((2, 2)), np.ones(2), [5.0, 5.0], 0.0, -1e-6)


def _gapped_network(gap_recorded):
    pos, radius, L, tilt, branch = _pair_across_the_gradient_boundary(2, 0.3, 1.0 + 0.5 * H_C)
    frame = Frame(strain=0.0, box_lengths=L, box_tilt=tilt, position=pos, radius=radius,
                  contacts=np.array([[0, 1]]), branch=branch[None, :], energy=0.0)
    attrs = {"contact_rule": "gap", "contact_gap": gap_recorded} if gap_recorded is not None else {}
    return Network(dim=2, frames=[frame], attrs=attrs)


def test_reader_accepts_a_recorded_gap_and_rejects_a_longer_branch(tmp_path):
    path = tmp_path / "gap.h5"
    write_network(path, _gapped_network(H_C))
    net = read_network(path)
    assert net.attrs["contact_gap"] == H_C and net.frames[0].n_contacts == 1
    # the same pair without a recorded gap rule is not a contact
    with pytest.raises(NetworkFormatError, match=r"exceeds r_i \+ r_j"):
        write_network(tmp_path / "nogap.h5", _gapped_network(None))
    # a file whose recorded gap is smaller than its branch allows is rejected on read
    with h5py.File(path, "r+") as h5:
        h5.attrs["contact_gap"] = 0.1 * H_C
    with pytest.raises(NetworkFormatError, match="contact_gap"):
        read_network(path)
    with h5py.File(path, "r+") as h5:
        h5.attrs["contact_gap"] = -1.0
    with pytest.raises(NetworkFormatError, match="'contact_gap' = -1.0"):
        read_network(path)
    assert not (tmp_path / "nogap.h5").exists()


def test_force_balance_across_small_positive_gaps():
    """A triangular crystal whose neighbours are 1e-4 apart (delta < 0): lever arms
    a_i + a_j = |b|, Newton's third law contact by contact, and a balanced solution."""
    frame = diluted_triangular(8, 8, keep=1.0, radius=0.5 / (1 + 1e-4))
    basis = contact_basis(frame)
    np.testing.assert_allclose(basis.lever_i + basis.lever_j,
                               np.linalg.norm(frame.branch, axis=1), rtol=1e-15)
    assert np.all(basis.lever_i > frame.radius[frame.contacts[:, 0]])     # beyond the surface
    M = equilibrium_matrix(basis)
    R = basis.rows_per_particle
    rng = np.random.default_rng(1)
    F = rng.normal(size=M.shape[1])
    for c in rng.choice(basis.n_contacts, 15, replace=False):
        Fc = np.zeros_like(F)
        Fc[c::basis.n_contacts] = F[c::basis.n_contacts]
        out = (M @ Fc).reshape(-1, R)
        i, j = basis.contacts[c]
        np.testing.assert_allclose(out[i, :2] + out[j, :2], 0, atol=1e-14)
        f_ij = out[i, :2]
        moment = basis.branch[c, 0] * -f_ij[1] - basis.branch[c, 1] * -f_ij[0]
        tau = out[i, 2] * basis.radius[i] + out[j, 2] * basis.radius[j]
        assert abs(tau + moment) < 1e-13
    for mu in (np.inf, 1.0):
        sol = ForceBalance(basis, mu=mu).solve(random_guess(basis, mu, np.random.default_rng(2)))
        assert sol.status == "solved", sol.message
        assert sol.rel_residual < 1e-12
        assert sol.F[:basis.n_contacts].min() >= 0
        assert np.abs(M @ sol.F).max() < 1e-12 * sol.mean_force


def test_z_conventions_on_a_ring_and_a_core():
    """A ring of 6 (every particle 2 contacts) joined to nothing: the 2-core keeps it
    (Z = 2), the (D+1)-core is empty; a 4-clique in 3D survives both."""
    ring = np.array([[k, (k + 1) % 6] for k in range(6)])
    ring = np.sort(ring, axis=1)
    zc = contact_number(6, ring, 3)
    assert zc.z == 0 and zc.z_core2 == 2.0 and zc.z_all == 2.0 and zc.z_single_pass == 0
    assert rattlers(6, ring, 3, min_contacts=2).sum() == 0
    clique = np.array([[i, j] for i in range(4) for j in range(i + 1, 4)])
    pendant = np.vstack([clique, [[3, 4]]])                   # particle 4 hangs on by one
    zc = contact_number(5, pendant, 2)
    assert zc.z == 3.0 and zc.z_core2 == 3.0
    assert zc.z_single_pass == pytest.approx((3 + 3 + 3 + 4) / 4)


def _fluid_init(outdir, dim, N, phi, seed, insertion="rsa", check=True):
    extra = ["-var", "phi_start", 0.35 if dim == 2 else 0.2] if dim else []
    r = run_lammps(outdir, ["init.data"], "-in", TEMPLATES / "init_fluid.lmp",
                   "-var", "minimize", TEMPLATES / "minimize.lmp", "-var", "dim", dim,
                   "-var", "N", N, "-var", "phi", phi, "-var", "seed", seed, "-var", "insertion", insertion,
                   "-var", "compress_steps", 20000, "-var", "hold_steps", 2000, *extra)
    if not check:
        return r
    assert r.returncode == 0, r.stderr
    return outdir / "init.data", (outdir / "log.txt").read_text()


def _data_positions(path, dim):
    lines = path.read_text().splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("Atoms")) + 2
    rows = []
    for line in lines[start:]:
        if not line.strip():
            break
        rows.append([float(x) for x in line.split()[:7]])
    rows = np.array(sorted(rows))
    return rows[:, 4:4 + dim], rows[:, 2]


@pytest.mark.slow
@pytest.mark.parametrize("insertion", ["rsa", "relax"])
@pytest.mark.parametrize("dim, N, phi", [(3, 64, 0.58), (2, 64, 0.80)])
def test_fluid_initial_state_is_unjammed_and_deterministic(tmp_path, dim, N, phi, insertion):
    """Both insertions (random sequential addition; random points whose overlaps a
    minimisation removes) end at the target density with no overlap beyond the
    minimiser's residue, and the same seed gives the same file."""
    data, log = _fluid_init(tmp_path / "a", dim, N, phi, 3, insertion)
    printed = log.split("SHEARJAM_INIT energy_per_particle")[-1].split()   # not the echoed command
    epp, fnorm = float(printed[0]), float(printed[2])
    assert epp < 1e-16 or fnorm < 1e-12                       # the stopping rule was met
    pos, diameter = _data_positions(data, dim)
    box = [ln.split() for ln in data.read_text().splitlines() if ln.endswith(("xlo xhi", "ylo yhi", "zlo zhi"))]
    lengths = np.array([float(b[1]) - float(b[0]) for b in box])[:dim]
    volume = np.prod(lengths)
    unit = np.pi / 6 * diameter ** 3 if dim == 3 else np.pi / 4 * diameter ** 2
    assert unit.sum() / volume == pytest.approx(phi, rel=1e-9)   # at the target density
    contacts, branch = gap_contacts(pos, diameter / 2, lengths, 0.0, 0.0)
    if len(contacts):                                           # what overlap is left is tiny
        reach = (diameter[contacts[:, 0]] + diameter[contacts[:, 1]]) / 2
        assert (1 - np.linalg.norm(branch, axis=1) / reach).max() < 1e-6
    again, _ = _fluid_init(tmp_path / "b", dim, N, phi, 3, insertion)
    assert again.read_text() == data.read_text()                # same seed, same state
    other, _ = _fluid_init(tmp_path / "c", dim, N, phi, 4, insertion)
    assert not np.allclose(_data_positions(other, dim)[0], pos)


def test_fluid_insertion_relax_leaves_no_overlap_at_phi_start(tmp_path):
    """The relax insertion at phi_start: random points overlap (2D, phi 0.4: ~1.6
    neighbours within a diameter each), and the minimisation that follows takes the
    energy to the stopping rule's epp_tol with no compression at all (phi = phi_start)."""
    data, log = _fluid_init(tmp_path, 2, 400, 0.35, 5, "relax")
    first = log.split("Energy initial, next-to-last, final =")[1].split()   # the insertion's minimisation
    assert float(first[0]) > 1e-3                                # the random points overlapped
    printed = log.split("SHEARJAM_INSERTION energy_per_particle")[-1].split()  # not the echoed command
    epp, fnorm = float(printed[0]), float(printed[2])
    assert epp < 1e-16 or fnorm < 1e-12                          # and the stopping rule was met
    pos, diameter = _data_positions(data, 2)
    box = [ln.split() for ln in data.read_text().splitlines() if ln.endswith(("xlo xhi", "ylo yhi"))]
    lengths = np.array([float(b[1]) - float(b[0]) for b in box])
    contacts, branch = gap_contacts(pos, diameter / 2, lengths, 0.0, 0.0)
    if len(contacts):
        reach = (diameter[contacts[:, 0]] + diameter[contacts[:, 1]]) / 2
        assert (1 - np.linalg.norm(branch, axis=1) / reach).max() < 1e-6


def test_fluid_insertion_unknown_is_refused(tmp_path):
    r = _fluid_init(tmp_path, 2, 20, 0.5, 1, "grid", check=False)
    assert r.returncode != 0
    assert "insertion = grid: expected rsa or relax" in (tmp_path / "log.txt").read_text() + r.stdout + r.stderr
    assert not (tmp_path / "init.data").exists()


@pytest.mark.slow
@pytest.mark.parametrize("dim", [2, 3])
def test_gap_rule_on_lammps_dumps_agrees_with_the_pair_list(tmp_path, lammps_runs, dim):
    """Two independent contact finders on real AQS dumps past a tilt flip: h_c = 0 from
    the positions gives exactly LAMMPS's overlapping pairs; h_c = 1e-5 contains them; a
    negative gap or two rules at once are refused with no file left."""
    from tests.conftest import run_cli

    folder = lammps_runs[(dim, 1)]
    args = [folder / "atoms.dump", folder / "contacts.dump", "--dim", dim]
    paths = {}
    for name, rule in (("overlap", []), ("gap0", ["--gap", 0]), ("gap", ["--gap", 1e-5])):
        paths[name] = tmp_path / f"{name}.h5"
        r = run_cli("import-lammps", *args, *rule, "-o", paths[name])
        assert r.returncode == 0, r.stderr
    overlap, gap0, gap = (read_network(paths[k]) for k in ("overlap", "gap0", "gap"))
    assert overlap.attrs["contact_rule"] == "overlap" and gap.attrs["contact_rule"] == "gap"
    assert max(abs(f.box_tilt) / f.box_lengths[0] for f in gap.frames) > 0.3
    for fo, f0, fg in zip(overlap.frames, gap0.frames, gap.frames):
        np.testing.assert_array_equal(f0.contacts, fo.contacts)
        np.testing.assert_allclose(f0.branch, fo.branch, atol=1e-9)
        assert {tuple(c) for c in fo.contacts} <= {tuple(c) for c in fg.contacts}
    for bad in (["--gap", -1], ["--gap", 1e-5, "--overlap-min", 1e-9]):
        out = tmp_path / "bad.h5"
        r = run_cli("import-lammps", *args, *bad, "-o", out)
        assert r.returncode == 2 and r.stderr.count("\n") == 1 and "gap" in r.stderr
        assert not out.exists()


def test_gap_rule_refuses_what_the_contact_search_cannot_resolve():
    """A cell narrower than twice the contact distance (a pair could touch through two
    images), a non-finite or non-positive radius or position, and a cell beyond float32's
    resolution are each named by network_frame, not met inside the search."""
    two = np.array([[0.5, 1.0], [1.49, 1.0]])
    frame = network_frame(two, 0.5, [2.1, 2.1], gap=1e-5)           # 2.1 / 2 > 1 + 1e-5
    assert frame.contacts.tolist() == [[0, 1]]
    cases = {
        "half the cell's width": (two, 0.5, [1.99, 5.0], 0.0),
        "radius > 0": (two, [0.5, np.nan], [5.0, 5.0], 0.0),
        "finite numbers": (np.array([[0.5, 1.0], [np.inf, 1.0]]), 0.5, [5.0, 5.0], 0.0),
        "finite lengths": (two, 0.5, [5.0, np.inf], 0.0),
        "float32": (two, 0.5, [5.0, 2.1e5], 0.0),
    }
    for message, (pos, radius, box, tilt) in cases.items():
        with pytest.raises(NetworkFormatError, match=message):
            network_frame(pos, radius, box, tilt, gap=1e-5)
