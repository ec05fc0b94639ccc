"""The bisected jamming strain (`python -m analysis jamming`,
analysis/observables/network_jamming.py) against the force balance of every frame of a
real run: the bisection's frames are the full run's, and its answer is a crossing of the
full series, the full series' own first one wherever the grid's bracket holds one."""

import numpy as np
import pytest

from analysis.io.force_file import read_forces
from analysis.observables.force_series import bcm_jamming, force_series
from analysis.observables.jamming import jamming_bracket, jamming_transition
from analysis.observables.network_jamming import NetworkJamming
from tests.conftest import TEMPLATES, run_cli, run_lammps


@pytest.fixture(scope="module")
def sheared_fluid(tmp_path_factory):
    """2D N = 128 at phi 0.83 from a compressed fluid (the workflow's protocol, briefly):
    unjammed at the start, jammed in most frames after strain 0.05; BCM on every frame."""
    out = tmp_path_factory.mktemp("jamming")
    common = ["-var", "minimize", TEMPLATES / "minimize.lmp", "-var", "dim", 2]
    r = run_lammps(out, ["init.data"], "-in", TEMPLATES / "init_fluid.lmp", *common, "-var", "N", 128,
                   "-var", "phi", 0.83, "-var", "seed", 1, "-var", "phi_start", 0.4,
                   "-var", "compress_steps", 20000, "-var", "hold_steps", 2000)
    assert r.returncode == 0, r.stderr[-2000:]
    r = run_lammps(out, ["atoms.dump", "contacts.dump", "steps.txt"], "-in", TEMPLATES / "aqs.lmp", *common,
                   "-var", "data", out / "init.data", "-var", "dgamma", 0.01, "-var", "gamma_max", 0.5)
    assert r.returncode == 0, r.stderr[-2000:]
    net = out / "network.h5"
    assert run_cli("import-lammps", out / "atoms.dump", out / "contacts.dump", "-o", net).returncode == 0
    assert run_cli("forces", net, "-o", out / "all.h5", "--quiet").returncode == 0
    return out


@pytest.mark.parametrize("every", [3, 5, 8, 16])
def test_bisection_finds_a_crossing_of_the_full_series(sheared_fluid, every):
    net, full_path = sheared_fluid / "network.h5", sheared_fluid / "all.h5"
    grid_path, out = sheared_fluid / f"grid{every}.h5", sheared_fluid / f"jamming{every}.h5"
    assert run_cli("forces", net, "-o", grid_path, "--frames", f"every:{every}", "--quiet").returncode == 0
    r = run_cli("jamming", net, "--forces", grid_path, "-o", out, "--quiet")
    assert r.returncode == 0, r.stderr
    full, grid = force_series(full_path), force_series(grid_path)
    bracket = jamming_bracket(grid["strain"], grid["mean_force"], grid["network_frame"])
    assert bracket is not None, "the run must jam between two grid frames for the test to say anything"
    bisected = read_forces(out)
    assert list(bisected.attrs["bracket"]) == [bracket.lo_frame, bracket.hi_frame]
    assert len(bisected.frames) <= int(np.ceil(np.log2(bracket.hi_frame - bracket.lo_frame)))
    # each bisection frame is the full run's frame: same status, same forces (seed [seed, frame])
    all_frames = {f.network_frame: f for f in read_forces(full_path).frames}
    for f in bisected.frames:
        same = all_frames[f.network_frame]
        assert f.status == same.status
        np.testing.assert_array_equal(f.normal, same.normal)
    # the answer: a frame at or above the grid's threshold whose predecessor is below it
    t = bcm_jamming(grid_path, out)
    assert t.kind == "found"
    k = int(np.flatnonzero(full["strain"] == t.strain)[0])
    f = np.nan_to_num(full["mean_force"], nan=0.0)
    assert bracket.lo_frame < k <= bracket.hi_frame
    assert f[k] >= bracket.threshold > f[k - 1]
    inside = np.arange(bracket.lo_frame + 1, bracket.hi_frame + 1)
    crossings = [j for j in inside if f[j] >= bracket.threshold > f[j - 1]]
    if len(crossings) == 1:         # one crossing in the bracket: the full series' first there
        assert k == crossings[0]
    # the grid's own answer is the bracket's upper frame; the bisection's is never after it
    assert t.strain <= jamming_transition(grid["strain"], grid["mean_force"]).strain


