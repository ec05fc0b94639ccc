"""`python -m analysis import`: configurations written by other codes' own writers (the
gsd library, LAMMPS write_data) become the same contact networks as the gap rule on the
same positions, sheared cells keep their Lees-Edwards images, other cells are refused."""

import gsd.hoomd
import numpy as np
import pytest

from analysis.io.arrays import network_frame
from analysis.io.lammps_dump import import_lammps
from analysis.io.network import read_network
from tests.conftest import run_cli


def _write_gsd(path, position, diameter, box, dimensions=3, types=None, frames=1):
    f = gsd.hoomd.Frame()
    f.particles.N = len(position)
    f.particles.types = ["A", "B"]
    f.particles.typeid = np.zeros(len(position), np.uint32) if types is None else types
    f.particles.position = np.asarray(position, np.float32)
    f.particles.diameter = np.asarray(diameter, np.float32)
    f.configuration.box = box
    f.configuration.dimensions = dimensions
    with gsd.hoomd.open(str(path), "w") as traj:
        for _ in range(frames):
            traj.append(f)


def test_gsd_tilted_box_keeps_the_lees_edwards_image_of_a_pair_across_the_boundary(tmp_path):
    """HOOMD's tilt factors are fractions of the box lengths: xz = 0.25 with Lz = 8 is a
    displacement of 2 of the top image.  Particle j near the top, i near the bottom: they
    touch only through the sheared image, j - (2, 0, 8)."""
    lx, ly, lz, xz = 6.0, 6.0, 8.0, 0.25
    i = np.array([0.5, 0.0, -3.9])
    j = i + np.array([0.9, 0.0, 0.3]) + np.array([xz * lz, 0.0, lz])    # the image at i + (0.9, 0, 0.3)
    j -= np.array([lx, 0.0, 0.0]) * np.floor((j[0] + lx / 2) / lx)    # keep x inside the HOOMD box
    far = np.array([[2.5, 2.5, 0.0], [-2.5, -2.5, 0.0]])
    pos = np.vstack([i, j, far])
    _write_gsd(tmp_path / "c.gsd", pos, [1.0] * 4, [lx, ly, lz, 0.0, xz, 0.0])
    r = run_cli("import", tmp_path / "c.gsd", "-o", tmp_path / "c.h5")
    assert r.returncode == 0, r.stderr
    frame = read_network(tmp_path / "c.h5").frames[0]
    assert frame.box_tilt == pytest.approx(xz * lz)
    np.testing.assert_allclose(frame.box_lengths, [lx, ly, lz])
    assert frame.contacts.tolist() == [[0, 1]]
    np.testing.assert_allclose(frame.branch[0], [0.9, 0.0, 0.3], atol=1e-5)
    # the same as the gap rule on the same (single-precision) positions
    same = network_frame(pos.astype(np.float32).astype(float), 0.5, [lx, ly, lz], xz * lz, gap=1e-5)
    assert same.contacts.tolist() == frame.contacts.tolist()
    np.testing.assert_allclose(same.branch, frame.branch, atol=1e-6)


def test_gsd_2d_xy_tilt_and_per_type_radius_and_frames(tmp_path):
    """2D (configuration.dimensions = 2): the xy tilt is the shear; --radius per type
    overrides the file's diameters; --frames -1 and --strain-step set the strains."""
    lx, ly, xy = 10.0, 10.0, 0.3
    pos = np.array([[0.0, 0.0, 0.0], [1.05, 0.0, 0.0], [3.0, 3.0, 0.0]])
    _write_gsd(tmp_path / "d.gsd", pos, [9.0, 9.0, 9.0], [lx, ly, 1.0, xy, 0.0, 0.0], dimensions=2,
               types=np.array([0, 1, 0], np.uint32), frames=3)
    r = run_cli("import", tmp_path / "d.gsd", "-o", tmp_path / "d.h5", "--radius", "A:0.5,B:0.6",
                "--frames", "0,-1", "--strain-step", "0.01")
    assert r.returncode == 0, r.stderr
    net = read_network(tmp_path / "d.h5")
    assert net.dim == 2 and len(net.frames) == 2
    assert [f.strain for f in net.frames] == pytest.approx([0.0, 0.02])
    f = net.frames[0]
    assert f.box_tilt == pytest.approx(xy * ly)
    np.testing.assert_allclose(f.radius, [0.5, 0.6, 0.5])
    assert f.contacts.tolist() == [[0, 1]]           # 1.05 < 0.5 + 0.6, with the file's 9.0 all would touch


@pytest.mark.parametrize("box, named", [([6, 6, 8, 0.1, 0.0, 0.0], "xy tilt"),
                                        ([6, 6, 8, 0.0, 0.0, 0.2], "yz tilt")])
