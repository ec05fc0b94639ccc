"""The (3,3) pebble game, rigid clusters, over-constrained sites and percolation."""

import itertools

import numpy as np
import pytest

from analysis.io.network import Network, write_network
from analysis.io.rigidity_file import read_rigidity
from analysis.io.table import read_table
from analysis.rigidity.clusters import rigidity
from analysis.rigidity.pebble_game import pebble_game
from tests.conftest import run_cli
from tests.networks import diluted_triangular, network_frame


def bonds_of(contacts):
    return np.repeat(np.asarray(contacts, np.int64).reshape(-1, 2), 2, axis=0)


def brute_rank(n, bonds):
    """Rank of the (3,3)-sparsity matroid: greedy with an all-subsets sparsity test."""
    chosen = []
    subsets = [s for r in range(2, n + 1) for s in itertools.combinations(range(n), r)]
    for b in bonds:
        trial = chosen + [tuple(b)]
        if all(sum(1 for u, v in trial if u in s and v in s) <= 3 * len(s) - 3 for s in map(set, subsets)):
            chosen = trial
    return len(chosen)


SMALL = {  # name: (n, contacts, independent, redundant, free pebbles, clusters, overconstrained)
    "pair": (2, [[0, 1]], 2, 0, 4, [], []),
    "triangle": (3, [[0, 1], [1, 2], [0, 2]], 6, 0, 3, [[0, 1, 2]], []),
    "rhombus": (4, [[0, 1], [1, 2], [0, 2], [1, 3], [2, 3]], 9, 1, 3, [[0, 1, 2, 3]], [0, 1, 2, 3]),
    "bowtie": (5, [[0, 1], [1, 2], [0, 2], [2, 3], [3, 4], [2, 4]], 12, 0, 3, [[0, 1, 2, 3, 4]], []),
    "open chain": (4, [[0, 1], [1, 2], [2, 3]], 6, 0, 6, [], []),
}


@pytest.mark.parametrize("name", SMALL)
def test_counting_on_small_graphs(name):
    n, contacts, ind, red, free, clusters, over = SMALL[name]
    independent, overconstrained, site_cluster, n_clusters, pebbles = pebble_game(n, bonds_of(contacts))
    assert (independent.sum(), (~independent).sum(), pebbles) == (ind, red, free)
    assert pebbles == 3 * n - independent.sum()
    assert n_clusters == len(clusters)
    for members in clusters:
        assert len(set(site_cluster[members])) == 1 and site_cluster[members[0]] >= 0
    assert sorted(np.flatnonzero(overconstrained)) == over
    if name == "pair":
        assert np.all(site_cluster == -1)                  # two discs: floppy


def _closure_partition(n, bonds):
    """Sites u ~ w when one more bond u-w would be redundant (brute-force rank)."""
    rank = brute_rank(n, bonds)
    same = np.eye(n, dtype=bool)
    for u, w in itertools.combinations(range(n), 2):
        same[u, w] = same[w, u] = brute_rank(n, np.vstack([bonds, [[u, w]]])) == rank
    return rank, same


@pytest.mark.parametrize("seed", range(12))
def test_rank_and_clusters_agree_with_brute_force(seed):
    rng = np.random.default_rng(seed)
    n = 6
    pairs = np.array(list(itertools.combinations(range(n), 2)))
    contacts = pairs[rng.random(len(pairs)) < 0.55]
    bonds = bonds_of(contacts)
    independent, _, site_cluster, n_clusters, pebbles = pebble_game(n, bonds)
    rank, same = _closure_partition(n, bonds)
    assert independent.sum() == rank
    # rigid clusters (>= 3 discs) are the closure classes of size >= 3
    for u, w in itertools.combinations(range(n), 2):
        in_cluster = site_cluster[u] >= 0 and site_cluster[u] == site_cluster[w]
        big = same[u].sum() >= 3
        assert in_cluster == (same[u, w] and big), (u, w)
    # relabelling sites and reordering bonds changes nothing
    perm = rng.permutation(n)
    order = rng.permutation(len(bonds))
    ind2, _, sc2, nc2, _ = pebble_game(n, perm[bonds][order])
    assert ind2.sum() == rank and nc2 == n_clusters
    for u, w in itertools.combinations(range(n), 2):
        assert (site_cluster[u] >= 0 and site_cluster[u] == site_cluster[w]) == \
               (sc2[perm[u]] >= 0 and sc2[perm[u]] == sc2[perm[w]])


