"""Trust at the edges: special files at -o and as inputs, write failures (a file size
limit, as a full disk behaves), the imports the README lists on files their own
ecosystems wrote, and the requests that must be refused.

Each refusal: exit 2, one line naming the input or the option, nothing changed, nothing
left behind (no temporary, no directory).
"""

import os
import socket
import stat
import subprocess
import sys

import h5py
import numpy as np
import pytest

from analysis.io.arrays import make_network, network_frame
from analysis.io.atomic import atomic_path
from analysis.io.foreign import read_configurations
from analysis.io.neighbours import gap_contacts
from analysis.io.network import read_network, write_network
from analysis.io.paths import PathError, input_file, output_file
from tests.conftest import run_main as run       # in process: where nothing can block or limit it
from tests.networks import triangular_lattice

PY = [sys.executable, "-m", "analysis"]


def cli(*argv, timeout=60, limit_kib=None, cwd=None):
    """``python -m analysis ARGV`` in a new process (a FIFO may block, a size limit is per
    process): (exit code, stderr lines)."""
    pre = None
    if limit_kib is not None:
        import resource

        def pre():
            resource.setrlimit(resource.RLIMIT_FSIZE, (limit_kib * 1024, limit_kib * 1024))
    r = subprocess.run(PY + [str(a) for a in argv], capture_output=True, text=True, timeout=timeout,
                       preexec_fn=pre, cwd=cwd)
    return r.returncode, r.stderr.splitlines()


def _tree(folder):
    """Every path under ``folder`` (hidden ones too) with its kind and, for files, bytes."""
    out = {}
    for root, dirs, files in os.walk(folder):
        for name in dirs + files:
            p = os.path.join(root, name)
            st_ = os.lstat(p)
            out[os.path.relpath(p, folder)] = (stat.S_IFMT(st_.st_mode),
                                               open(p, "rb").read() if stat.S_ISREG(st_.st_mode) else None)
    return out


def refused(code, lines, before, folder, *named):
    assert code == 2, lines
    assert len(lines) == 1 and lines[0].startswith("error: "), lines
    assert "unexpected" not in lines[0] and "Traceback" not in lines[0], lines[0]
    for text in named:
        assert text in lines[0], (text, lines[0])
    assert _tree(folder) == before


def _network(n_frames=3):
    lat = triangular_lattice(6, 6)
    frames = [network_frame(lat.position, lat.radius, lat.box_lengths, 0.0, contacts=lat.contacts,
                            branch=lat.branch, strain=0.01 * k, force_normal=np.ones(lat.n_contacts),
                            force_tangential=np.zeros((lat.n_contacts, 2))) for k in range(n_frames)]
    return make_network(frames)


@pytest.fixture(scope="module")
def net(tmp_path_factory):
    path = tmp_path_factory.mktemp("edges") / "net.h5"
    write_network(path, _network(12))
    return path


# ----------------------------------------------------------------------------- special files

def _special(tmp_path, kind):
    p = tmp_path / kind
    if kind == "fifo":
        os.mkfifo(p)
    elif kind == "socket":
        s = socket.socket(socket.AF_UNIX)
        s.bind(str(p))
        s.close()
    elif kind == "device":
        if os.geteuid() != 0:
            pytest.skip("mknod of a device node needs root")
        os.mknod(p, 0o600 | stat.S_IFCHR, os.makedev(1, 3))      # a copy of /dev/null
    elif kind == "directory":
        p.mkdir()
    elif kind == "symlink loop":
        os.symlink(tmp_path / "loop b", p)
        os.symlink(p, tmp_path / "loop b")
    return p


SPECIAL = ["fifo", "socket", "device", "directory", "symlink loop"]


