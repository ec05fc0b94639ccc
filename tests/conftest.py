import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from analysis.io.network import Frame, Network

ROOT = Path(__file__).resolve().parents[1]
TEMPLATES = ROOT / "lammps_inputs"


def run_cli(*args, cwd=None):
    """Run `python -m analysis ...`; returns the CompletedProcess."""
    return subprocess.run([sys.executable, "-m", "analysis", *map(str, args)], cwd=cwd,
                          capture_output=True, text=True)


def run_main(*argv):
    """(exit code, stderr lines) of ``python -m analysis ARGV`` run in this process (the
    same code, without a new interpreter per case)."""
    import contextlib
    import io

    from analysis.cli import main
    err, out = io.StringIO(), io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
        try:
            code = main([str(a) for a in argv])
        except SystemExit as exc:          # argparse
            code = exc.code
    return code, err.getvalue().splitlines()


def run_lammps(outdir, outputs, *lammps_args, log=None, launch="lmp"):
    """Run LAMMPS through the workflow's wrapper (the same call the rules make)."""
    log = log or Path(outdir) / "log.txt"
    return subprocess.run(
        [sys.executable, str(ROOT / "workflow/scripts/run_lammps.py"), "--log", str(log),
         "--outdir", str(outdir), "--outputs", *outputs, "--launch", launch, "--",
         *map(str, lammps_args)], capture_output=True, text=True)


def aqs_run(outdir, dim, N, phi, seed, dgamma=0.05, gamma_max=0.7, launch="lmp"):
    """Initial configuration + AQS for a tiny system; returns the output folder."""
    outdir = Path(outdir)
    common = ["-var", "minimize", TEMPLATES / "minimize.lmp", "-var", "dim", dim]
    r = run_lammps(outdir, ["init.data"], "-in", TEMPLATES / "init.lmp", *common,
                   "-var", "N", N, "-var", "phi", phi, "-var", "seed", seed, launch=launch)
    assert r.returncode == 0, r.stderr
    r = run_lammps(outdir, ["atoms.dump", "contacts.dump", "steps.txt"],
                   "-in", TEMPLATES / "aqs.lmp", *common, "-var", "data", outdir / "init.data",
                   "-var", "dgamma", dgamma, "-var", "gamma_max", gamma_max, launch=launch)
    assert r.returncode == 0, r.stderr
    return outdir


@pytest.fixture(scope="session")
def lammps_runs(tmp_path_factory):
    """Tiny real LAMMPS runs past a Lees-Edwards flip: {(dim, seed): folder}."""
    base = tmp_path_factory.mktemp("lammps")
    runs = {}
    for dim, N, phi in ((2, 80, 0.84), (3, 80, 0.63)):
        for seed in (1, 1, 2):
            key = (dim, seed) if (dim, seed) not in runs else (dim, seed, "again")
            runs[key] = aqs_run(base / "_".join(map(str, key)), dim, N, phi, seed)
    return runs


def two_disc_frame(tilt=3.0):
    """A 2D sheared box (10 x 10, tilt xy = 3) with one pair in contact across the
    sheared (y) boundary: j's image through the top edge lies at i + (0.2, 0.5)."""
    lx = ly = 10.0
    xi = np.array([1.0, 9.8])
    xj_image = xi + [0.2, 0.5]                       # = (1.2, 10.3): above the box
    xj = xj_image - [tilt, ly]                       # through the top edge: x shifts by tilt
    xj[0] %= lx
    return Frame(strain=0.3, box_lengths=np.array([lx, ly]), box_tilt=tilt,
                 position=np.array([xi, xj]), radius=np.array([0.3, 0.3]),
                 contacts=np.array([[0, 1]]), branch=np.array([[0.2, 0.5]]), energy=0.0)


@pytest.fixture
def small_network():
    return Network(dim=2, frames=[two_disc_frame()], attrs={"phi": 0.5})