@pytest.mark.parametrize("keep", [0.4, 0.5, 0.6, 0.8])
def test_invariants_on_diluted_lattices(keep):
    frame = diluted_triangular(40, 40, keep, seed=3)
    r = rigidity(frame)
    assert r.free_pebbles == 3 * frame.n_particles - r.n_independent
    assert r.n_independent + r.n_redundant == r.n_bonds == 2 * frame.n_contacts
    bond_cluster = r.contact_cluster[r.bond_contact]
    per = np.bincount(bond_cluster[r.independent & (bond_cluster >= 0)], minlength=r.n_clusters)
    np.testing.assert_array_equal(per, 3 * r.cluster_sizes - 3)   # 3n - 3 in every cluster
    assert np.all(r.cluster_sizes >= 3)
    # redundant bonds lie inside rigid clusters, on over-constrained sites
    red = ~r.independent
    assert np.all(bond_cluster[red] >= 0)
    assert np.all(r.overconstrained[frame.contacts[r.bond_contact[red]]])


def test_full_triangular_packing_is_rigid_and_percolates_everywhere():
    frame = diluted_triangular(12, 12, 1.0)
    r = rigidity(frame)
    assert r.n_clusters == 1 and r.cluster_sizes[0] == frame.n_particles
    assert r.overconstrained.all()
    for what in ("rigid", "stressed"):
        for d in ("x", "y", "dilative", "compressive", "one", "all"):
            assert r.percolation[what]["extended"][d] and r.percolation[what]["wrapping"][d]
        assert r.percolation[what]["box"]["x"] and r.percolation[what]["box"]["y"]


def test_dilution_shows_a_transition():
    answers = [rigidity(diluted_triangular(60, 60, keep, seed=1)).percolation["rigid"]["extended"]["all"]
               for keep in (0.35, 0.42, 0.58, 0.7)]
    assert answers == [False, False, True, True]


def _strip(tilt):
    """Two rows of a triangular lattice along x in a tall sheared box: wraps x, not y."""
    xs = np.arange(10.0)
    pos = np.vstack([np.column_stack([xs, np.full(10, 5.0)]),
                     np.column_stack([xs + 0.5, np.full(10, 5.0 + np.sqrt(3) / 2)])])
    return network_frame(pos, 0.505, [10.0, 20.0], box_tilt=tilt)


@pytest.mark.parametrize("tilt", [0.0, 3.0])
def test_strip_wraps_x_not_y_by_every_definition(tilt):
    r = rigidity(_strip(tilt))
    assert r.n_clusters == 1 and r.cluster_wraps[0]
    for definition in ("box", "extended", "wrapping"):
        flags = r.percolation["rigid"][definition]
        assert flags["x"] and not flags["y"], (definition, flags)
        assert flags["one"] and not flags["all"]


def test_ring_wrapping_x_is_floppy_once_corrected():
    """Three discs in a ring through the x boundary: 6 bonds = 3n - 3, so the count calls
    them rigid; a cluster that wraps cannot rotate and needs 3n - 2: floppy."""
    frame = network_frame([[0.5, 5.0], [1.49, 5.0], [2.48, 5.0]], 0.5, [2.97, 10.0])
    assert frame.n_contacts == 3
    r = rigidity(frame)
    assert r.n_clusters == 1 and r.cluster_wraps[0] and r.n_redundant == 0
    assert r.percolation["rigid"]["wrapping"]["x"]
    assert not r.percolation_periodic["rigid"]["wrapping"]["x"]
    # with a redundant bond to spare, the correction turns it independent instead
    s = rigidity(_strip(0.0))
    assert s.n_redundant > 0 and s.n_redundant_periodic == s.n_redundant - 1


@pytest.mark.slow
def test_a_million_discs_without_recursion_or_overflow():
    frame = diluted_triangular(1000, 1000, 0.5, seed=2)
    r = rigidity(frame)
    assert r.free_pebbles == 3 * frame.n_particles - r.n_independent
    assert r.n_clusters > 0 and r.cluster_sizes.max() > 1000


def test_cli_writes_flags_and_rejects_3d(tmp_path):
    net = tmp_path / "net.h5"
    write_network(net, Network(dim=2, frames=[diluted_triangular(20, 20, 0.6, seed=1)]))
    out = tmp_path / "rigid.h5"
    r = run_cli("rigidity", net, "-o", out)
    assert r.returncode == 0, r.stderr
    frames = read_rigidity(out).frames
    a = frames[0].attrs
    assert a["n_independent"] + a["n_redundant"] == a["n_bonds"]
    assert "percolates_rigid_all" in a and "percolates_stressed_x_wrapping_periodic" in a
    assert frames[0].contact_cluster.shape == (a["n_contacts"],)
    from tests.networks import fcc_lattice
    net3 = tmp_path / "net3.h5"
    write_network(net3, Network(dim=3, frames=[fcc_lattice(2)]))
    r = run_cli("rigidity", net3, "-o", tmp_path / "x.h5")
    assert r.returncode == 2 and "2D" in r.stderr and not (tmp_path / "x.h5").exists()