@pytest.mark.parametrize("kind", SPECIAL)
@pytest.mark.parametrize("command", ["series", "forces", "rigidity", "import"])
def test_an_output_that_is_a_special_file_is_refused_and_kept(tmp_path, net, kind, command):
    out = _special(tmp_path, kind)
    before = _tree(tmp_path)
    argv = {"series": ["series", net], "forces": ["forces", net, "--frames", "last"],
            "rigidity": ["rigidity", net, "--frames", "last"],
            "import": ["import", net, "--format", "H5MD"]}[command]
    code, lines = run(*argv, "-o", out)
    refused(code, lines, before, tmp_path, str(out))


@pytest.mark.parametrize("kind", ["fifo", "socket", "device", "symlink loop"])
@pytest.mark.parametrize("command", ["info", "forces", "import", "import-lammps", "series"])
def test_an_input_that_is_not_a_regular_file_is_refused_without_a_hang(tmp_path, kind, command):
    src = _special(tmp_path, kind)
    before = _tree(tmp_path)
    argv = {"info": ["info", src], "forces": ["forces", src, "-o", tmp_path / "o.h5"],
            "import": ["import", src, "--format", "XYZ", "-o", tmp_path / "o.h5"],
            "import-lammps": ["import-lammps", src, src, "--steps", src, "-o", tmp_path / "o.h5"],
            "series": ["series", src, "-o", tmp_path / "o.csv"]}[command]
    # a FIFO opened for reading would block: that case in its own process, with a timeout
    code, lines = cli(*argv, timeout=20) if kind == "fifo" else run(*argv)
    refused(code, lines, before, tmp_path, str(src))


def test_a_symlink_at_the_output_is_followed_its_target_replaced(tmp_path, net):
    target = tmp_path / "real.csv"
    target.write_text("old")
    link = tmp_path / "link.csv"
    link.symlink_to(target)
    code, lines = cli("series", net, "-o", link)
    assert code == 0, lines
    assert link.is_symlink() and os.readlink(link) == str(target)
    assert target.read_text().startswith("strain,")
    dangling = tmp_path / "dangling.csv"
    dangling.symlink_to(tmp_path / "new" / "made.csv")
    assert cli("series", net, "-o", dangling)[0] == 0
    assert (tmp_path / "new" / "made.csv").read_text().startswith("strain,")
    assert sorted(p.name for p in tmp_path.rglob("*") if p.name.endswith(".part")) == []


def test_the_path_checks_name_the_kind(tmp_path):
    os.mkfifo(tmp_path / "f")
    with pytest.raises(PathError, match="FIFO"):
        input_file(tmp_path / "f")
    with pytest.raises(PathError, match="FIFO"):
        output_file(tmp_path / "f")
    with pytest.raises(PathError, match="no such file"):
        input_file(tmp_path / "missing")
    (tmp_path / "plain").write_text("x")
    with pytest.raises(PathError, match="not a directory"):
        output_file(tmp_path / "plain" / "out.h5")
    assert output_file(tmp_path / "new" / "out.h5") == tmp_path / "new" / "out.h5"


# ----------------------------------------------------------------------------- write failures

@pytest.fixture(scope="module")
def results(tmp_path_factory, net):
    """A rigidity file and a series of the test network, and an AQS run's dumps."""
    folder = tmp_path_factory.mktemp("results")
    assert cli("rigidity", net, "-o", folder / "r.h5")[0] == 0
    assert cli("series", net, "-o", folder / "s.csv")[0] == 0
    assert cli("forces", net, "-o", folder / "f.h5", "--solutions", "2")[0] == 0
    return folder


@pytest.mark.parametrize("command, limit_kib", [
    ("forces", 24), ("rigidity", 24), ("backbone", 24), ("import", 24),    # HDF5: refused mid-file
    ("series", 1), ("percolation", 1), ("export vtk", 1), ("export ovito", 1), ("forces", 1)])
