"""`python -m analysis forces` (analysis/forces/network_forces.py): the file it writes,
bad input named with no output left, mu = 0 on the command line."""

import dataclasses

import h5py
import numpy as np
import pytest

from analysis.io.force_file import read_forces
from analysis.io.network import Network, NetworkFormatError, write_network
from tests.conftest import run_cli
from tests.networks import pair, triangular_lattice


def test_cli_writes_solutions_and_statuses(lammps_runs, tmp_path):
    folder = lammps_runs[(2, 1)]
    net = tmp_path / "net.h5"
    assert run_cli("import-lammps", folder / "atoms.dump", folder / "contacts.dump", "-o", net).returncode == 0
    out = tmp_path / "forces.h5"
    r = run_cli("forces", net, "-o", out, "--mu", "1", "--solutions", "3", "--frames", "0,-1")
    assert r.returncode == 0, r.stderr
    result = read_forces(out)
    attrs, frames = result.attrs, result.frames
    assert attrs["mu"] == 1.0 and len(frames) == 2
    from analysis.io.force_file import PER_SOLUTION, ForceFrame
    for f in frames:
        # a typed frame: every dataset the file format names is an attribute of its shape
        assert isinstance(f, ForceFrame) and f.status == f.attrs["status"] in ("solved", "unjammed")
        assert len(f.statuses) == 3 and f.contacts.shape[1] == 2
        S = f.normal.shape[0]
        assert f.tangential.shape == (S, len(f.contacts), 2) and f.pressure_tensor.shape == (S, 2, 2)
        assert all(getattr(f, name).shape == (S,) for name in PER_SOLUTION)
        if f.status == "solved":
            assert S == 3 and f.attrs["rel_residual"] <= 1e-12
    with h5py.File(out) as h5:
        assert h5["frames/1/forces/tangential"].shape[2] == 2
    from analysis.observables.force_series import force_series
    fs = force_series(out)
    for k, f in enumerate(frames):
        if f.attrs["status"] == "solved":
            assert fs["mean_force"][k] == pytest.approx(f.mean_force.mean()) and fs["solved"][k] == 1
        else:                                   # unjammed: only F = 0 balances
            assert fs["mean_force"][k] == 0 and fs["shear_stress"][k] == 0
    # a force-series table written and read back keeps its own columns, values exactly
    # (write_csv raised KeyError 'z' on a table without the strain-series columns)
    from analysis.io.table import read_table
    fs.write_csv(tmp_path / "force_series.csv")
    back = read_table(tmp_path / "force_series.csv")
    assert back.names == fs.names and "z" not in back
    for name in fs.names:
        np.testing.assert_array_equal(back[name], fs[name])

def _write(tmp_path, frame, dim):
    path = tmp_path / "bad.h5"
    write_network(path, Network(dim=dim, frames=[frame]))
    return path

def test_bad_input_is_named_and_leaves_no_output(tmp_path):
    empty = dataclasses.replace(pair(), contacts=np.zeros((0, 2), np.int64), branch=np.zeros((0, 2)))
    frame = pair()
    same = dataclasses.replace(frame, position=np.array([frame.position[0]] * 2), branch=np.zeros((1, 2)))
    # no contacts at all (a dilute state) is not bad input: only F = 0, unjammed
    r = run_cli("forces", _write(tmp_path, empty, 2), "-o", tmp_path / "empty.h5", "--solutions", "2")
    assert r.returncode == 0, r.stderr
    frames = read_forces(tmp_path / "empty.h5").frames
    assert frames[0].attrs["status"] == "unjammed" and frames[0].normal.shape == (2, 0)
    # a zero-length branch: the writer refuses it, a file written elsewhere is refused on read
    with pytest.raises(NetworkFormatError, match="'branch' is zero"):
        _write(tmp_path, same, 2)
    for bad, expect in ((same, "'branch' is zero"),):
        path = _write(tmp_path, frame, 2)
        with h5py.File(path, "r+") as h5:
            h5["frames/0/position"][...] = bad.position
            h5["frames/0/branch"][...] = bad.branch
        out = tmp_path / "forces.h5"
        r = run_cli("forces", path, "-o", out)
        assert r.returncode == 2 and expect in r.stderr and "/frames/0" in r.stderr, r.stderr
        assert not out.exists() and not list(tmp_path.glob(".forces.h5*"))
    # radii that do not match the branch (not overlapping): rejected by the network reader
    path = tmp_path / "radii.h5"
    with h5py.File(_write(tmp_path, pair(), 2), "r") as src, h5py.File(path, "w") as dst:
        for k, v in src.attrs.items():
            dst.attrs[k] = v
        src.copy("frames", dst)
        dst["frames/0/radius"][...] = [0.1, 0.1]
    r = run_cli("forces", path, "-o", tmp_path / "f.h5")
    assert r.returncode == 2 and "radius" in r.stderr.lower() or "r_i + r_j" in r.stderr, r.stderr
    r = run_cli("forces", path, "-o", tmp_path / "f.h5", "--mu", "-1")
    assert r.returncode == 2 and "--mu" in r.stderr
    # a steady-state selection that keeps no frame is named, and writes nothing
    r = run_cli("forces", _write(tmp_path, pair(), 2), "-o", tmp_path / "ss.h5", "--strain-min", "0.5")
    assert r.returncode == 2 and "--strain-min 0.5" in r.stderr and not (tmp_path / "ss.h5").exists()

def test_mu_0_on_the_command_line(tmp_path):
    net = tmp_path / "lattice.h5"
    write_network(net, Network(dim=2, frames=[triangular_lattice()]))
    r = run_cli("forces", net, "-o", tmp_path / "f.h5", "--mu", "0")
    assert r.returncode == 0, r.stderr
    assert read_forces(tmp_path / "f.h5").frames[0].attrs["status"] == "solved"
    r = run_cli("forces", net, "-o", tmp_path / "g.h5", "--mu", "-0.1")
    assert r.returncode == 2 and ">= 0" in r.stderr