def test_nothing_to_bisect_writes_an_empty_file(sheared_fluid, tmp_path):
    # every frame solved: the grid's neighbours bracket the jump already
    net, full_path = sheared_fluid / "network.h5", sheared_fluid / "all.h5"
    r = run_cli("jamming", net, "--forces", full_path, "-o", tmp_path / "j.h5")
    assert r.returncode == 0 and "no jump to bisect" in r.stdout
    assert len(read_forces(tmp_path / "j.h5").frames) == 0
    assert bcm_jamming(full_path, tmp_path / "j.h5") == bcm_jamming(full_path)


def test_a_force_file_of_another_network_is_refused(sheared_fluid, lammps_runs, tmp_path):
    other = tmp_path / "other.h5"
    folder = lammps_runs[(2, 1)]
    assert run_cli("import-lammps", folder / "atoms.dump", folder / "contacts.dump", "-o", other).returncode == 0
    r = run_cli("jamming", other, "--forces", sheared_fluid / "all.h5", "-o", tmp_path / "j.h5")
    assert r.returncode != 0 and "not a frame of" in r.stderr and not (tmp_path / "j.h5").exists()


def test_refinement_moves_the_strain_only_inside_the_bracket():
    strain = np.linspace(0, 1, 11)
    f = np.where(strain < 0.35, 0.0, 1.0)            # grid: jammed from 0.4
    assert jamming_transition(strain, f).strain == pytest.approx(0.4)
    b = jamming_bracket(strain, f, np.arange(0, 101, 10))
    assert (b.lo_frame, b.hi_frame) == (30, 40) and b.threshold == pytest.approx(0.1)
    refined = jamming_transition(strain, f, refinement=([0.35, 0.37, 0.38], [1.0, 0.0, 1.0]))
    assert refined.strain == pytest.approx(0.35)
    # frames outside the bracket, or below the threshold, leave the grid's answer
    assert jamming_transition(strain, f, refinement=([0.25, 0.45], [1.0, 1.0])).strain == pytest.approx(0.4)
    assert jamming_transition(strain, f, refinement=([0.35], [0.05])).strain == pytest.approx(0.4)
    assert jamming_bracket(strain, f, np.arange(11)) is None      # neighbours: nothing to bisect
    assert jamming_bracket(strain, np.ones(11), np.arange(11)) is None


def test_the_solver_options_are_the_force_files(sheared_fluid, tmp_path):
    import h5py
    import shutil
    bad = tmp_path / "old.h5"
    shutil.copy(sheared_fluid / "all.h5", bad)
    with h5py.File(bad, "a") as h5:
        del h5.attrs["tol"]
    with pytest.raises(Exception, match="tol missing.*give --tol"):
        NetworkJamming(sheared_fluid / "network.h5", bad)
    assert NetworkJamming(sheared_fluid / "network.h5", bad, tol=1e-10).tol == 1e-10
    with pytest.raises(Exception, match="the tolerance .* was solved at"):
        NetworkJamming(sheared_fluid / "network.h5", sheared_fluid / "all.h5", tol=1e-8)


def test_the_output_may_not_be_an_input(sheared_fluid, tmp_path):
    import shutil
    grid = tmp_path / "grid.h5"
    shutil.copy(sheared_fluid / "all.h5", grid)
    before = grid.read_bytes()
    link = tmp_path / "link.h5"
    link.symlink_to(grid)
    r = run_cli("jamming", sheared_fluid / "network.h5", "--forces", grid, "-o", link)
    assert r.returncode != 0 and r.stderr.strip().count("\n") == 0 and grid.read_bytes() == before
