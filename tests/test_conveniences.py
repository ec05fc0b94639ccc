"""The conveniences of long work: a progress bar on a terminal and nothing extra in a
pipe, --quiet, and `plot`, a picture of one frame whose drawn elements are the file's."""

import os
import pty
import re
import subprocess
import sys

import numpy as np
import pytest

from analysis.io.arrays import make_network, network_frame
from analysis.io.force_file import read_forces
from analysis.io.network import read_network, write_network
from analysis.io.rigidity_file import read_rigidity
from tests.networks import triangular_lattice

PY = [sys.executable, "-m", "analysis"]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """A 2D network of 8 frames (a compressed lattice, then diluted), its forces and
    rigidity; a 3D network of 2 frames."""
    folder = tmp_path_factory.mktemp("conv")
    lat = triangular_lattice(8, 8)
    rng = np.random.default_rng(2)
    frames = []
    for k in range(8):
        keep = rng.random(lat.n_contacts) > 0.05 * k
        frames.append(network_frame(lat.position, lat.radius, lat.box_lengths, 0.0, contacts=lat.contacts[keep],
                                    branch=lat.branch[keep], strain=0.01 * k))
    write_network(folder / "net2.h5", make_network(frames))
    rng3 = np.random.default_rng(4)
    x = rng3.random((120, 3)) * 5.0
    write_network(folder / "net3.h5", make_network([network_frame(x, 0.55, [5.0] * 3, 0.2 * k, gap=0.0,
                                                                  strain=0.04 * k) for k in range(2)]))
    for argv in (["forces", folder / "net2.h5", "-o", folder / "f2.h5", "--solutions", "2"],
                 ["rigidity", folder / "net2.h5", "-o", folder / "r2.h5"]):
        r = subprocess.run(PY + [str(a) for a in argv], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
    return folder


def _on_a_terminal(argv):
    """(exit code, what a terminal showed) of the command with stdout and stderr on a pty."""
    import fcntl
    import struct
    import termios

    master, slave = pty.openpty()
    # a terminal of 24 x 100 characters (a new pty has 0 columns, where tqdm draws nothing)
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 24, 100, 0, 0))
    p = subprocess.Popen(PY + [str(a) for a in argv], stdout=slave, stderr=slave, close_fds=True)
    os.close(slave)
    shown = b""
    while True:
        try:
            chunk = os.read(master, 65536)
        except OSError:             # the command ended: the pty is closed
            break
        if not chunk:
            break
        shown += chunk
    os.close(master)
    return p.wait(timeout=120), shown.decode(errors="replace")


@pytest.mark.parametrize("command", ["forces", "rigidity", "backbone", "series"])
def test_a_terminal_shows_a_progress_bar(tmp_path, files, command):
    argv = [command, files / "net2.h5", "-o", tmp_path / ("o.csv" if command == "series" else "o.h5")]
    code, shown = _on_a_terminal(argv)
    assert code == 0, shown
    assert "frame/s" in shown or "s/frame" in shown, shown          # tqdm's rate
    assert re.search(r"\d/8 \[", shown), shown                        # frames done of all


def test_a_pipe_shows_no_bar_and_quiet_shows_only_the_summary(tmp_path, files):
    argv = ["forces", files / "net2.h5", "-o", tmp_path / "o.h5"]
    piped = subprocess.run(PY + [str(a) for a in argv], capture_output=True, text=True)
    assert piped.returncode == 0 and piped.stderr == "", piped.stderr
    assert "frame/s" not in piped.stdout
    quiet = subprocess.run(PY + [str(a) for a in argv] + ["--quiet"], capture_output=True, text=True)
    assert quiet.returncode == 0 and quiet.stderr == ""
    assert len(quiet.stdout.splitlines()) == 1            # the summary line only
    code, shown = _on_a_terminal(argv + ["--quiet"])
    assert code == 0 and "frame/s" not in shown and len(shown.strip().splitlines()) == 1, shown


def test_import_shows_progress_on_a_terminal(tmp_path, files):
    net = read_network(files / "net2.h5")
    lines = []
    for f in net.frames:
        lx, ly = f.box_lengths.tolist()
        lines += [str(f.n_particles), f'Lattice="{lx!r} 0 0 0 {ly!r} 0 0 0 1" Properties=pos:R:3:radius:R:1']
        lines += [f"{x!r} {y!r} 0 {r!r}" for (x, y), r in zip(f.position.tolist(), f.radius.tolist())]
    (tmp_path / "t.xyz").write_text("\n".join(lines) + "\n")
    code, shown = _on_a_terminal(["import", tmp_path / "t.xyz", "-o", tmp_path / "t.h5"])
    assert code == 0 and re.search(r"\d/8 \[", shown), shown