def test_a_cell_that_is_not_simple_shear_is_refused(tmp_path, box, named):
    _write_gsd(tmp_path / "e.gsd", [[0, 0, 0], [2, 2, 2]], [1, 1], box)
    r = run_cli("import", tmp_path / "e.gsd", "-o", tmp_path / "e.h5")
    assert r.returncode == 2 and named in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "e.h5").exists()


@pytest.mark.slow
@pytest.mark.parametrize("dim", [2, 3])
def test_lammps_data_file_imports_to_the_network_import_lammps_gives(lammps_runs, tmp_path, dim):
    """init.data, written by LAMMPS write_data (atom_style sphere: its diameters), imports
    to the contacts and branches import-lammps finds with the same gap rule at strain 0."""
    folder = lammps_runs[(dim, 1)]
    r = run_cli("import", folder / "init.data", "-o", tmp_path / "n.h5")
    assert r.returncode == 0, r.stderr
    ours = read_network(tmp_path / "n.h5")
    theirs = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim, gap=1e-5)
    a, b = ours.frames[0], theirs.frames[0]
    assert ours.dim == dim
    np.testing.assert_allclose(a.box_lengths, b.box_lengths, rtol=1e-6)
    np.testing.assert_allclose(a.radius, b.radius)
    assert a.contacts.tolist() == b.contacts.tolist() and a.n_contacts > 0
    np.testing.assert_allclose(a.branch, b.branch, atol=1e-5)


@pytest.mark.slow
@pytest.mark.parametrize("dim", [2, 3])
def test_a_sheared_lammps_frame_written_as_gsd_imports_to_the_network_import_lammps_gives(lammps_runs, tmp_path,
                                                                                        dim):
    """The last AQS frame (sheared, past a Lees-Edwards flip) written by the gsd library in
    HOOMD's convention (tilt factor, box centred on the origin) imports to the contacts and
    branches import-lammps finds with the same gap rule."""
    folder = lammps_runs[(dim, 1)]
    theirs = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim,
                           gap=1e-5).frames[-1]
    L, t = theirs.box_lengths, theirs.box_tilt
    pos = theirs.position - 0.5 * (L if dim == 3 else np.append(L, 0)[:2])    # any periodic image
    if dim == 2:
        pos = np.column_stack([pos, np.zeros(len(pos))])
        box = [L[0], L[1], 1.0, t / L[1], 0.0, 0.0]
    else:
        box = [L[0], L[1], L[2], 0.0, t / L[2], 0.0]
    _write_gsd(tmp_path / "last.gsd", pos, 2 * theirs.radius, box, dimensions=dim)
    r = run_cli("import", tmp_path / "last.gsd", "-o", tmp_path / "last.h5")
    assert r.returncode == 0, r.stderr
    ours = read_network(tmp_path / "last.h5").frames[0]
    assert abs(t) > 0.01 * L[-1]                     # a sheared cell
    assert ours.box_tilt == pytest.approx(t, rel=1e-6)
    assert ours.contacts.tolist() == theirs.contacts.tolist()
    np.testing.assert_allclose(ours.branch, theirs.branch, atol=1e-5)


@pytest.mark.slow
def test_a_lammps_dump_with_its_own_radius_column_imports_to_the_network_import_lammps_gives(lammps_runs,
                                                                                           tmp_path):
    """A dump custom file (id type radius x y z) through MDAnalysis's reader: the radius from
    its column, the last (sheared) frame, the same contacts as import-lammps."""
    folder = lammps_runs[(2, 1)]
    r = run_cli("import", folder / "atoms.dump", "-o", tmp_path / "d.h5", "--frames", "-1")
    assert r.returncode == 0 and not r.stderr, r.stderr
    ours = read_network(tmp_path / "d.h5").frames[0]
    theirs = import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", 2,
                           gap=1e-5).frames[-1]
    np.testing.assert_allclose(ours.radius, theirs.radius)
    assert ours.contacts.tolist() == theirs.contacts.tolist()
    r = run_cli("import", folder / "atoms.dump", "-o", tmp_path / "e.h5", "--radius-column", "sigma")
    assert r.returncode == 2 and "sigma" in r.stderr and not (tmp_path / "e.h5").exists()


def test_bad_files_get_one_line_and_no_output(tmp_path):
    (tmp_path / "x.gsd").write_text("not a gsd file\n")
    r = run_cli("import", tmp_path / "x.gsd", "-o", tmp_path / "x.h5")
    assert r.returncode == 2 and "x.gsd" in r.stderr and len(r.stderr.strip().splitlines()) == 1
    (tmp_path / "p.xyz").write_text("2\ncomment\nA 0 0 0\nA 1 0 0\n")
    r = run_cli("import", tmp_path / "p.xyz", "-o", tmp_path / "p.h5")
    assert r.returncode == 2 and ("box" in r.stderr or "radi" in r.stderr)
    r = run_cli("import", tmp_path / "p.unknown", "-o", tmp_path / "p.h5")
    assert r.returncode == 2
    assert not list(tmp_path.glob("*.h5"))
