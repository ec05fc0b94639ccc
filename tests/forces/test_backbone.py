"""The load-bearing backbone (analysis.forces.backbone): known answers, an independent
check contact by contact (scipy's HiGHS linear programs), relabelling."""

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse as sp
from scipy.optimize import linprog

from analysis.forces.backbone import backbone
from analysis.forces.equilibrium import contact_basis, equilibrium_matrix
from analysis.forces.friction import Friction
from analysis.io.arrays import network_frame
from analysis.io.lammps_dump import import_lammps
from tests.forces.solutions import assert_valid
from tests.networks import (
    fcc_lattice,
    pair,
    ring,
    toggle_in_crystal,
    triangular_lattice,
    zigzag_chain,
)

INF = float("inf")


def _certified(bb, frame, mu):
    """The certificate is an admissible balanced solution loading every backbone contact
    and no other (checked with the force tests' own, M-independent checks)."""
    basis = contact_basis(frame)
    assert_valid(SimpleNamespace(status="solved", F=bb.certificate, rel_residual=bb.rel_residual), basis, mu)
    fn = bb.certificate[:frame.n_contacts]
    assert np.all(fn[bb.contact] > 0) and np.all(fn[~bb.contact] == 0)


@pytest.mark.parametrize("frame", [triangular_lattice(), fcc_lattice()], ids=["triangular", "fcc"])
@pytest.mark.parametrize("mu", [INF, 0.5])
def test_compressed_crystal_is_all_backbone(frame, mu):
    bb = backbone(frame, mu)
    assert bb.status == "solved" and bb.contact.all() and bb.particle.all()
    assert bb.z == pytest.approx(2 * frame.n_contacts / frame.n_particles)
    _certified(bb, frame, mu)


def test_pendant_chain_and_dangling_disc_are_out():
    """A straight chain wrapping the box (its uniform compression is the only
    self-stress) with a disc on top of one chain disc and a two-disc column on another:
    nothing can push back on a disc with one contact, so those contacts carry nothing."""
    chain = zigzag_chain(8, 0.0)
    x2, x5, y = chain.position[2, 0], chain.position[5, 0], chain.position[0, 1]
    extra = [[x2, y + 0.999], [x5, y + 0.999], [x5, y + 1.998]]
    frame = network_frame(np.vstack([chain.position, extra]), 0.5, chain.box_lengths)
    assert frame.n_contacts == 8 + 3
    for mu in (INF, 1.0):
        bb = backbone(frame, mu)
        in_chain = np.all(frame.contacts < 8, axis=1)
        np.testing.assert_array_equal(bb.contact, in_chain)
        np.testing.assert_array_equal(bb.particle, np.arange(11) < 8)
        _certified(bb, frame, mu)


@pytest.mark.parametrize("theta_deg", [20.0, 35.0])
def test_frictional_chain_is_in_above_tan_theta_and_out_below(theta_deg):
    frame = zigzag_chain(8, np.radians(theta_deg))
    need = np.tan(np.radians(theta_deg))
    above, below = backbone(frame, 1.1 * need), backbone(frame, 0.9 * need)
    assert above.status == "solved" and above.contact.all()
    _certified(above, frame, 1.1 * need)
    assert below.status == "unjammed" and not below.contact.any() and not below.particle.any()


@pytest.mark.parametrize("frame", [ring(3), ring(8), pair()], ids=["triangle", "ring8", "pair"])
def test_clusters_that_do_not_wrap_have_no_backbone(frame):
    """Virial theorem: sum_c f_n |b| = 0 for a balanced cluster that does not wrap, so
    no contact carries a repulsive force, at any mu."""
    for mu in (INF, 10.0):
        bb = backbone(frame, mu)
        assert bb.status == "unjammed" and not bb.contact.any()