def _image_size(png):
    from matplotlib.image import imread
    return imread(png).shape[:2]


def test_plot_draws_every_particle_and_contact_of_a_network_frame(tmp_path, files):
    from analysis.figures.quicklook import quicklook

    net = read_network(files / "net2.h5")
    for k in (0, 7):
        look = quicklook(net.frames[k])
        collections = look.figure.axes[0].collections
        assert len(collections[0].get_paths()) == net.frames[k].n_particles
        assert len(collections[1].get_segments()) == net.frames[k].n_contacts
    r = subprocess.run(PY + ["plot", str(files / "net2.h5"), "--frame", "3", "-o", str(tmp_path / "n.png")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert _image_size(tmp_path / "n.png") == (640, 640)
    assert f"{net.frames[3].n_contacts} contacts drawn" in r.stdout


def test_plot_of_a_force_file_draws_its_load_bearing_contacts_wider_by_force(tmp_path, files):
    from analysis.figures.quicklook import quicklook

    forces = read_forces(files / "f2.h5")
    net = read_network(files / "net2.h5")
    for f in forces.frames:
        look = quicklook(net.frames[f.network_frame], forces=f, solution=1 if len(f.normal) > 1 else 0)
        lines = look.figure.axes[0].collections[1]
        if f.status == "solved":
            s = 1 if len(f.normal) > 1 else 0
            magnitude = np.hypot(f.normal[s], np.linalg.norm(f.tangential[s], axis=1))
            carrying = magnitude > 1e-10 * f.scale[s]
            assert len(lines.get_segments()) == carrying.sum()
            widths = np.asarray(lines.get_linewidths())
            order = np.argsort(magnitude[carrying])
            assert np.all(np.diff(widths[order]) >= -1e-12)          # wider where the force is larger
        else:
            assert len(lines.get_segments()) == 0
    r = subprocess.run(PY + ["plot", str(files / "f2.h5"), "--frame", "0", "-o", str(tmp_path / "f.png")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert _image_size(tmp_path / "f.png") == (640, 640)


def test_plot_of_a_rigidity_file_colours_each_disc_by_its_class(tmp_path, files):
    from analysis.figures.quicklook import CLASS_COLOURS, quicklook
    from analysis.rigidity.clusters import disc_classes

    rig = read_rigidity(files / "r2.h5")
    net = read_network(files / "net2.h5")
    f = rig.frames[-1]
    look = quicklook(net.frames[f.network_frame], rigidity=f)
    discs = look.figure.axes[0].collections[0]
    from matplotlib.colors import to_rgba
    expected = [to_rgba(CLASS_COLOURS[c], 0.8) for c in disc_classes(f.site_cluster, f.overconstrained)]
    np.testing.assert_allclose(discs.get_facecolors(), expected)
    r = subprocess.run(PY + ["plot", str(files / "r2.h5"), "-o", str(tmp_path / "r.png")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_plot_projects_a_3d_frame_onto_the_shear_plane(tmp_path, files):
    from analysis.figures.quicklook import quicklook

    frame = read_network(files / "net3.h5").frames[1]
    look = quicklook(frame)
    segments = np.asarray(look.figure.axes[0].collections[1].get_segments())
    np.testing.assert_allclose(segments[:, 1] - segments[:, 0], frame.branch[:, [0, 2]])
    r = subprocess.run(PY + ["plot", str(files / "net3.h5"), "-o", str(tmp_path / "p3.png")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_plot_refuses_what_it_cannot_draw(tmp_path, files):
    r = subprocess.run(PY + ["plot", str(files / "f2.h5"), "--network", str(tmp_path / "gone.h5")],
                       capture_output=True, text=True)
    assert r.returncode == 2 and len(r.stderr.splitlines()) == 1 and "gone.h5" in r.stderr
    r = subprocess.run(PY + ["plot", str(files / "f2.h5"), "--frame", "99"], capture_output=True, text=True)
    assert r.returncode == 2 and "frame 99" in r.stderr
    assert not list(tmp_path.iterdir())
