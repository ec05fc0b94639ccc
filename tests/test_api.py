"""The Python API for networks made elsewhere (analysis.io.arrays) and the example script
of docs/examples, which builds a network by hand and runs both analyses."""

import subprocess
import sys

import numpy as np
import pytest

from analysis.forces.equilibrium import contact_basis, from_lab, max_residual
from analysis.io import (
    NetworkFormatError,
    make_network,
    network_frame,
    read_forces,
    read_network,
    read_rigidity,
)
from tests.conftest import ROOT, run_cli, two_disc_frame


def test_branch_from_the_minimum_image_through_the_sheared_boundary():
    ref = two_disc_frame()                # its branch crosses the tilted y boundary
    frame = network_frame(ref.position, ref.radius, ref.box_lengths, ref.box_tilt, contacts=[[0, 1]])
    np.testing.assert_allclose(frame.branch, ref.branch, atol=1e-12)


def test_a_pair_given_as_j_i_is_stored_as_i_j_with_its_force_on_i():
    ref = two_disc_frame()
    fn, ft = np.array([0.7]), np.array([[0.5, -0.2]]) * 0.3
    ft -= (ft @ ref.branch[0]) / (ref.branch[0] @ ref.branch[0]) * ref.branch        # perpendicular
    given = network_frame(ref.position, ref.radius, ref.box_lengths, ref.box_tilt, contacts=[[0, 1]],
                          force_normal=fn, force_tangential=ft)
    swapped = network_frame(ref.position, ref.radius, ref.box_lengths, ref.box_tilt, contacts=[[1, 0]],
                            force_normal=fn, force_tangential=-ft)   # -ft: the force on 1 from 0
    assert swapped.contacts.tolist() == [[0, 1]]
    np.testing.assert_allclose(swapped.branch, given.branch, atol=1e-12)
    np.testing.assert_allclose(swapped.force_tangential, given.force_tangential)


def test_contacts_not_given_are_the_gap_rule_and_the_network_records_it(tmp_path):
    x = np.array([[1.0, 1.0], [2.0 + 5e-6, 1.0], [5.0, 5.0]])
    touching = network_frame(x, 0.5, [10.0, 10.0])
    assert touching.n_contacts == 0                        # 5e-6 apart, gap rule h_c = 0
    near = network_frame(x, 0.5, [10.0, 10.0], gap=1e-5)
    assert near.contacts.tolist() == [[0, 1]]
    from analysis.io import write_network
    write_network(tmp_path / "n.h5", make_network([near], gap=1e-5, seed=3))
    net = read_network(tmp_path / "n.h5")
    assert net.attrs["contact_rule"] == "gap" and net.attrs["contact_gap"] == 1e-5 and net.attrs["seed"] == 3
    with pytest.raises(NetworkFormatError, match="not in contact"):
        make_network([near])                               # recorded without its gap: refused


@pytest.mark.parametrize("contacts, message", [
    ([[0, 0]], "to itself"),
    ([[0, 7]], r"index out of range \[0, 2\)"),
    ([[0.0, 1.0]], "integer particle indices"),
    ([[0, 1], [1, 0]], "more than once"),
])
def test_bad_arrays_are_refused_with_the_field_named(contacts, message):
    ref = two_disc_frame()
    with pytest.raises(NetworkFormatError, match=message):
        network_frame(ref.position, ref.radius, ref.box_lengths, ref.box_tilt, contacts=contacts)


def test_example_script_runs_and_its_results_hold(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "docs/examples/network_from_arrays.py"), str(tmp_path)],
                       capture_output=True, text=True, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    frame = read_network(tmp_path / "network.h5").frames[0]
    assert frame.n_contacts == 3 * frame.n_particles           # triangular lattice: Z = 6
    result = read_forces(tmp_path / "forces.h5")
    attrs, frames = result.attrs, result.frames
    f = frames[0]
    assert f.attrs["status"] == "solved" and len(f.normal) == 4
    basis = contact_basis(frame)
    for fn, ft in zip(f.normal, f.tangential):           # balance recomputed here
        F = from_lab(fn, ft, basis)
        assert max_residual(F, basis) < 1e-10 * fn.mean()
        assert fn.min() >= 0
        assert np.all(np.linalg.norm(ft, axis=1) <= attrs["mu"] * fn * (1 + 1e-8) + 1e-12)
    rig = read_rigidity(tmp_path / "rigidity.h5").frames[0]
    n = frame.n_particles
    assert rig.attrs["n_clusters"] == 1 and rig.attrs["largest_cluster"] == n
    assert rig.attrs["n_independent"] == 3 * n - 3               # rigid: 3 trivial motions left
    # the command line on the example's files gives the same rigidity
    cli = run_cli("rigidity", tmp_path / "network.h5", "--forces", tmp_path / "forces.h5",
                  "--mu", attrs["mu"], "-o", tmp_path / "cli.h5")
    assert cli.returncode == 0, cli.stderr
    again = read_rigidity(tmp_path / "cli.h5").frames[0]
    for key in ("site_cluster", "contact_cluster", "overconstrained", "sliding"):
        np.testing.assert_array_equal(getattr(again, key), getattr(rig, key))