def _max_normal_force(frame, mu, c, unsigned=(), solution=False):
    """max f_n,c over balanced admissible forces with every force component in [-1, 1]
    (HiGHS; 2D or mu = inf: the admissible set is linear): the largest ratio of f_n,c to
    the largest component that any solution reaches.  Contacts in ``unsigned`` have no
    sign or Coulomb condition (f_n < 0 allowed).  With ``solution``: (max, the optimal F)."""
    basis = contact_basis(frame)
    D, C = basis.dim, basis.n_contacts
    M = equilibrium_matrix(basis)
    M = M[np.diff(M.indptr) > 0]
    rows = Friction(D, mu).rows                          # a . f >= 0 per contact
    signed = np.setdiff1d(np.arange(C), np.asarray(unsigned, int))
    blocks = [sp.hstack([sp.diags(np.full(C, -a[k])) for k in range(D)]).tocsr()[signed] for a in rows]
    cost = np.zeros(D * C)
    cost[c] = -1.0
    bounds = [(-1.0, 1.0)] * (D * C)
    res = linprog(cost, A_ub=sp.vstack(blocks).tocsr(), b_ub=np.zeros(len(rows) * signed.size), A_eq=M,
                  b_eq=np.zeros(M.shape[0]), bounds=bounds, method="highs")
    assert res.status == 0, res.message
    return (-res.fun, res.x) if solution else -res.fun


def _diamond_and_chain(overlap=1e-3):
    """Two chains wrapping the box along x.  The first: a rhombus of two equilateral
    triangles (discs P, Q1, Q2, R; P-R along x) closed by a straight tail back to P's
    image.  Without friction its one self-stress compresses the chain and the rhombus's
    sides but pulls Q1 and Q2 together (their compressed sides push both away from the
    P-R line): the Q1-Q2 contact needs f_n < 0, so nothing of the first chain can carry
    force; friction on the sides holds Q1 and Q2 once mu >= tan 30 deg.  The second chain:
    straight, uniform compression (always in)."""
    d = 1.0 - overlap
    c, s = d * np.cos(np.radians(30)), d * np.sin(np.radians(30))
    rhombus = [[0.1, 3.0], [0.1 + c, 3.0 + s], [0.1 + c, 3.0 - s], [0.1 + 2 * c, 3.0]]
    tail = [[0.1 + 2 * c + k * d, 3.0] for k in (1, 2, 3)]
    length = 2 * c + 4 * d
    straight = [[0.3 + k * length / 6, 7.0] for k in range(6)]
    return network_frame(np.array(rhombus + tail + straight), 0.5, [length, 10.0])


def test_a_chain_whose_only_self_stress_pulls_one_contact_carries_nothing():
    frame = _diamond_and_chain()
    C = frame.n_contacts
    first = np.all(frame.contacts < 7, axis=1)
    assert C == 15 and first.sum() == 9
    q1q2 = int(np.flatnonzero((frame.contacts == [1, 2]).all(axis=1))[0])
    link = int(np.flatnonzero((frame.contacts == [0, 6]).all(axis=1))[0])   # the tail's closing link
    need = np.tan(np.radians(30))
    for mu in (0.1, 0.9 * need):
        # the claim: with the Q1-Q2 contact free of sign, the first chain can be loaded,
        # and only with f_n < 0 there
        value, F = _max_normal_force(frame, mu, link, unsigned=[q1q2], solution=True)
        assert value == pytest.approx(1.0) and F[q1q2] < -1e-3
        bb = backbone(frame, mu)
        assert bb.status == "solved"
        np.testing.assert_array_equal(bb.contact, ~first)        # the first chain out, all of it
        np.testing.assert_array_equal(bb.particle, np.arange(13) >= 7)
        _certified(bb, frame, mu)
    for mu in (1.1 * need, INF):
        bb = backbone(frame, mu)
        assert bb.status == "solved" and bb.contact.all()
        _certified(bb, frame, mu)


