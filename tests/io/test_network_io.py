import h5py
import numpy as np
import pytest

from analysis.io.network import Network, NetworkFormatError, read_network, write_network
from tests.conftest import run_cli, two_disc_frame


def test_round_trip(tmp_path, small_network):
    path = tmp_path / "net.h5"
    write_network(path, small_network)
    net = read_network(path)
    f, g = net.frames[0], small_network.frames[0]
    for name in ("radius", "contacts", "branch", "box_lengths"):
        np.testing.assert_array_equal(getattr(f, name), getattr(g, name))
    # positions come back in the sheared cell {H s: 0 <= s < 1}: the same particles,
    # moved by lattice vectors (disc 0 at (1, 9.8) lies left of the cell when xy = 3)
    s = np.linalg.solve(f.box, (f.position - g.position).T).T
    np.testing.assert_allclose(s, np.round(s), atol=1e-12)
    cell = np.linalg.solve(f.box, f.position.T).T
    assert np.all((cell >= 0) & (cell < 1)) and np.array_equal(np.round(s), [[1, 0], [0, 0]])
    assert net.dim == 2 and f.box_tilt == g.box_tilt and net.attrs["phi"] == 0.5
    assert f.contacts.dtype == np.int64 and f.position.dtype == np.float64


def _good_file(tmp_path, small_network):
    path = tmp_path / "net.h5"
    write_network(path, small_network)
    return path


def _edit(path, fn):
    with h5py.File(path, "r+") as h5:
        fn(h5)


def _replace(name, value):
    def fn(h5):
        del h5[f"frames/0/{name}"]
        h5[f"frames/0/{name}"] = value
    return fn


def _set_attr(where, key, value):
    def fn(h5):
        h5[where].attrs[key] = value
    return fn


