"""Real LAMMPS runs (tiny): import, Lees-Edwards images, determinism, failures."""

import re

import numpy as np
import pytest

from analysis.io.geometry import image_shift, minimum_image
from analysis.io.lammps_dump import import_lammps, read_steps
from tests.conftest import TEMPLATES, aqs_run, run_lammps

pytestmark = pytest.mark.slow


def _network(folder, dim):
    return import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim)


@pytest.mark.parametrize("dim", [2, 3])
def test_branch_vectors_are_lees_edwards_images_past_a_flip(lammps_runs, dim):
    net = _network(lammps_runs[(dim, 1)], dim)
    tilts = np.array([f.box_tilt for f in net.frames])
    assert np.any(np.diff(tilts) < 0), "the run must pass a tilt flip"
    crossing = 0
    for f in net.frames:
        i, j = f.contacts.T
        sep = f.position[j] - f.position[i]
        np.testing.assert_allclose(f.branch, minimum_image(sep, f.box_lengths, f.box_tilt),
                                   rtol=0, atol=1e-9)
        n = np.round(image_shift(f.branch, sep, f.box_lengths, f.box_tilt))
        if f.box_tilt != 0:
            crossing += int(np.count_nonzero(n[:, dim - 1]))  # crossed the sheared boundary
    assert crossing > 0


@pytest.mark.parametrize("dim", [2, 3])
def test_contacts_are_exactly_the_overlapping_pairs(lammps_runs, dim):
    """LAMMPS's pair list against an all-pairs search over positions and radii."""
    net = _network(lammps_runs[(dim, 1)], dim)
    for f in net.frames[::3]:
        a, b = np.triu_indices(f.n_particles, 1)
        d = minimum_image(f.position[b] - f.position[a], f.box_lengths, f.box_tilt)
        overlap = f.radius[a] + f.radius[b] - np.linalg.norm(d, axis=1)
        brute = {(int(x), int(y)) for x, y in zip(a[overlap > 0], b[overlap > 0])}
        assert {tuple(c) for c in f.contacts.tolist()} == brute
        assert f.n_contacts > 0


@pytest.mark.parametrize("dim", [2, 3])
def test_contact_virial_reproduces_lammps_pressure_tensor(lammps_runs, dim):
    net = _network(lammps_runs[(dim, 1)], dim)
    for f in net.frames:
        d = f.radius[f.contacts].sum(axis=1)          # d_ij = r_i + r_j
        r = np.linalg.norm(f.branch, axis=1)
        force = (d - r) / d**2                        # V = (1/2)(1 - r/d)^2
        P = np.einsum("c,ca,cb->ab", force / r, f.branch, f.branch) / f.volume
        lammps = f.attrs["pressure_tensor"]
        np.testing.assert_allclose(P, lammps, rtol=1e-7, atol=1e-9 * np.abs(lammps).max())


@pytest.mark.parametrize("dim", [2, 3])
def test_same_seed_same_network_other_seed_different(lammps_runs, dim):
    a = _network(lammps_runs[(dim, 1)], dim)
    b = _network(lammps_runs[(dim, 1, "again")], dim)
    c = _network(lammps_runs[(dim, 2)], dim)
    assert len(a.frames) == len(b.frames)
    for fa, fb in zip(a.frames, b.frames):
        np.testing.assert_array_equal(fa.position, fb.position)
        np.testing.assert_array_equal(fa.contacts, fb.contacts)
        np.testing.assert_array_equal(fa.branch, fb.branch)
    assert not np.array_equal(a.frames[0].position, c.frames[0].position)


@pytest.mark.parametrize("dim", [2, 3])
def test_mdanalysis_reads_the_same_box_and_positions(lammps_runs, dim):
    """MDAnalysis's LAMMPS dump reader (float32) as an independent check of ours."""
    import MDAnalysis as mda
    from MDAnalysis.lib.mdamath import triclinic_vectors

    folder = lammps_runs[(dim, 1)]
    net = _network(folder, dim)
    u = mda.Universe(str(folder / "atoms.dump"), format="LAMMPSDUMP")
    last = net.frames[-1]
    u.trajectory[-1]
    vectors = triclinic_vectors(u.dimensions)[:dim, :dim]
    np.testing.assert_allclose(vectors, last.box.T, rtol=1e-5, atol=1e-5)
    theirs = u.atoms.positions[:, :dim].astype(float)
    diff = minimum_image(theirs - last.position, last.box_lengths, last.box_tilt)
    assert np.abs(diff).max() < 1e-4