@pytest.mark.parametrize("ratio", [1e-2, 1e-3, 1e-4])
def test_a_contact_loadable_only_at_a_small_ratio_of_the_largest_force_is_in(ratio):
    """The toggle's U-P contact carries force only at ~`ratio` of the largest force (HiGHS
    says how much, independently); the backbone keeps it and every other contact, with a
    certificate that loads it."""
    theta = ratio / 3.5
    frame, up, kp = toggle_in_crystal(theta)
    mu = theta / 2
    reached = _max_normal_force(frame, mu, up)
    assert ratio / 3 < reached < 3 * ratio                # the construction does what it says
    bb = backbone(frame, mu)
    assert bb.status == "solved" and bb.contact.all(), bb.message
    _certified(bb, frame, mu)
    fn = bb.certificate[:frame.n_contacts]
    assert fn[up] / np.abs(bb.certificate).max() <= reached * (1 + 1e-6)   # no solution does better


@pytest.mark.parametrize("theta", [-1e-2, -1e-3, -1e-4])
def test_a_toggle_bent_the_wrong_way_carries_nothing(theta):
    """Bent away from U, nothing of P can carry force (HiGHS: zero on all three contacts,
    each maximised alone); the backbone is the crystal without them, and the bound on what
    the contacts left out could carry is within EXCLUDE."""
    from analysis.forces.backbone import EXCLUDE

    frame, up, kp = toggle_in_crystal(theta)
    mu = abs(theta) / 2
    for c in [up, *kp]:
        assert _max_normal_force(frame, mu, c) < 1e-9
    bb = backbone(frame, mu)
    assert bb.status == "solved", bb.message
    expected = np.ones(frame.n_contacts, bool)
    expected[[up, *kp]] = False
    np.testing.assert_array_equal(bb.contact, expected)
    assert bb.exclusion_bound <= EXCLUDE
    _certified(bb, frame, mu)


@pytest.mark.parametrize("dim, mu", [(2, INF), (2, 1.0), (3, INF)])
def test_backbone_is_the_set_of_contacts_that_can_carry_force_one_by_one(lammps_runs, dim, mu):
    """Each contact's normal force maximised alone by an independent LP solver: positive
    exactly on the backbone (a real AQS frame, the first where only part of the network
    carries force)."""
    folder = lammps_runs[(dim, 1)]
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim)
    checked = 0
    for frame in net.frames:
        bb = backbone(frame, mu)
        if bb.status != "solved" or bb.contact.all():
            continue
        # every contact left out (the claim a certificate cannot prove), and a sample of
        # those in (each also loaded by the certificate)
        out = np.flatnonzero(~bb.contact)
        sample = np.random.default_rng(0).choice(np.flatnonzero(bb.contact), 20, replace=False)
        for c in np.concatenate([out, sample]):
            assert (_max_normal_force(frame, mu, c) > 1e-7) == bb.contact[c], (frame.strain, c)
        # the exclusions checked here are those of the local relaxation (one full round)
        assert "particles' balance alone" in bb.message and bb.rounds == 1, bb.message
        checked += 1
        break
    assert checked == 1, "no partly loaded frame in this run"


def _local_bound(frame, mu, found):
    from analysis.forces.backbone import _local_bound as bound

    basis = contact_basis(frame)
    return bound(equilibrium_matrix(basis), basis, Friction(frame.dim, mu), found, 1e-10)


@pytest.mark.parametrize("dim, mu", [(2, INF), (2, 1.0), (3, INF)])
def test_the_local_relaxation_never_bounds_a_loadable_contact_below_its_load(lammps_runs, dim, mu):
    """The relaxation drops constraints, so its bound is at least what any admissible
    solution loads: with backbone contacts taken out of the found set, it is at least the
    largest ratio HiGHS reaches on each of them (and far above EXCLUDE)."""
    from analysis.forces.backbone import EXCLUDE

    folder = lammps_runs[(dim, 1)]
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim)
    frame = next(f for f in net.frames if backbone(f, mu).status == "solved")
    bb = backbone(frame, mu)
    rng = np.random.default_rng(1)
    for c in rng.choice(np.flatnonzero(bb.contact), 5, replace=False):
        found = bb.contact.copy()
        found[c] = False
        reached = _max_normal_force(frame, mu, c)
        assert _local_bound(frame, mu, found) >= reached * (1 - 1e-6) > EXCLUDE