BAD = {
    "missing frames group": (lambda h5: h5.__delitem__("frames"), "missing group '/frames'"),
    "wrong format": (_set_attr("/", "format", "other"), "'format'"),
    "bad dim": (_set_attr("/", "dim", 4), "'dim' = 4"),
    "missing dataset": (lambda h5: h5.__delitem__("frames/0/branch"), "missing dataset 'branch'"),
    "missing attribute": (lambda h5: h5["frames/0"].attrs.__delitem__("box_tilt"),
                          "missing attribute 'box_tilt'"),
    "wrong position shape": (_replace("position", np.zeros((2, 3))), "'position' has shape (2, 3)"),
    "wrong contacts dtype": (_replace("contacts", np.array([[0.0, 1.0]])),
                             "'contacts' has dtype float64, expected int64"),
    "NaN position": (_replace("position", np.array([[1.0, np.nan], [2.0, 3.0]])),
                     "'position' has a non-finite value"),
    "inf branch": (_replace("branch", np.array([[np.inf, 0.5]])), "'branch' has a non-finite value"),
    "self contact": (_replace("contacts", np.array([[1, 1]])), "to itself (i == j)"),
    "index out of range": (_replace("contacts", np.array([[0, 5]])), "index out of range [0, 2)"),
    "i > j": (_replace("contacts", np.array([[1, 0]])), "expected i < j"),
    "duplicate pair": (lambda h5: (_replace("contacts", np.array([[0, 1], [0, 1]]))(h5),
                                   _replace("branch", np.array([[0.2, 0.5], [0.2, 0.5]]))(h5)),
                       "listed more than once"),
    "branch not a periodic image": (_replace("branch", np.array([[0.2, 0.6]])),
                                    "not x_j - x_i through any periodic"),
    "branch ignores the shear": (_replace("branch", np.array([[-2.8, 0.5]])),
                                 "not x_j - x_i through any periodic"),
    "control: a valid edit": (_set_attr("frames/0", "box_tilt", 3.0), None),
    "negative radius": (_replace("radius", np.array([0.3, -0.3])), "'radius' must be > 0"),
    "frame numbering": (lambda h5: h5.move("frames/0", "frames/7"), "named 0, 1"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_file_rejected_with_named_field(tmp_path, small_network, case):
    path = _good_file(tmp_path, small_network)
    edit, message = BAD[case]
    _edit(path, edit)
    if message is None:
        read_network(path)
        return
    with pytest.raises(NetworkFormatError) as err:
        read_network(path)
    assert message in str(err.value) and str(path) in str(err.value)
    r = run_cli("info", path)
    assert r.returncode == 2
    assert r.stderr.count("\n") == 1 and message in r.stderr


def test_far_apart_pair_is_not_a_contact(tmp_path):
    f = two_disc_frame()
    f.radius = np.array([0.1, 0.1])                   # |branch| = 0.54 > 0.2
    with pytest.raises(NetworkFormatError, match="not in contact"):
        write_network(tmp_path / "x.h5", Network(dim=2, frames=[f]))
    assert not list(tmp_path.iterdir())               # nothing written, not even a temp file


def test_frames_must_be_in_strain_order(tmp_path):
    a, b = two_disc_frame(), two_disc_frame()
    b.strain = a.strain - 0.1
    with pytest.raises(NetworkFormatError, match="strain order"):
        write_network(tmp_path / "x.h5", Network(dim=2, frames=[a, b]))


def test_not_hdf5(tmp_path):
    p = tmp_path / "junk.h5"
    p.write_text("not hdf5")
    r = run_cli("info", p)
    assert r.returncode == 2 and "cannot open as HDF5" in r.stderr


def test_import_of_bad_dump_leaves_no_output(tmp_path):
    atoms = tmp_path / "atoms.dump"
    atoms.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n"
                     "0 10\n0 10\n-0.5 0.5\nITEM: ATOMS id type radius x y z\n1 1 0.5 1 1 0\n")
    contacts = tmp_path / "contacts.dump"
    contacts.write_text("")
    (tmp_path / "steps.txt").write_text(
        "# k timestep strain tilt energy pxx pyy pzz pxy pxz pyz fnorm iterations fire_retry\n"
        + "0 " * 14 + "\n")
    out = tmp_path / "net.h5"
    r = run_cli("import-lammps", atoms, contacts, "-o", out, "--dim", 2)
    assert r.returncode == 2 and "truncated" in r.stderr and str(atoms) in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["atoms.dump", "contacts.dump", "steps.txt"]


def test_info_describes_every_file_kind_the_package_writes(tmp_path):
    """info validates and summarises a network, the force, rigidity and backbone files made
    from it and a series table; an HDF5 file of another kind is refused."""
    from tests.networks import triangular_lattice
    net = tmp_path / "lattice.h5"
    write_network(net, Network(dim=2, frames=[triangular_lattice()]))
    made = {"forces": tmp_path / "f.h5", "rigidity": tmp_path / "r.h5", "backbone": tmp_path / "b.h5",
            "series": tmp_path / "s.csv"}
    for command, out in made.items():
        assert run_cli(command, net, "-o", out).returncode == 0
    expected = {net: "shearjam-network", made["forces"]: "shearjam-forces", made["rigidity"]: "shearjam-rigidity",
                made["backbone"]: "shearjam-backbone", made["series"]: "a table of 1 row,"}
    for path, name in expected.items():
        r = run_cli("info", path)
        assert r.returncode == 0 and name in r.stdout, r.stderr
    # the triangular lattice is jammed at mu = inf: the force file's frame is solved
    assert "solved" in run_cli("info", made["forces"]).stdout
    with h5py.File(tmp_path / "other.h5", "w") as h5:
        h5.attrs["format"] = "someone-else"
    r = run_cli("info", tmp_path / "other.h5")
    assert r.returncode == 2 and "someone-else" in r.stderr


def _frames_of(text):
    """The dump's frames as text blocks (each from its 'ITEM: TIMESTEP' line)."""
    parts = text.split("ITEM: TIMESTEP\n")
    return ["ITEM: TIMESTEP\n" + p for p in parts[1:]]


def test_the_streamed_import_is_the_in_memory_one_and_a_bad_late_frame_leaves_nothing(lammps_runs, tmp_path):
    """import-lammps streams the dumps into the file (the memory of a few frames): its file
    holds exactly the frames of import_lammps; a dump that goes bad after its first frames
    (a truncated last frame, frames out of timestep order) stops it with the file and the
    place named, and nothing is left at -o, not even a temporary file."""
    from analysis.io.lammps_dump import DumpFormatError, import_lammps, iter_dump, read_dump
    run = lammps_runs[(2, 1)]
    out = tmp_path / "out"
    out.mkdir()
    r = run_cli("import-lammps", run / "atoms.dump", run / "contacts.dump", "-o", out / "net.h5")
    assert r.returncode == 0, r.stderr
    streamed = read_network(out / "net.h5")
    whole = import_lammps(run / "atoms.dump", run / "contacts.dump", run / "steps.txt", 2)
    assert len(streamed.frames) == len(whole.frames) > 5 and streamed.attrs["N"] == whole.attrs["N"]
    for f, g in zip(streamed.frames, whole.frames):
        assert f.strain == g.strain and np.array_equal(f.contacts, g.contacts)
        np.testing.assert_array_equal(f.branch, g.branch)
    (out / "net.h5").unlink()

    frames = _frames_of((run / "contacts.dump").read_text())
    broken = tmp_path / "contacts.dump"
    broken.write_text("".join(frames[:-1]) + frames[-1][: len(frames[-1]) // 2].rsplit("\n", 1)[0] + "\n")
    # read as a stream, the first frame comes out before the damage is reached
    np.testing.assert_array_equal(next(iter_dump(broken))["data"], read_dump(run / "contacts.dump")[0]["data"])
    with pytest.raises(DumpFormatError, match="truncated"):
        read_dump(broken)
    r = run_cli("import-lammps", run / "atoms.dump", broken, "--steps", run / "steps.txt", "-o", out / "net.h5")
    assert r.returncode == 2 and str(broken) in r.stderr and "truncated" in r.stderr, r.stderr
    assert r.stderr.count("\n") == 1 and not list(out.iterdir())

    atoms = _frames_of((run / "atoms.dump").read_text())
    swapped = tmp_path / "atoms.dump"
    swapped.write_text("".join(atoms[:3] + [atoms[4], atoms[3]] + atoms[5:]))
    r = run_cli("import-lammps", swapped, run / "contacts.dump", "--steps", run / "steps.txt", "-o", out / "net.h5")
    assert r.returncode == 2 and str(swapped) in r.stderr and "timestep order" in r.stderr, r.stderr
    assert not list(out.iterdir())
