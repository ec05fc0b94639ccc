"""Bad input never ends in a traceback, is never silently accepted, and never changes or
removes a file the command did not create; concurrent writers of one output both finish;
outputs honour the umask.

The property-based tests (hypothesis) mutate a valid network file and the option lists
and run the command line in this process (``analysis.cli.main``: the same code as
``python -m analysis``, without a new interpreter per case).
"""

import multiprocessing
import os
import subprocess
import sys
import warnings

import h5py
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from analysis.io.arrays import make_network, network_frame
from analysis.io.checks import OptionError
from analysis.io.network import NetworkFormatError, read_network, write_network
from tests.conftest import run_main
from tests.networks import triangular_lattice

COMMANDS = ("info", "series", "forces", "backbone", "rigidity")


def _network(n_frames=2):
    """A jammed 2D crystal (36 discs) in a sheared box, each frame with DEM-like forces
    (uniform compression: f_n > 0, f_t = 0)."""
    lat = triangular_lattice(6, 6)
    frames = []
    for k in range(n_frames):
        frames.append(network_frame(lat.position, lat.radius, lat.box_lengths, 0.0, contacts=lat.contacts,
                                    branch=lat.branch, strain=0.01 * k, force_normal=np.ones(lat.n_contacts),
                                    force_tangential=np.zeros((lat.n_contacts, 2))))
    return make_network(frames)


run = run_main      # python -m analysis ARGV in this process: (exit code, stderr lines)


def _snapshot(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()}


def _check_refused(code, lines, before, folder):
    """exit 2, one line naming the problem, nothing changed, nothing left behind."""
    assert code == 2, lines
    assert len(lines) == 1 and lines[0].startswith("error: "), lines
    assert "unexpected" not in lines[0], lines[0]         # a case no check foresaw
    assert _snapshot(folder) == before


def _command(name, net, out):
    return {"info": ["info", net], "series": ["series", net, "-o", out],
            "forces": ["forces", net, "-o", out, "--frames", "last"],
            "backbone": ["backbone", net, "-o", out, "--frames", "last"],
            "rigidity": ["rigidity", net, "-o", out, "--frames", "last"]}[name]


# ----------------------------------------------------------------------------- mutations

def _set(path, value):
    def edit(h5):
        del h5[path]
        h5[path] = value
    return edit


def _attr(where, key, value):
    def edit(h5):
        h5[where].attrs[key] = value
    return edit


def _scale(path, factor):
    def edit(h5):
        data = h5[path][()] * factor
        del h5[path]
        h5[path] = data
    return edit


def _entry(path, index, value):
    def edit(h5):
        data = h5[path][()].astype(np.result_type(h5[path].dtype, np.asarray(value).dtype))
        data.flat[index % data.size] = value
        del h5[path]
        h5[path] = data
    return edit


FIELDS = ("position", "radius", "contacts", "branch", "force_normal", "force_tangential")


def mutations():
    frame = st.sampled_from(["frames/0", "frames/1"])
    field = st.sampled_from(FIELDS)
    value = st.sampled_from([np.nan, np.inf, -np.inf, -1.0, 0.0, 1e300, -5, 10**6])
    shape = st.sampled_from([(0,), (3,), (2, 5), (36, 1), (1, 1, 1)])
    return st.one_of(
        st.builds(lambda f, n, i, v: ("entry", _entry(f"{f}/{n}", i, v)), frame, field, st.integers(0, 10**4), value),
        st.builds(lambda f, n, s: ("shape", _set(f"{f}/{n}", np.zeros(s))), frame, field, shape),
        st.builds(lambda f, n: ("string", _set(f"{f}/{n}", np.array([b"abc"] * 3))), frame, field),
        st.builds(lambda f, n: ("delete", lambda h5, p=f"{f}/{n}": h5.__delitem__(p)), frame,
                  st.sampled_from(FIELDS[:4])),
        st.builds(lambda f, n, x: ("scale", _scale(f"{f}/{n}", x)), frame, st.sampled_from(["branch", "radius"]),
                  st.sampled_from([0.0, 0.4, 3.0, -1.0])),
        st.builds(lambda f, k, v: ("frame attr", _attr(f, k, v)), frame,
                  st.sampled_from(["strain", "box_tilt", "box_lengths"]),
                  st.sampled_from([np.nan, "x", -1.0, np.array([1.0, 2.0, 3.0]), np.array([-6.0, 5.0])])),
        st.builds(lambda k, v: ("root attr", _attr("/", k, v)),
                  st.sampled_from(["format", "version", "dim", "contact_gap"]),
                  st.sampled_from([4, "other", -1.0, np.nan, 3])),
        st.just(("rename", lambda h5: h5.move("frames/1", "frames/x"))),
        st.just(("no frames", lambda h5: [h5["frames"].__delitem__(k) for k in list(h5["frames"])])),
        st.just(("strain order", _attr("frames/1", "strain", -1.0))),
        st.just(("empty frame", lambda h5: [_set(f"frames/0/{n}", np.zeros((0, 2) if n != "radius" else 0))(h5)
                                           for n in ("position", "radius")])),
    )