def test_the_local_relaxation_cannot_exclude_what_is_out_for_a_distant_reason():
    """The first chain of the diamond is out because of one contact (Q1-Q2, which would
    need f_n < 0).  Taken alone, one of its tail's links looks loadable to the balance of
    its own two discs: the relaxation does not exclude it, so the backbone would solve a
    full round; with the whole first chain left out, the relaxation holds the rhombus
    and excludes all of it, as the full program does."""
    from analysis.forces.backbone import EXCLUDE

    frame = _diamond_and_chain()
    first = np.all(frame.contacts < 7, axis=1)
    mu = 0.1
    tail_link = int(np.flatnonzero((frame.contacts == [4, 5]).all(axis=1))[0])
    found = np.ones(frame.n_contacts, bool)
    found[tail_link] = False
    assert _local_bound(frame, mu, found) > EXCLUDE
    assert _local_bound(frame, mu, ~first) <= EXCLUDE


def test_relabelled_particles_and_reordered_contacts_give_the_same_backbone(lammps_runs):
    folder = lammps_runs[(2, 1)]
    net = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", 2)
    frame = next(f for f in net.frames if backbone(f, INF).status == "solved")
    bb = backbone(frame, INF)
    rng = np.random.default_rng(5)
    perm = rng.permutation(frame.n_particles)              # new index of each particle
    order = rng.permutation(frame.n_contacts)
    position = np.empty_like(frame.position)
    position[perm] = frame.position
    radius = np.empty_like(frame.radius)
    radius[perm] = frame.radius
    pairs = perm[frame.contacts[order]][:, ::-1]           # swapped pairs too: j, i
    other = network_frame(position, radius, frame.box_lengths, frame.box_tilt, contacts=pairs,
                          branch=-frame.branch[order])
    bb2 = backbone(other, INF)
    key = {tuple(sorted(p)): k for k, p in enumerate(other.contacts.tolist())}
    mapped = np.array([bb2.contact[key[tuple(sorted(p))]] for p in perm[frame.contacts].tolist()])
    np.testing.assert_array_equal(mapped, bb.contact)
    np.testing.assert_array_equal(bb2.particle[perm], bb.particle)


def test_command_line_writes_the_backbone_file_and_refuses_bad_input(tmp_path):
    from analysis.io.backbone_file import read_backbone
    from analysis.io.network import Network, write_network
    from tests.conftest import run_cli

    chain = zigzag_chain(8, 0.0)
    x2, y = chain.position[2, 0], chain.position[0, 1]
    frame = network_frame(np.vstack([chain.position, [[x2, y + 0.999]]]), 0.5, chain.box_lengths)
    write_network(tmp_path / "net.h5", Network(dim=2, frames=[frame]))
    r = run_cli("backbone", tmp_path / "net.h5", "-o", tmp_path / "bb.h5", "--mu", "inf")
    assert r.returncode == 0, r.stderr
    frames = read_backbone(tmp_path / "bb.h5").frames
    f = frames[0]
    np.testing.assert_array_equal(f.contact, backbone(frame).contact)
    assert f.attrs["status"] == "solved" and f.attrs["n_contacts"] == 8 and f.attrs["n_particles"] == 8
    # the chain wraps the box along x (flow), not along y
    assert f.attrs["percolates_x_wrapping"] and not f.attrs["percolates_y_wrapping"]
    bad = run_cli("backbone", tmp_path / "net.h5", "-o", tmp_path / "bad.h5", "--mu", "-1")
    assert bad.returncode == 2 and "--mu" in bad.stderr and not (tmp_path / "bad.h5").exists()


def _chain_3d(axis, n=6, box=8.0):
    """n spheres in a straight line along a box axis, wrapping it (d = box / n apart)."""
    d = box / n
    pos = np.full((n, 3), box / 2)
    pos[:, axis] = (np.arange(n) + 0.5) * d
    return network_frame(pos, 0.5 * d * 1.001, [box] * 3)