def test_a_write_the_disk_refuses_ends_in_one_line_with_nothing_left(tmp_path, net, results, command,
                                                                    limit_kib):
    """Under a file size limit (what a full disk or a quota does to a write): exit 2, one
    line naming the output and the cause, no temporary, no new directory, and the output
    written before intact."""
    work = tmp_path / "work"
    work.mkdir()
    previous = work / "out.h5"
    previous.write_bytes(b"the previous output")
    out = {"series": work / "out.csv", "percolation": work / "perc" / "sub",
           "export vtk": work / "vtk" / "x"}.get(command, previous)
    argv = {"forces": ["forces", net, "--solutions", "30"],
            "rigidity": ["rigidity", net], "backbone": ["backbone", net],
            "series": ["series", net],
            "percolation": ["percolation", results / "r.h5", "--series", results / "s.csv"],
            "export vtk": ["export", net, "--forces", results / "f.h5", "--format", "vtk"],
            "export ovito": ["export", net, "--forces", results / "f.h5", "--format", "ovito"],
            "import": ["import", results / "r.h5", "--format", "H5MD"]}[command]
    if command == "import":         # a real import: the test network as extended XYZ
        argv = ["import", _extended_xyz(tmp_path / "in.xyz", n_frames=40)]
    before = _tree(work)
    code, lines = cli(*argv, "-o", out, limit_kib=limit_kib)
    assert code == 2, lines
    assert len(lines) == 1 and "cannot write" in lines[0] and "file too large" in lines[0], lines
    assert str(work) in lines[0]
    assert _tree(work) == before