@pytest.mark.parametrize("dim", [2, 3])
def test_mpi_run_gives_a_valid_network_of_overlapping_pairs(tmp_path, dim):
    """Two MPI ranks (the wheel's MPICH): contacts gathered from both ranks, none twice."""
    folder = aqs_run(tmp_path, dim, 96, 0.63 if dim == 3 else 0.84, 3, gamma_max=0.2,
                     launch="mpirun -np 2 lmp")
    assert "2 MPI tasks" in (folder / "log.txt").read_text()
    net = _network(folder, dim)                       # validates every frame
    f = net.frames[-1]
    a, b = np.triu_indices(f.n_particles, 1)
    d = minimum_image(f.position[b] - f.position[a], f.box_lengths, f.box_tilt)
    n_overlapping = int(np.count_nonzero(f.radius[a] + f.radius[b] > np.linalg.norm(d, axis=1)))
    assert f.n_contacts == n_overlapping > 0


def test_failed_run_leaves_no_data_file(tmp_path):
    r = run_lammps(tmp_path, ["atoms.dump", "contacts.dump", "steps.txt"],
                   "-in", TEMPLATES / "aqs.lmp", "-var", "minimize", TEMPLATES / "minimize.lmp",
                   "-var", "data", tmp_path / "missing.data")
    assert r.returncode != 0
    assert "LAMMPS failed" in r.stderr and str(tmp_path / "log.txt") in r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["log.txt"]


def test_a_launcher_that_starts_separate_one_rank_copies_is_refused(tmp_path):
    """What `srun -n 2 lmp` does where SLURM's PMI is not the wheel's MPICH's
    (tests/cluster shows it on a real allocation): two LAMMPS of one rank each on the same
    run. A stand-in launcher does the same here; the wrapper refuses the run with the
    reason and keeps no initial state."""
    fake = tmp_path / "fakesrun"
    fake.write_text('#!/bin/sh\nshift 2\n"$@" & "$@"\nwait\n')      # drops "-n 2", runs the rest twice
    fake.chmod(0o755)
    out = tmp_path / "run"
    r = run_lammps(out, ["init.data"], "-in", TEMPLATES / "init.lmp", "-var", "minimize",
                   TEMPLATES / "minimize.lmp", "-var", "N", 64, launch=f"{fake} -n 2 lmp")
    assert r.returncode != 0
    assert "LAMMPS ran on 1 MPI rank(s), not the 2 asked" in r.stderr and "--mpi=pmi2" in r.stderr
    assert not (out / "init.data").exists()


def test_unconverged_minimisation_fails_the_run(tmp_path):
    r = run_lammps(tmp_path, ["init.data"], "-in", TEMPLATES / "init.lmp",
                   "-var", "minimize", TEMPLATES / "minimize.lmp", "-var", "N", 64,
                   "-var", "maxiter", 2, "-var", "epp_tol", 0)
    assert r.returncode == 3
    assert "minimiser not converged" in r.stderr
    assert not (tmp_path / "init.data").exists()


def test_allow_unconverged_keeps_and_flags_the_steps(tmp_path):
    """Accuracy sweeps: a step whose minimiser meets neither stopping rule is kept,
    flagged fire_retry = 2 in the steps table and min_retry = 2 in the network."""
    start = aqs_run(tmp_path / "start", 3, 64, 0.62, 1, dgamma=0.05, gamma_max=0.1)
    out = tmp_path / "loose"
    r = run_lammps(out, ["atoms.dump", "contacts.dump", "steps.txt"], "-in", TEMPLATES / "aqs.lmp",
                   "-var", "minimize", TEMPLATES / "minimize.lmp", "-var", "dim", 3,
                   "-var", "data", start / "init.data", "-var", "dgamma", 0.05, "-var", "gamma_max", 0.1,
                   "-var", "maxiter", 3, "-var", "epp_tol", 0, "-var", "allow_unconverged", 1)
    assert r.returncode == 0, r.stderr
    steps = read_steps(out / "steps.txt")
    assert np.all(steps["fire_retry"] == 2) and np.all(steps["fnorm"] > 1e-12)
    assert "SHEARJAM_WARNING minimiser not converged" in (out / "log.txt").read_text()
    net = import_lammps(out / "atoms.dump", out / "contacts.dump", out / "steps.txt", 3)
    assert [f.attrs["min_retry"] for f in net.frames] == [2, 2, 2]
    # the converged run of the same start: nothing flagged
    assert np.all(read_steps(start / "steps.txt")["fire_retry"] < 2)