@pytest.mark.parametrize("axis, name", [(0, "x"), (1, "y"), (2, "z")])
def test_3d_percolation_of_a_wrapping_chain_is_along_its_axis_only(axis, name):
    from analysis.rigidity.percolation import flat_flags, set_percolation

    frame = _chain_3d(axis)
    bb = backbone(frame)
    assert bb.contact.all()
    flags = flat_flags(set_percolation(frame, bb.particle, bb.contact))
    for d in ("x", "y", "z", "dilative", "compressive"):
        assert flags[f"percolates_{d}_wrapping"] == (d == name), d
        assert flags[f"percolates_{d}"] == (d == name), d          # the 3 x 3 x 3 extended system
    assert flags["percolates_one"] and not flags["percolates_all"]


def test_3d_percolation_of_a_crystal_and_of_a_layer():
    from analysis.rigidity.percolation import flat_flags, set_percolation

    crystal = fcc_lattice()
    flags = flat_flags(set_percolation(crystal, np.ones(crystal.n_particles, bool), np.ones(crystal.n_contacts, bool)))
    assert all(flags[f"percolates_{d}_{w}"] for d in ("x", "y", "z", "dilative", "compressive", "all")
               for w in ("box", "wrapping"))
    # one FCC (100) layer normal to y, cut from the crystal: it wraps the shear plane x-z
    # (both diagonals too) and nothing along y (vorticity)
    layer = np.abs(crystal.position[:, 1] - crystal.position[0, 1]) < 1e-9
    inside = layer[crystal.contacts].all(axis=1)
    flags = flat_flags(set_percolation(crystal, layer, inside))
    for d, expected in (("x", True), ("z", True), ("dilative", True), ("compressive", True), ("y", False)):
        assert flags[f"percolates_{d}_wrapping"] == expected, d
    assert flags["percolates_one"] and not flags["percolates_all"]


def test_backbone_series_and_overlap_read_what_the_command_wrote(tmp_path):
    """The figure's observables from the files of the commands: the diamond network at
    mu = 0.3 (first chain out: 6 of 13 discs, 6 of 15 contacts in), its percolation along
    x only, the same jammed status as BCM, and the Jaccard index with the pebble game's
    over-constrained discs recomputed from both files."""
    from analysis.io.network import Network, write_network
    from analysis.io.rigidity_file import read_rigidity
    from analysis.observables.backbone_series import (
        agreement_with_forces,
        backbone_series,
        overconstrained_overlap,
    )
    from analysis.observables.force_series import force_series
    from tests.conftest import run_cli

    frame = _diamond_and_chain()
    write_network(tmp_path / "net.h5", Network(dim=2, frames=[frame]))
    for args in (("backbone", "-o", tmp_path / "bb.h5", "--mu", "0.3"),
                 ("forces", "-o", tmp_path / "f.h5", "--mu", "0.3"),
                 ("rigidity", "-o", tmp_path / "r.h5")):
        r = run_cli(args[0], tmp_path / "net.h5", *args[1:])
        assert r.returncode == 0, r.stderr
    s = backbone_series(tmp_path / "bb.h5")
    assert s["particle_fraction"][0] == pytest.approx(6 / 13) and s["contact_fraction"][0] == pytest.approx(6 / 15)
    assert s["z_backbone"][0] == pytest.approx(2.0) and s["solved"][0] == 1.0
    assert s["percolates_one"][0] == 1.0 and s["percolates_all"][0] == 0.0    # along x, not y
    assert agreement_with_forces(s, force_series(tmp_path / "f.h5")) == (1, 1)
    rig = read_rigidity(tmp_path / "r.h5").frames
    over = rig[0].overconstrained
    inside = np.arange(13) >= 7
    expected = (over & inside).sum() / (over | inside).sum()
    assert overconstrained_overlap(tmp_path / "bb.h5", tmp_path / "r.h5")["jaccard"][0] == pytest.approx(expected)