@pytest.fixture(scope="module")
def valid_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("valid") / "net.h5"
    write_network(path, _network())
    return path


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutation=mutations(), command=st.sampled_from(COMMANDS))
def test_a_mutated_network_file_is_refused_in_one_line_or_read(tmp_path_factory, valid_file, mutation, command):
    """Every mutation of a valid file either still gives a valid file (then the command
    succeeds) or is refused: exit 2, one line, the input byte-identical, no output and no
    temporary file left."""
    folder = tmp_path_factory.mktemp("case")
    net = folder / "net.h5"
    net.write_bytes(valid_file.read_bytes())
    with h5py.File(net, "r+") as h5:
        mutation[1](h5)
    before = _snapshot(folder)
    code, lines = run(*_command(command, net, folder / "out"))
    if code == 0:              # accepted: then what the command read is valid
        from analysis.io.network import read_strains

        last = [len(read_strains(net)[2]) - 1] if command in ("forces", "backbone", "rigidity") else None
        read_network(net, frames=last)
        return
    _check_refused(code, lines, before, folder)


BAD_OPTIONS = {
    "--mu": ["-1", "-0.5", "nan", "-inf", "abc", "", "1e400x"],
    "--tol": ["-1", "nan", "0", "2", "inf", "x"],
    "--seed": ["-1", "1.5", "x", "nan"],
    "--solutions": ["0", "-3", "2.5", "x"],
    "--frames": ["", "every:0", "every:x", "1,,2", "99", "-99", "x", "0:2"],
    "--strain-min": ["nan", "inf", "x"],
    "--method": ["bogus"],
    "--coulomb": ["cubic"],
    "--guess": ["network2"],
}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(option=st.sampled_from(sorted(BAD_OPTIONS)), data=st.data())
def test_a_bad_option_is_refused_in_one_line_naming_it(tmp_path_factory, valid_file, option, data):
    value = data.draw(st.sampled_from(BAD_OPTIONS[option]))
    command = data.draw(st.sampled_from(["forces", "backbone"] if option in ("--mu", "--frames") else ["forces"]))
    folder = tmp_path_factory.mktemp("opt")
    net = folder / "net.h5"
    net.write_bytes(valid_file.read_bytes())
    before = _snapshot(folder)
    code, lines = run(command, net, "-o", folder / "out.h5", option, value)
    _check_refused(code, lines, before, folder)
    assert option in lines[0] or (option == "--frames" and "frame" in lines[0]), lines[0]


def test_the_same_options_given_well_are_accepted(tmp_path, valid_file):
    """The control: each option at a good value runs (so the refusals above are the values')."""
    out = tmp_path / "f.h5"
    code, lines = run("forces", valid_file, "-o", out, "--mu", "0.5", "--tol", "1e-9", "--seed", "0",
                      "--solutions", "2", "--frames", "-1", "--strain-min", "-1e-3", "--method", "cone")
    assert code == 0, lines
    assert out.exists()


# ----------------------------------------------------------------------------- outputs