def test_a_template_edited_while_its_job_runs_does_not_reach_that_job(tmp_path):
    """LAMMPS reads its input as it goes; the wrapper hands it a copy made at the start,
    so a user's edit mid-run (here: the template cut to garbage, its include too) leaves
    the running job to finish with the template it started with."""
    import subprocess
    import sys
    import time

    from tests.conftest import ROOT

    template, included = tmp_path / "job.lmp", tmp_path / "part.lmp"
    included.write_text('print "SHEARJAM_TEST included original"\n')
    template.write_text('shell touch ${outdir}/started\nshell sleep 2\ninclude ${part}\n'
                        'print "SHEARJAM_TEST template original"\nshell touch ${outdir}/done.txt\n')
    out = tmp_path / "out"
    job = subprocess.Popen([sys.executable, str(ROOT / "workflow/scripts/run_lammps.py"), "--log", str(out / "log.txt"),
                            "--outdir", str(out), "--outputs", "done.txt", "--", "-in", str(template),
                            "-var", "part", str(included)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 60
    while not list(out.glob(".lammps-*/started")) and time.time() < deadline:
        time.sleep(0.05)
    assert list(out.glob(".lammps-*/started")), "LAMMPS did not start"
    template.write_text("no such command\n" * 50)               # the edit, while LAMMPS sleeps
    included.write_text("nor this one\n")
    _, err = job.communicate(timeout=120)
    assert job.returncode == 0, err
    log = (out / "log.txt").read_text()
    assert "SHEARJAM_TEST included original" in log and "SHEARJAM_TEST template original" in log
    assert str(template) in log.splitlines()[0]                 # the log names the user's own file
    assert sorted(p.name for p in out.iterdir()) == ["done.txt", "log.txt"]


@pytest.mark.parametrize("dim", [3, 2])
def test_a_compression_series_passes_each_density_on_one_trajectory_at_one_rate(tmp_path, dim):
    """init_fluid.lmp, mode series: one compression to the densest of the listed densities
    over compress_steps, each written as the fluid passes it: its box is that density's
    exactly, the step it is written at is where a box length linear in time reaches it
    (as for one compression to the densest alone), with the fluid's velocities; mode hold
    takes one of them to an initial state at its density (zero energy well below
    jamming).  An unordered list is refused, with no snapshot left."""
    N, phis, steps, start = (64, ["0.500", "0.550", "0.600"], 4000, 0.25) if dim == 3 else \
        (100, ["0.700", "0.750", "0.800"], 4000, 0.40)
    common = ["-in", TEMPLATES / "init_fluid.lmp", "-var", "minimize", TEMPLATES / "minimize.lmp",
              "-var", "dim", dim, "-var", "N", N, "-var", "seed", 3, "-var", "phi_start", start,
              "-var", "compress_steps", steps, "-var", "hold_steps", 200]
    names = [f"phi{p}.data" for p in phis]
    r = run_lammps(tmp_path, names, *common, "-var", "mode", "series", "-var", "snapshots", *phis,
                   "-var", "phi", phis[-1])
    assert r.returncode == 0, r.stderr

    def length_at(phi):     # the box length at phi (2D: 50:50 discs of diameters 1 and 1.4)
        solid = N * np.pi / 6 if dim == 3 else N / 2 * np.pi / 4 * (1 + 1.4 ** 2)
        return (solid / float(phi)) ** (1 / dim)

    L0, L = length_at(start), length_at(phis[-1])
    log = (tmp_path / "log.txt").read_text()
    written = [int(m) for m in re.findall(r"^SHEARJAM_SNAPSHOT phi \S+ step (\d+)", log, re.M)]
    assert written == [round(steps * (L0 - length_at(p)) / (L0 - L)) for p in phis]
    for phi, name in zip(phis, names):
        text = (tmp_path / name).read_text()
        lo, hi = map(float, re.search(r"(\S+) (\S+) xlo xhi", text).groups())
        assert hi - lo == pytest.approx(length_at(phi), rel=1e-12)
        assert "Velocities" in text
    hold = tmp_path / "hold"
    hold.mkdir()
    r = run_lammps(hold, ["init.data"], *common, "-var", "mode", "hold", "-var", "from_snapshot", tmp_path / names[0])
    assert r.returncode == 0, r.stderr
    log = (hold / "log.txt").read_text()
    assert float(re.search(r"^SHEARJAM_INIT energy_per_particle (\S+)", log, re.M).group(1)) < 1e-12
    text = (hold / "init.data").read_text()
    lo, hi = map(float, re.search(r"(\S+) (\S+) xlo xhi", text).groups())
    assert hi - lo == pytest.approx(length_at(phis[0]), rel=1e-12)
    bad = tmp_path / "bad"
    bad.mkdir()
    r = run_lammps(bad, names, *common, "-var", "mode", "series", "-var", "snapshots", phis[1], phis[0], phis[2],
                   "-var", "phi", phis[-1])
    assert r.returncode != 0 and "is not in ascending order" in r.stderr
    assert sorted(p.name for p in bad.iterdir()) == ["log.txt"]