def test_percolation_probability_across_configurations(tmp_path):
    """Frames of growing Z (dilution 0.40 -> 0.70) for 3 'seeds': P(rigid, all) rises
    from 0 to 1 and crosses 1/2 between the Z of the frames that bracket it."""
    import csv
    import dataclasses
    import json
    keeps = np.linspace(0.40, 0.70, 7)
    rig, ser = [], []
    for seed in range(3):
        frames = [dataclasses.replace(diluted_triangular(30, 30, k, seed=10 * seed + i), strain=0.1 * i)
                  for i, k in enumerate(keeps)]
        net = tmp_path / f"net{seed}.h5"
        write_network(net, Network(dim=2, frames=frames))
        assert run_cli("rigidity", net, "-o", tmp_path / f"rig{seed}.h5").returncode == 0
        assert run_cli("series", net, "-o", tmp_path / f"ser{seed}.csv").returncode == 0
        rig.append(tmp_path / f"rig{seed}.h5")
        ser.append(tmp_path / f"ser{seed}.csv")
    out = tmp_path / "perc"
    r = run_cli("percolation", *rig, "--series", *ser, "-o", out)
    assert r.returncode == 0, r.stderr
    with open(out / "percolation_strain.csv") as fh:
        rows = list(csv.DictReader(fh))
    p = [float(row["percolates_rigid_all"]) for row in rows]
    assert p[0] == 0.0 and p[-1] == 1.0
    zc = json.loads((out / "thresholds.json").read_text())["percolates_rigid_all"]["z"]
    z = [float(row["z"]) for row in rows]
    assert min(z) < zc < max(z)
    with open(out / "cluster_sizes.csv") as fh:
        assert sum(float(row["n_s_rigid"]) for row in csv.DictReader(fh)) > 0
    changes = json.loads((out / "periodic_correction.json").read_text())
    assert 0.0 <= changes["percolates_rigid_all"] <= 1.0
    # each configuration's own Z_c: the Z_all of its first frame whose rigid + stress
    # cluster spans one direction, recomputed here from its rigidity file
    critical = json.loads((out / "critical_z.json").read_text())
    for got, rpath, spath in zip(critical["per_configuration"], rig, ser):
        frames = read_rigidity(rpath).frames
        first = next((f for f in frames if f.attrs["percolates_stressed_one"]), None)
        with open(spath) as fh:
            z_all = [float(row["z_all"]) for row in csv.DictReader(fh)]
        assert (got is None) == (first is None)
        if first is not None:
            assert got == pytest.approx(z_all[first.network_frame], abs=1e-9)
    with open(out / "cluster_sizes_dz.csv") as fh:
        dz_rows = list(csv.DictReader(fh))
    assert [f"n_s_dz{d:g}" for d in critical["dz"]] == list(dz_rows[0])[2:]
    if critical["n_found"]:      # at Z_c itself an over-constrained group exists
        assert sum(float(row["n_s_dz0"]) for row in dz_rows) > 0
    # P against Z in every convention: each pools the same frames into its own bins, so
    # frames x P summed over the bins is the number of percolating frames in each
    conv = read_table(out / "percolation_z_conventions.csv")
    percolating = sum(bool(f.attrs["percolates_rigid_all"]) for rp in rig for f in read_rigidity(rp).frames)
    for c in ("z", "z_single_pass", "z_core2", "z_all"):
        ok = np.isfinite(conv[c])
        assert conv[f"{c}_frames"][ok].sum() == 3 * len(keeps)
        assert np.nansum(conv[f"{c}_frames"][ok] * conv[f"{c}_p_rigid_all"][ok]) == pytest.approx(percolating)
    with open(out / "percolation_z.csv") as fh:                # z_all: the same bins as P(Z)
        pz = list(csv.DictReader(fh))
    assert [float(row["z"]) for row in pz] == pytest.approx(list(conv["z_all"][np.isfinite(conv["z_all"])]))
    r = run_cli("percolation", *rig, "--series", ser[0], "-o", out)
    assert r.returncode == 2 and "--series" in r.stderr