@pytest.mark.parametrize("how", ["same path", "dot-dot", "symlink", "hard link"])
@pytest.mark.parametrize("command", ["series", "forces", "backbone", "rigidity", "rigidity --forces"])
def test_an_output_that_is_an_input_is_refused_before_any_work(tmp_path, valid_file, how, command):
    (tmp_path / "sub").mkdir()
    net = tmp_path / "net.h5"
    net.write_bytes(valid_file.read_bytes())
    forces = tmp_path / "forces.h5"
    assert run("forces", net, "-o", forces, "--mu", "1")[0] == 0
    target = forces if command == "rigidity --forces" else net
    out = {"same path": target, "dot-dot": tmp_path / "sub" / ".." / target.name,
           "symlink": tmp_path / "link.h5", "hard link": tmp_path / "hard.h5"}[how]
    if how == "symlink":
        out.symlink_to(target)
    elif how == "hard link":
        os.link(target, out)
    argv = {"series": ["series", net], "forces": ["forces", net], "backbone": ["backbone", net],
            "rigidity": ["rigidity", net], "rigidity --forces": ["rigidity", net, "--forces", forces]}[command]
    before = _snapshot(tmp_path)
    code, lines = run(*argv, "-o", out)
    _check_refused(code, lines, before, tmp_path)
    assert "refusing to write over it" in lines[0]


def _write_many(args):
    path, k = args
    net = _network(1 + k % 2)
    for _ in range(25):
        write_network(path, net)
    return k


def test_concurrent_writers_of_one_output_all_finish_with_a_valid_file(tmp_path):
    """4 processes x 25 writes of one path (100 writes), with readers in between: every write
    succeeds (the last rename wins), every read sees a whole file, no temporary is left."""
    out = tmp_path / "out.h5"
    with multiprocessing.get_context("fork").Pool(4) as pool:
        jobs = pool.map_async(_write_many, [(out, k) for k in range(4)])
        reads = 0
        while not jobs.ready():
            if out.exists():
                assert len(read_network(out).frames) in (1, 2)
                reads += 1
        assert sorted(jobs.get()) == [0, 1, 2, 3]
    assert len(read_network(out).frames) in (1, 2)
    assert [p.name for p in tmp_path.iterdir()] == ["out.h5"]


def test_a_killed_writers_temporary_is_removed_and_a_live_ones_kept(tmp_path):
    from analysis.io import atomic

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    pid = int(dead.stdout)
    stale = tmp_path / f".out.h5.{atomic._HOST}-{pid}.0123abcd.part"
    live = tmp_path / f".out.h5.{atomic._HOST}-{os.getppid()}.4567cdef.part"
    old_style = tmp_path / ".out.h5.k2j4h5g6.part"           # an earlier version's name
    for p in (stale, live, old_style):
        p.write_bytes(b"partial")
    os.utime(old_style, (0, 0))                               # long untouched
    write_network(tmp_path / "out.h5", _network(1))
    assert not stale.exists() and not old_style.exists() and live.exists()


