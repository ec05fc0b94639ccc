"""`python -m analysis export`: the files open in the real viewers' readers (OVITO's
Python module, meshio for VTK) with the particles, bonds and force numbers of the
force file, and a contact across the sheared boundary keeps its Lees-Edwards image."""

import numpy as np
import pytest

from analysis.io.force_file import read_forces
from analysis.io.network import Network, write_network
from tests.conftest import run_cli, two_disc_frame
from tests.networks import triangular_lattice


@pytest.fixture
def lattice_files(tmp_path):
    """A jammed triangular lattice with its force, backbone and rigidity files."""
    net = tmp_path / "lattice.h5"
    write_network(net, Network(dim=2, frames=[triangular_lattice()]))
    files = {"network": net}
    for kind in ("forces", "backbone", "rigidity"):
        files[kind] = tmp_path / f"{kind}.h5"
        assert run_cli(kind, net, "-o", files[kind]).returncode == 0
    return files


def test_ovito_opens_the_export_with_the_force_files_numbers(tmp_path, lattice_files):
    from ovito.io import import_file
    f = lattice_files
    out = tmp_path / "net.gsd"
    r = run_cli("export", f["network"], "--forces", f["forces"], "--backbone", f["backbone"],
                "--rigidity", f["rigidity"], "--format", "ovito", "-o", out)
    assert r.returncode == 0, r.stderr
    data = import_file(str(out)).compute(0)
    forces = read_forces(f["forces"]).frames[0]
    assert data.particles.count == 36 and data.particles.bonds.count == len(forces.contacts) == 108
    np.testing.assert_array_equal(np.sort(np.asarray(data.particles.bonds.topology), axis=1), forces.contacts)
    np.testing.assert_allclose(np.asarray(data.particles.bonds["force_normal"]), forces.normal[0])
    assert np.all(np.asarray(data.particles.bonds["load_bearing"]) == 1)      # the lattice is jammed
    assert np.all(np.asarray(data.particles.bonds["backbone"]) == 1)
    assert set(np.asarray(data.particles["rigidity"])) == {2}                  # all over-constrained


def test_a_contact_across_the_sheared_boundary_keeps_its_image_in_ovito_and_vtk(tmp_path):
    """OVITO reconstructs each bond's periodic image in the sheared cell: x_j + H image - x_i
    must be the branch vector; the VTK line runs from x_i to x_i + branch."""
    import meshio
    from ovito.io import import_file
    net = tmp_path / "pair.h5"
    frame = two_disc_frame()
    write_network(net, Network(dim=2, frames=[frame]))
    assert run_cli("export", net, "--format", "ovito", "-o", tmp_path / "pair.gsd").returncode == 0
    data = import_file(str(tmp_path / "pair.gsd")).compute(0)
    x = np.asarray(data.particles.positions)[:, :2]
    image = np.asarray(data.particles.bonds["Periodic Image"])[0, :2]
    H = np.asarray(data.cell[...])[:2, :2]
    i, j = np.asarray(data.particles.bonds.topology)[0]
    sign = 1.0 if (i, j) == (0, 1) else -1.0
    np.testing.assert_allclose(sign * (x[j] + H @ image - x[i]), frame.branch[0], atol=1e-5)
    r = run_cli("export", net, "--format", "vtk", "-o", tmp_path / "vtk")
    assert r.returncode == 0, r.stderr
    lines = meshio.read(tmp_path / "vtk/contacts_0.vtu")
    np.testing.assert_allclose(lines.points[1, :2] - lines.points[0, :2], frame.branch[0])
    assert 'timestep="0.3"' in (tmp_path / "vtk/contacts.pvd").read_text()


def test_vtk_export_reads_back_with_meshio_with_the_same_numbers(tmp_path, lattice_files):
    import meshio
    f = lattice_files
    r = run_cli("export", f["network"], "--forces", f["forces"], "--format", "vtk", "-o", tmp_path / "v")
    assert r.returncode == 0, r.stderr
    forces = read_forces(f["forces"]).frames[0]
    lines = meshio.read(tmp_path / "v/contacts_0.vtu")
    np.testing.assert_allclose(lines.cell_data["force_normal"][0], forces.normal[0])
    particles = meshio.read(tmp_path / "v/particles_0.vtu")
    assert len(particles.points) == 36 and np.all(particles.point_data["contacts"] == 6)


def test_results_of_another_network_and_bad_outputs_are_refused(tmp_path, lattice_files):
    other = tmp_path / "other.h5"
    write_network(other, Network(dim=2, frames=[triangular_lattice(4, 4)]))
    r = run_cli("export", other, "--forces", lattice_files["forces"], "--format", "ovito", "-o", tmp_path / "x.gsd")
    assert r.returncode == 2 and "not made from this network" in r.stderr
    assert not (tmp_path / "x.gsd").exists()
    # an input inside the output directory under an output's name is not overwritten
    vdir = tmp_path / "v"
    vdir.mkdir()
    inside = vdir / "contacts_0.vtu"
    inside.write_bytes(lattice_files["network"].read_bytes())
    r = run_cli("export", inside, "--format", "vtk", "-o", vdir)
    assert r.returncode == 2 and inside.read_bytes() == lattice_files["network"].read_bytes()
    assert not (vdir / "particles_0.vtu").exists()
    (tmp_path / "afile").write_text("")
    r = run_cli("export", lattice_files["network"], "--format", "vtk", "-o", tmp_path / "afile")
    assert r.returncode == 2 and "directory" in r.stderr


def test_showcase_frames_are_before_at_and_after_the_jump():
    from analysis.observables.force_network import showcase_frames
    strain = np.linspace(0, 1, 11)
    force = np.where(strain >= 0.4, 1.0, 0.0)
    assert showcase_frames(strain, force) == [3, 4, 10]
    assert showcase_frames(strain, np.zeros(11)) == [10]          # never jams: the last frame only