def _extended_xyz(path, n_frames=3):
    lat = triangular_lattice(6, 6)
    lines = []
    for k in range(n_frames):
        lx, ly = lat.box_lengths
        lines += [str(len(lat.position)),
                  f'Lattice="{lx} 0 0 {0.01 * k * ly} {ly} 0 0 0 1" Properties=species:S:1:pos:R:3:radius:R:1']
        lines += [f"A {x} {y} 0 {r}" for (x, y), r in zip(lat.position, lat.radius)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_hdf5_writes_past_a_refused_write_read_back_what_was_written(tmp_path):
    """The guard keeps what the disk refused in memory: HDF5 reads it back and never sees
    an error; the error comes after a clean close."""
    from analysis.io.hdf5_output import _WriteGuard

    path = tmp_path / "g.bin"
    with open(path, "w+b", buffering=0) as fh:
        guard = _WriteGuard(fh)
        guard.write(b"abcdef")
        guard.failure = OSError(27, "File too large")   # from here on the disk refuses
        guard.seek(4)
        guard.write(b"XYZ")
        guard.seek(0)
        assert guard.read(9) == b"abcdXYZ"
        guard.seek(0, os.SEEK_END)
        assert guard.tell() == 7
    assert path.read_bytes() == b"abcdef"


# ----------------------------------------------------------------------------- imports

def test_extended_xyz_from_ase_imports_with_its_lattice_radii_and_strain(tmp_path):
    ase_io = pytest.importorskip("ase.io")
    from ase import Atoms

    rng = np.random.default_rng(3)
    L, n = 6.0, 60
    x = rng.random((n, 3)) * L
    radius = np.r_[np.full(n // 2, 0.5), np.full(n // 2, 0.7)]
    frames = []
    for k in range(3):
        a = Atoms(["Ar"] * n, positions=x, cell=[[L, 0, 0], [0, L, 0], [0.3 * k, 0, L]], pbc=True)
        a.new_array("radius", radius)
        frames.append(a)
    ase_io.write(tmp_path / "a.xyz", frames, format="extxyz")
    code, lines = cli("import", tmp_path / "a.xyz", "-o", tmp_path / "a.h5", "--gap", "0")
    assert code == 0, lines
    got = read_network(tmp_path / "a.h5")
    assert len(got.frames) == 3 and got.dim == 3
    for k, f in enumerate(got.frames):
        assert f.strain == pytest.approx(0.3 * k / L)
        assert f.box_tilt == pytest.approx(0.3 * k)
        pairs, _ = gap_contacts(f.position, radius, np.array([L, L, L]), 0.3 * k, 0.0)
        assert np.array_equal(f.contacts, pairs)
        np.testing.assert_allclose(f.radius, radius)


def test_extended_xyz_from_ovito_imports(tmp_path):
    pytest.importorskip("ovito")
    from ovito.data import DataCollection
    from ovito.io import export_file
    from ovito.pipeline import Pipeline, StaticSource

    lat = triangular_lattice(6, 6)
    lx, ly = lat.box_lengths
    dc = DataCollection()
    # OVITO's cell matrix holds the vectors as columns: a = (lx, 0, 0), b = (1, ly, 0) (a
    # tilt of one lattice spacing keeps the triangular lattice whole across the boundary)
    cell = dc.create_cell([[lx, 1.0, 0], [0, ly, 0], [0, 0, 1.0]], pbc=(True, True, False))
    assert cell is not None
    p = dc.create_particles(count=len(lat.position))
    p.create_property("Position", data=np.column_stack([lat.position, np.zeros(len(lat.position))]))
    p.create_property("Radius", data=lat.radius)
    export_file(Pipeline(source=StaticSource(data=dc)), str(tmp_path / "o.xyz"), "xyz",
                columns=["Position.X", "Position.Y", "Position.Z", "Radius"])
    code, lines = cli("import", tmp_path / "o.xyz", "-o", tmp_path / "o.h5", "--gap", "1e-9")
    assert code == 0, lines
    f = read_network(tmp_path / "o.h5").frames[0]
    assert f.dim == 2 and f.box_tilt == pytest.approx(1.0)
    pairs, _ = gap_contacts(f.position, lat.radius, lat.box_lengths, 1.0, 1e-9)
    assert np.array_equal(f.contacts, pairs) and f.n_contacts == lat.n_contacts


def test_plain_xyz_from_mdanalysis_imports_with_box(tmp_path):
    import MDAnalysis as mda

    lat = triangular_lattice(6, 6)
    n = len(lat.position)
    u = mda.Universe.empty(n, trajectory=True)
    u.add_TopologyAttr("names", ["A"] * n)
    u.add_TopologyAttr("types", ["A"] * n)
    u.atoms.positions = np.column_stack([lat.position, np.zeros(n)])
    u.atoms.write(str(tmp_path / "p.xyz"))
    before = _tree(tmp_path)
    code, lines = cli("import", tmp_path / "p.xyz", "-o", tmp_path / "p.h5", "--radius", "0.5")
    refused(code, lines, before, tmp_path, "--box")
    lx, ly = lat.box_lengths
    code, lines = cli("import", tmp_path / "p.xyz", "-o", tmp_path / "p.h5", "--radius", "0.51",
                      "--box", f"{float(lx)!r},{float(ly)!r}", "--gap", "1e-4")
    assert code == 0, lines
    f = read_network(tmp_path / "p.h5").frames[0]
    # the XYZ writer keeps 5 decimals: the lattice's contacts are those within its round-off
    assert f.dim == 2 and f.n_contacts == lat.n_contacts


def test_float32_positions_are_checked_to_their_own_precision(tmp_path):
    """An MD frame in single precision (GSD stores float32): its branch vectors agree with
    its positions to float32's round-off, not float64's; the file keeps that precision."""
    rng = np.random.default_rng(5)
    L = np.array([12.0, 12.0, 12.0])
    x32 = (rng.random((500, 3)) * L).astype(np.float32)
    pairs, branch = gap_contacts(x32.astype(float), np.full(500, 0.7), L, 1.1, 1e-5)
    frame = network_frame(x32, np.float32(0.7), L.astype(np.float32), 1.1, contacts=pairs,
                          branch=branch.astype(np.float32))
    assert frame.precision == np.finfo(np.float32).eps
    write_network(tmp_path / "f32.h5", make_network([frame]))
    back = read_network(tmp_path / "f32.h5").frames[0]
    assert back.precision == frame.precision and back.n_contacts == len(pairs)
    with h5py.File(tmp_path / "f32.h5", "a") as h5:      # float32 datasets, as another writer keeps
        g = h5["frames/0"]
        for name in ("position", "branch"):
            data = g[name][()].astype(np.float32)
            del g[name]
            g[name] = data
        del g.attrs["precision"]
    assert read_network(tmp_path / "f32.h5").frames[0].precision == np.finfo(np.float32).eps
    with pytest.raises(ValueError, match="branch"):      # float64 data: still checked to 1e-8
        bad = branch.copy()
        bad[0] += 1e-6 * L[0]
        network_frame(x32.astype(float), 0.7, L, 1.1, contacts=pairs, branch=bad)


def test_a_gsd_file_of_hoomd_imports(tmp_path):
    gsd_hoomd = pytest.importorskip("gsd.hoomd")
    lat = triangular_lattice(6, 6)
    lx, ly = lat.box_lengths
    f = gsd_hoomd.Frame()
    f.configuration.box = [lx, ly, 1.0, 1.0 / ly, 0, 0]     # HOOMD's tilt factor: xy = tilt / ly
    f.configuration.dimensions = 2
    f.particles.N = len(lat.position)
    f.particles.position = np.column_stack([lat.position, np.zeros(len(lat.position))]).astype(np.float32)
    f.particles.diameter = (2 * lat.radius).astype(np.float32)
    with gsd_hoomd.open(str(tmp_path / "h.gsd"), "w") as traj:
        traj.append(f)
    code, lines = cli("import", tmp_path / "h.gsd", "-o", tmp_path / "h.h5", "--gap", "1e-5")
    assert code == 0, lines
    got = read_network(tmp_path / "h.h5").frames[0]
    assert got.box_tilt == pytest.approx(1.0, rel=1e-6) and got.n_contacts == lat.n_contacts


def test_the_workflows_dump_with_a_strain_step_points_to_import_lammps(tmp_path):
    folder = tmp_path / "aqs"
    folder.mkdir()
    (folder / "steps.txt").write_text("# k timestep strain tilt energy\n0 1 0 0 0\n")
    (folder / "atoms.dump").write_text("ITEM: TIMESTEP\n0\n")
    before = _tree(tmp_path)
    code, lines = cli("import", folder / "atoms.dump", "--strain-step", "0.01", "-o", tmp_path / "o.h5")
    refused(code, lines, before, tmp_path, "import-lammps")


# ----------------------------------------------------------------------------- refusals

@pytest.mark.parametrize("argv, named", [
    (["forces", "{net}", "-o", "{out}", "--sol", "2"], "--sol"),
    (["forces", "{net}", "-o", "{out}", "--solutions", "1000000000"], "--solutions"),
    (["forces", "{net}", "-o", "{out}", "--frames", "1,1,2"], "frame 1"),
    (["rigidity", "{net}", "-o", "{out}", "--frames", "0,0"], "frame 0"),
    (["export", "{net}", "--forces", "{res}/f.h5", "--solution", "5", "--format", "ovito", "-o", "{out}"],
     "--solution 5"),
    (["percolation", "{res}/r.h5", "{res}/r.h5", "--series", "{res}/s.csv", "{res}/s.csv", "-o", "{out}"],
     "twice"),
    (["import", "{xyz}", "-o", "{out}", "--radius", "0.5", "--radius-column", "radius"], "--radius"),
    (["import", "{xyz}", "-o", "{out}", "--strain-step", "0"], "--strain-step"),
    (["import", "{xyz}", "-o", "{out}", "--frames", "1,1,2"], "frame 1"),
    (["import", "{xyz}", "-o", "{out}", "--box", "5,5"], "--box"),
])
def test_a_request_that_cannot_be_meant_is_refused(tmp_path, net, results, argv, named):
    xyz = _extended_xyz(tmp_path / "in.xyz")
    argv = [a.format(net=net, out=tmp_path / "out.h5", res=results, xyz=xyz) for a in argv]
    before = _tree(tmp_path)
    code, lines = run(*argv)
    refused(code, lines, before, tmp_path, named)


def test_percolation_refuses_two_copies_of_one_run_and_two_densities(tmp_path, net):
    for name in ("a", "b"):
        assert cli("rigidity", net, "-o", tmp_path / f"r{name}.h5")[0] == 0
        assert cli("series", net, "-o", tmp_path / f"s{name}.csv")[0] == 0
    before = _tree(tmp_path)
    code, lines = cli("percolation", tmp_path / "ra.h5", tmp_path / "rb.h5", "--series",
                      tmp_path / "sa.csv", tmp_path / "sb.csv", "-o", tmp_path / "p")
    refused(code, lines, before, tmp_path, "same run")
    other = _network()
    other.attrs.update(phi=0.8)
    write_network(tmp_path / "other.h5", other)
    mine = _network()
    mine.attrs.update(phi=0.84)
    write_network(tmp_path / "mine.h5", mine)
    for name, source in (("a", "mine"), ("b", "other")):
        assert cli("rigidity", tmp_path / f"{source}.h5", "-o", tmp_path / f"r{name}.h5")[0] == 0
    before = _tree(tmp_path)
    code, lines = cli("percolation", tmp_path / "ra.h5", tmp_path / "rb.h5", "--series",
                      tmp_path / "sa.csv", tmp_path / "sb.csv", "-o", tmp_path / "p")
    refused(code, lines, before, tmp_path, "phi")


def _edited(src, dst, edit):
    import shutil
    shutil.copy(src, dst)
    with h5py.File(dst, "a") as h5:
        edit(h5)
    return dst


@pytest.mark.parametrize("name, edit, named", [
    ("gap as text", lambda h5: h5.attrs.__setitem__("contact_gap", "1e-5"), "contact_gap"),
    ("strain as text", lambda h5: h5["frames/1"].attrs.__setitem__("strain", "0.01"), "strain"),
    ("frame 00", lambda h5: h5["frames"].move("0", "00"), "'/frames'"),
    ("external link", lambda h5: (h5["frames"].__delitem__("2"),
                                  h5["frames"].__setitem__("2", h5py.ExternalLink("gone.h5", "/x"))), "link"),
    ("soft link cycle", lambda h5: (h5["frames"].__delitem__("2"),
                                    h5["frames"].__setitem__("2", h5py.SoftLink("/frames/2"))), "link"),
])
@pytest.mark.parametrize("command", ["info", "forces", "series"])
def test_a_network_with_a_field_of_the_wrong_kind_is_refused(tmp_path, net, name, edit, named, command):
    bad = _edited(net, tmp_path / "bad.h5", edit)
    before = _tree(tmp_path)
    argv = ["info", bad] if command == "info" else [command, bad, "-o", tmp_path / "o.h5"]
    code, lines = run(*argv)
    refused(code, lines, before, tmp_path, str(bad), named)


@pytest.mark.parametrize("edit, named", [
    (lambda h5: h5["frames/0/forces"].__delitem__("normal"), "'normal'"),
    (lambda h5: h5["frames/0/forces"].__delitem__("status"), "'status'"),
    (lambda h5: (h5["frames/0/forces"].__delitem__("normal"),
                 h5["frames/0/forces"].__setitem__("normal", np.zeros((2, 5)))), "'normal'"),
    (lambda h5: h5["frames"].move("0", "00"), "'/frames'"),
])
@pytest.mark.parametrize("command", ["info", "export"])
def test_a_force_file_is_validated_like_a_network(tmp_path, net, results, edit, named, command):
    bad = _edited(results / "f.h5", tmp_path / "bad.h5", edit)
    before = _tree(tmp_path)
    argv = (["info", bad] if command == "info"
            else ["export", net, "--forces", bad, "--format", "ovito", "-o", tmp_path / "o.gsd"])
    code, lines = run(*argv)
    refused(code, lines, before, tmp_path, str(bad), named)


def test_a_long_but_legal_output_name_gets_its_temporary(tmp_path, net):
    out = tmp_path / ("s" * 240 + ".csv")
    code, lines = cli("series", net, "-o", out)
    assert code == 0, lines
    assert out.read_text().startswith("strain,")
    with atomic_path(tmp_path / ("t" * 250)) as tmp:
        assert len(tmp.name) <= 255
        tmp.write_text("x")


def test_a_failed_write_removes_the_directories_it_made(tmp_path):
    target = tmp_path / "a" / "b" / "out.txt"
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("x")
            raise RuntimeError("boom")
    assert list(tmp_path.iterdir()) == []


def test_importing_a_3d_dump_as_2d_or_a_2d_cell_with_z_tilts_is_refused(tmp_path):
    lat = triangular_lattice(6, 6)
    n = len(lat.position)
    rows = "\n".join(f"{i + 1} 1 0.5 {x} {y} {0.1 * (i % 3)}" for i, (x, y) in enumerate(lat.position))
    lx, ly = lat.box_lengths
    (tmp_path / "c.dump").write_text(
        f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS pp pp pp\n0 {lx}\n0 {ly}\n-0.5 0.5\n"
        f"ITEM: ATOMS id type radius x y z\n{rows}\n")
    with pytest.raises(ValueError, match="not a 2D configuration"):
        read_configurations(tmp_path / "c.dump", dim=2)
    flat = "\n".join(f"{i + 1} 1 0.5 {x} {y} 0" for i, (x, y) in enumerate(lat.position))
    (tmp_path / "t.dump").write_text(
        f"ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{n}\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
        f"0 {lx} 0\n0 {ly} 0.3\n-0.5 0.5 0\nITEM: ATOMS id type radius x y z\n{flat}\n")
    with pytest.raises(ValueError, match="xz tilt"):
        read_configurations(tmp_path / "t.dump", dim=2)


# ----------------------------------------------------------------------------- properties

from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(limit_kib=st.integers(1, 400), command=st.sampled_from(["forces", "rigidity", "backbone", "series"]))
def test_any_write_limit_gives_a_whole_output_or_one_line_and_the_old_one(tmp_path_factory, net, limit_kib,
                                                                          command):
    """Whatever the limit, the output is either complete (it reads back) or refused in one
    line with the previous output untouched and nothing else left."""
    work = tmp_path_factory.mktemp("limit")
    out = work / ("out.csv" if command == "series" else "out.h5")
    out.write_bytes(b"previous")
    argv = [command, net, "-o", out] + (["--solutions", "8"] if command == "forces" else [])
    code, lines = cli(*argv, limit_kib=limit_kib)
    if code == 0:
        assert cli("info", out)[0] == 0
        assert sorted(os.listdir(work)) == [out.name]
    else:
        assert code == 2 and len(lines) == 1 and "cannot write" in lines[0], lines
        assert out.read_bytes() == b"previous" and sorted(os.listdir(work)) == [out.name]


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(SPECIAL + ["dangling symlink"]), role=st.sampled_from(["input", "output"]),
       command=st.sampled_from(["info", "series", "forces", "import", "rigidity"]))
def test_any_special_path_is_refused_in_one_line_and_left_as_it_was(tmp_path_factory, net, kind, role, command):
    if command == "info" and role == "output":
        role = "input"
    work = tmp_path_factory.mktemp("special")
    if kind == "dangling symlink":
        special = work / "dangling"
        special.symlink_to(work / "nowhere.h5")
    else:
        if kind == "device" and os.geteuid() != 0:
            return
        special = _special(work, kind)
    src, out = (special, work / "o.h5") if role == "input" else (net, special)
    argv = {"info": ["info", src], "series": ["series", src, "-o", out],
            "forces": ["forces", src, "-o", out, "--frames", "last"],
            "import": ["import", src, "--format", "XYZ", "-o", out],
            "rigidity": ["rigidity", src, "-o", out, "--frames", "last"]}[command]
    before = _tree(work)
    code, lines = cli(*argv, timeout=20) if kind == "fifo" else run(*argv)
    if kind == "dangling symlink" and role == "output" and command != "import":
        assert code == 0, lines          # written through the link: its target is created
        assert (work / "nowhere.h5").is_file()
        return
    assert code == 2 and len(lines) == 1 and "unexpected" not in lines[0], lines
    assert _tree(work) == before