@pytest.mark.parametrize("umask", [0o022, 0o027, 0o002])
def test_outputs_honour_the_umask(tmp_path, valid_file, umask):
    code = ("import os, sys; os.umask(%d); from analysis.cli import main; sys.exit(main(sys.argv[1:]))" % umask)
    for name, argv in (("net2.h5", ["import-lammps"]), ("s.csv", ["series", valid_file]),
                       ("b.h5", ["backbone", valid_file, "--frames", "last"])):
        if argv[0] == "import-lammps":
            continue              # needs dumps: covered by the writer itself below
        r = subprocess.run([sys.executable, "-c", code, *map(str, argv), "-o", str(tmp_path / name)],
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~umask, name
    old = os.umask(umask)
    try:
        write_network(tmp_path / "w.h5", _network(1))
    finally:
        os.umask(old)
    assert (tmp_path / "w.h5").stat().st_mode & 0o777 == 0o666 & ~umask


def test_a_write_error_names_the_users_path_not_the_temporary(tmp_path):
    (tmp_path / "file").write_text("not a folder")
    with pytest.raises(OSError, match=r"file/out\.h5: cannot write") as err:
        write_network(tmp_path / "file" / "out.h5", _network(1))
    assert ".part" not in str(err.value)
    code, lines = run("series", tmp_path / "file", "-o", tmp_path / "file" / "s.csv")
    assert code == 2 and len(lines) == 1


def test_an_error_inside_a_write_names_the_users_path(tmp_path):
    """h5py's own error (a full disk, a bad value) quotes the temporary name: replaced."""
    from analysis.io.atomic import atomic_path

    out = tmp_path / "out.h5"
    with pytest.raises(OSError) as err:
        with atomic_path(out) as tmp:
            raise OSError(28, "No space left on device", str(tmp))
    assert str(out) in str(err.value) and ".part" not in str(err.value)
    assert list(tmp_path.iterdir()) == []


def test_an_output_that_is_a_directory_is_refused(tmp_path, valid_file):
    (tmp_path / "d").mkdir()
    before = _snapshot(tmp_path)
    code, lines = run("series", valid_file, "-o", tmp_path / "d")
    _check_refused(code, lines, before, tmp_path)


# ----------------------------------------------------------------------------- meanings

def test_strict_exits_1_on_a_frame_that_is_not_solved(tmp_path):
    """--strict: exit 1 when any frame's status is not 'solved' (here: unjammed)."""
    lat = triangular_lattice(6, 6)
    pair = network_frame(lat.position[:2], lat.radius[:2], lat.box_lengths, contacts=[[0, 1]])
    write_network(tmp_path / "pair.h5", make_network([pair]))
    assert run("forces", tmp_path / "pair.h5", "-o", tmp_path / "a.h5")[0] == 0
    code, lines = run("forces", tmp_path / "pair.h5", "-o", tmp_path / "b.h5", "--strict")
    assert code == 1 and "not solved" in lines[-1]


def test_rigidity_takes_mu_from_the_force_file_and_refuses_another(tmp_path, valid_file):
    from analysis.io.rigidity_file import read_rigidity

    forces = tmp_path / "f.h5"
    assert run("forces", valid_file, "-o", forces, "--mu", "0.5")[0] == 0
    code, lines = run("rigidity", valid_file, "--forces", forces, "-o", tmp_path / "r.h5")
    assert code == 0, lines
    assert read_rigidity(tmp_path / "r.h5").attrs["mu"] == 0.5
    before = _snapshot(tmp_path)
    code, lines = run("rigidity", valid_file, "--forces", forces, "--mu", "1", "-o", tmp_path / "r2.h5")
    _check_refused(code, lines, before, tmp_path)
    assert "--mu" in lines[0] and "0.5" in lines[0]
    code, lines = run("rigidity", valid_file, "--mu", "1", "-o", tmp_path / "r3.h5")
    _check_refused(code, lines, before, tmp_path)


def test_percolation_refuses_a_series_of_another_run(tmp_path, valid_file):
    """A 3D run's series with a 2D rigidity file: their contact counts disagree."""
    from tests.networks import fcc_lattice

    assert run("rigidity", valid_file, "-o", tmp_path / "r.h5")[0] == 0
    write_network(tmp_path / "n3.h5", make_network([fcc_lattice(), fcc_lattice()]))
    assert run("series", tmp_path / "n3.h5", "-o", tmp_path / "s3.csv")[0] == 0
    assert run("series", valid_file, "-o", tmp_path / "s2.csv")[0] == 0
    before = _snapshot(tmp_path)
    code, lines = run("percolation", tmp_path / "r.h5", "--series", tmp_path / "s3.csv", "-o", tmp_path / "p")
    _check_refused(code, lines, before, tmp_path)
    assert "not the series of the same run" in lines[0]
    for bad in (valid_file, tmp_path / "bad.csv"):
        (tmp_path / "bad.csv").write_text("strain,z_all\n0.0,abc\n")
        before = _snapshot(tmp_path)
        code, lines = run("percolation", tmp_path / "r.h5", "--series", bad, "-o", tmp_path / "p")
        _check_refused(code, lines, before, tmp_path)
    assert run("percolation", tmp_path / "r.h5", "--series", tmp_path / "s2.csv", "-o", tmp_path / "p")[0] == 0


def test_positions_in_any_periodic_image_are_wrapped_into_the_cell(tmp_path):
    """The convention (docs/file_format.md): a position may be stored in any periodic
    image; readers and writers wrap it into the cell {H s: 0 <= s < 1} of the sheared box."""
    lat = triangular_lattice(6, 6)
    tilt = lat.box_lengths[0]         # sheared by one box length: the same periodic images
    H = np.array([[lat.box_lengths[0], tilt], [0.0, lat.box_lengths[1]]])
    shift = np.random.default_rng(0).integers(-3, 4, size=(lat.n_particles, 2)) @ H.T
    moved = network_frame(lat.position + shift, lat.radius, lat.box_lengths, tilt, contacts=lat.contacts,
                          branch=lat.branch)
    s = np.linalg.solve(H, moved.position.T).T
    assert np.all((s > -1e-12) & (s < 1 + 1e-12))
    write_network(tmp_path / "n.h5", make_network([moved]))
    with h5py.File(tmp_path / "n.h5", "r+") as h5:       # a file written by another code, unwrapped
        h5["frames/0/position"][...] = lat.position + shift
    back = read_network(tmp_path / "n.h5").frames[0]
    np.testing.assert_allclose(back.position, moved.position, atol=1e-12)


@pytest.mark.parametrize("edit, message", [
    (lambda f: f.force_normal.__setitem__(3, -1.0), "'force_normal' = -1 < 0"),
    (lambda f: f.force_tangential.__setitem__(3, f.branch[3]), "perpendicular"),
])
def test_negative_normal_forces_and_tangential_forces_along_the_branch_are_refused(edit, message):
    frame = _network(1).frames[0]
    edit(frame)
    with pytest.raises(NetworkFormatError, match=message):
        write_network("/nonexistent/never-written.h5", make_network([frame]))


def test_a_zero_length_branch_and_an_empty_frame_are_refused(tmp_path):
    with pytest.raises(NetworkFormatError, match="'branch' is zero"):
        network_frame([[1.0, 1.0], [1.0, 1.0]], 0.5, [5.0, 5.0], contacts=[[0, 1]])
    with pytest.raises(NetworkFormatError, match=r"N = 0"):
        network_frame(np.zeros((0, 2)), 0.5, [5.0, 5.0])


@pytest.mark.parametrize("kwargs, name", [
    ({"radius": [0.5, 0.5, 0.5]}, "radius"),
    ({"radius": np.full((4, 1), 0.5)}, "radius"),
    ({"box_tilt": [0.0, 1.0]}, "box_tilt"),
    ({"contacts": [[0, 1]], "branch": [[1.0, 0.0, 0.0]]}, "branch"),
    ({"position": [["a", "b"], ["c", "d"], ["e", "f"], ["g", "h"]]}, "position"),
    ({"contacts": [[0, 1], [2]]}, "contacts"),
    ({"gap": float("nan")}, "gap"),
])
def test_the_array_api_names_the_bad_argument(kwargs, name):
    args = {"position": [[0.5, 0.5], [1.4, 0.5], [3.0, 3.0], [4.0, 1.0]], "radius": 0.5,
            "box_lengths": [5.0, 5.0], **kwargs}
    with pytest.raises((NetworkFormatError, OptionError), match=name):
        network_frame(**args)


def test_an_option_error_is_its_own_type_and_names_the_argument():
    from analysis.forces.ensemble import frame_forces

    frame = _network(1).frames[0]
    for kwargs, name in (({"mu": -1.0}, "mu"), ({"seed": -1}, "seed"), ({"solutions": 0}, "solutions"),
                         ({"tol": float("nan"), "method": "cone"}, "tol")):
        with pytest.raises(OptionError, match=name):
            frame_forces(frame, **kwargs)


@pytest.mark.parametrize("argv, named", [
    (["--meta", "dim=3"], "--meta"), (["--meta", "contact_gap=0.5"], "--meta"), (["--meta", "novalue"], "--meta"),
    (["--gap", "1e-5", "--overlap-min", "0"], "two contact rules"), (["--gap", "nan"], "--gap"),
])
def test_import_options_are_checked_before_the_dumps_are_read(tmp_path, argv, named):
    """Options first: a --meta that would overwrite what the importer records, or two
    contact rules, are refused whatever the dumps (here: none)."""
    before = _snapshot(tmp_path)
    code, lines = run("import-lammps", tmp_path / "a.dump", tmp_path / "c.dump", "-o", tmp_path / "n.h5", *argv)
    _check_refused(code, lines, before, tmp_path)
    assert named in lines[0]


def test_a_table_read_back_is_written_with_its_own_columns(tmp_path):
    """read_table reads any of the package's tables; write_csv writes what it holds
    (it raised KeyError 'z' on a table without the strain-series columns)."""
    from analysis.io.table import read_table

    (tmp_path / "t.csv").write_text("strain,mean_force,solved\n0.0,1.5,1\n0.1,2.5,0\n")
    table = read_table(tmp_path / "t.csv")
    table.write_csv(tmp_path / "u.csv")
    back = read_table(tmp_path / "u.csv")
    assert list(back.columns) == ["strain", "mean_force", "solved"]
    np.testing.assert_array_equal(back["mean_force"], [1.5, 2.5])


def _dump_mutations():
    """(name, text -> text) edits of a LAMMPS dump or steps table: what a disk, an editor
    or a killed run does to a text file."""
    def cut(frac):
        return lambda t: t[: int(len(t) * frac)]

    def line_edit(k, how):
        def fn(t):
            lines = t.split("\n")
            i = k % len(lines)
            if how == "delete":
                del lines[i]
            elif how == "duplicate":
                lines.insert(i, lines[i])
            elif how == "garbage":
                lines[i] = "x y z"
            elif how == "short":
                lines[i] = " ".join(lines[i].split()[:-1])
            return "\n".join(lines)
        return fn

    def token(k, value):
        def fn(t):
            parts = t.split(" ")
            parts[k % len(parts)] = value
            return " ".join(parts)
        return fn

    return st.one_of(
        st.builds(lambda f: ("truncate", cut(f)), st.floats(0.0, 0.999)),
        st.builds(lambda k, h: (f"line {h}", line_edit(k, h)), st.integers(0, 10**6),
                  st.sampled_from(["delete", "duplicate", "garbage", "short"])),
        st.builds(lambda k, v: (f"token {v}", token(k, v)), st.integers(0, 10**6),
                  st.sampled_from(["nan", "1e400", "-1", "0", "x", "99999999999999999999", ""])),
        st.just(("binary", lambda t: t[:100] + "\udcff\x00\x01" + t[100:])),
    )


@pytest.fixture(scope="module")
def aqs_files(tmp_path_factory):
    from tests.conftest import aqs_run
    folder = aqs_run(tmp_path_factory.mktemp("aqs"), 2, 60, 0.84, 1, gamma_max=0.3)
    return {name: (folder / name).read_text() for name in ("atoms.dump", "contacts.dump", "steps.txt")}


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(mutation=_dump_mutations(), target=st.sampled_from(["atoms.dump", "contacts.dump", "steps.txt"]),
       rule=st.sampled_from([[], ["--gap", "1e-5"]]))
def test_a_mutated_lammps_dump_is_refused_in_one_line_or_imported(tmp_path_factory, aqs_files, mutation, target,
                                                                  rule):
    """The import streams the dumps into its file: whatever the damage, and wherever in
    the file it is, the import either gives a valid network file or is refused with
    exit 2 and one line, the inputs unchanged and nothing left behind (no partial file)."""
    folder = tmp_path_factory.mktemp("dump")
    for name, text in aqs_files.items():
        data = mutation[1](text) if name == target else text
        (folder / name).write_bytes(data.encode("utf-8", "surrogateescape"))
    before = _snapshot(folder)
    out = folder / "net.h5"
    with warnings.catch_warnings():
        warnings.simplefilter("error")        # a warning would be a second line on stderr
        code, lines = run("import-lammps", folder / "atoms.dump", folder / "contacts.dump", "--dim", "2",
                          *rule, "-o", out)
    if code == 0:
        assert read_network(out).frames
        return
    _check_refused(code, lines, before, folder)


def _gsd_mutations():
    """(name, bytes -> bytes) damage to a binary file: cut short, bytes overwritten
    (a sector gone bad), a block zeroed."""
    def cut(frac):
        return lambda b: b[: int(len(b) * frac)]

    def overwrite(frac, value):
        def fn(b):
            k = int(len(b) * frac)
            return b[:k] + bytes([value]) * 8 + b[k + 8:]
        return fn

    return st.one_of(
        st.builds(lambda f: ("truncate", cut(f)), st.floats(0.0, 0.999)),
        st.builds(lambda f, v: (f"overwrite {v:#x}", overwrite(f, v)), st.floats(0.0, 0.999),
                  st.sampled_from([0x00, 0xff, 0x7f])),
    )


@pytest.fixture(scope="module")
def foreign_files(tmp_path_factory):
    """Files other codes write, from one real run: LAMMPS write_data (init.data), a LAMMPS
    dump of its first frames read as a foreign dump, and the last frame as HOOMD GSD."""
    import gsd.hoomd

    from tests.conftest import aqs_run
    folder = aqs_run(tmp_path_factory.mktemp("foreign"), 2, 60, 0.84, 1, gamma_max=0.1)
    dump = (folder / "atoms.dump").read_text()
    frames = dump.split("ITEM: TIMESTEP")[1:4]
    net = read_network(import_network_for_gsd(folder))
    last = net.frames[-1]
    f = gsd.hoomd.Frame()
    f.particles.N = last.n_particles
    lx, ly = last.box_lengths
    # HOOMD's box is centred on 0 and its tilt is a fraction of the height
    f.particles.position = np.column_stack([last.position - [lx / 2, ly / 2], np.zeros(last.n_particles)])
    f.particles.diameter = 2 * last.radius
    f.configuration.box = [lx, ly, 1.0, last.box_tilt / ly, 0.0, 0.0]
    f.configuration.dimensions = 2
    with gsd.hoomd.open(str(folder / "last.gsd"), "w") as traj:
        traj.append(f)
    # and as extended XYZ (the cell's vectors a, b, c in Lattice=, the radii a column)
    xyz = [str(last.n_particles), f'Lattice="{float(lx)!r} 0 0 {float(last.box_tilt)!r} {float(ly)!r} 0 0 0 1" '
                                  f'Properties=species:S:1:pos:R:3:radius:R:1']
    xyz += [f"A {x!r} {y!r} 0 {r!r}" for (x, y), r in zip(last.position.tolist(), last.radius.tolist())]
    return _Files({"init.data": (folder / "init.data").read_bytes(),
                   "atoms.lammpstrj": ("ITEM: TIMESTEP" + "ITEM: TIMESTEP".join(frames)).encode(),
                   "last.gsd": (folder / "last.gsd").read_bytes(),
                   "last.xyz": ("\n".join(xyz) + "\n").encode()})


class _Files(dict):
    """File contents by name; a short repr, so that a failing case's report is readable."""
    def __repr__(self):
        return f"<files {', '.join(self)}>"


def import_network_for_gsd(folder):
    out = folder / "net.h5"
    code, lines = run("import-lammps", folder / "atoms.dump", folder / "contacts.dump", "--dim", "2", "-o", out)
    assert code == 0, lines
    return out


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data(), name=st.sampled_from(["init.data", "atoms.lammpstrj", "last.gsd", "last.xyz"]))
def test_a_mutated_foreign_file_is_refused_in_one_line_or_imported(tmp_path_factory, foreign_files, data, name):
    """`import` reads other codes' files through MDAnalysis, gsd and its XYZ reader: whatever the damage
    (text: truncated, lines deleted, duplicated, garbled, bad tokens, bytes that are not
    text; GSD: truncated, bytes overwritten), it gives a valid network file or is refused
    with exit 2 and one line naming the file, the input unchanged and nothing left behind."""
    if name.endswith(".gsd"):
        label, edit = data.draw(_gsd_mutations(), label="mutation")
        raw = edit(foreign_files[name])
    else:
        label, edit = data.draw(_dump_mutations(), label="mutation")
        raw = edit(foreign_files[name].decode()).encode("utf-8", "surrogateescape")
    folder = tmp_path_factory.mktemp("foreign_case")
    (folder / name).write_bytes(raw)
    before = _snapshot(folder)
    out = folder / "net.h5"
    with warnings.catch_warnings():
        warnings.simplefilter("error")        # a warning would be a second line on stderr
        code, lines = run("import", folder / name, "-o", out)
    if code == 0:
        assert read_network(out).frames
        return
    _check_refused(code, lines, before, folder)
    assert str(folder / name) in lines[0] or name in lines[0], lines[0]
