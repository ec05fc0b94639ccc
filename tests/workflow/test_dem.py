"""Frictional DEM (LAMMPS granular Hertz-Mindlin): conventions, balance, comparison."""

import numpy as np
import pytest

from analysis.forces.ensemble import frame_forces
from analysis.forces.equilibrium import contact_basis, from_lab, particle_residuals
from analysis.io.force_file import ForceFrame
from analysis.io.lammps_dump import import_lammps
from analysis.observables.dem_compare import compare_dem, lost_contacts
from tests.conftest import TEMPLATES, run_lammps

pytestmark = pytest.mark.slow


def _pair_inputs(folder, overlap=0.01, axis=(1.0, 0.0, 0.0)):
    """A data file and a one-frame dump of two unit spheres overlapping by ``overlap``."""
    axis = np.asarray(axis, float) / np.linalg.norm(axis)
    x1 = np.array([2.0, 2.5, 2.5])
    x2 = x1 + (1.0 - overlap) * axis
    (folder / "pair.data").write_text(
        "pair\n\n2 atoms\n2 atom types\n\n0 5 xlo xhi\n0 5 ylo yhi\n0 5 zlo zhi\n0 0 0 xy xz yz\n\n"
        "Atoms # sphere\n\n" + "".join(f"{k + 1} 1 1.0 1.0 {x[0]} {x[1]} {x[2]}\n" for k, x in enumerate((x1, x2))))
    (folder / "pair.dump").write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS xy xz yz pp pp pp\n"
        "0 5 0\n0 5 0\n0 5 0\nITEM: ATOMS id type radius x y z\n"
        + "".join(f"{k + 1} 1 0.5 {x[0]} {x[1]} {x[2]}\n" for k, x in enumerate((x1, x2))))


def _dem(folder, data, dump, frame=0, dim=3, **vars_):
    args = ["-in", TEMPLATES / "dem.lmp", "-var", "dim", dim, "-var", "data", data,
            "-var", "dump", dump, "-var", "frame", frame,
            "-var", "contacts_model", TEMPLATES / "dem_contacts.lmp", "-var", "row", TEMPLATES / "dem_row.lmp"]
    for k, v in vars_.items():
        args += ["-var", k, v]
    r = run_lammps(folder, ["atoms.dump", "contacts.dump", "steps.txt"], *args)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return import_lammps(folder / "atoms.dump", folder / "contacts.dump", folder / "steps.txt", dim).frames[0]


def test_pair_sign_and_hertz_magnitude(tmp_path):
    """Two compressed spheres: f_n > 0 (repulsive) with Hertz's magnitude
    F = 4/3 E* sqrt(R*) delta^3/2, E* = E / (2 (1 - nu^2)), R* = R/2; no tangential force;
    imported with the network's convention (F on i = -f_n n)."""
    _pair_inputs(tmp_path, overlap=0.01, axis=(1.0, 0.4, -0.3))
    frame = _dem(tmp_path, tmp_path / "pair.data", tmp_path / "pair.dump", relax=0, gamma_dem=0)
    assert frame.n_contacts == 1
    E, nu, delta = 1e4, 0.3, 0.01
    hertz = 4.0 / 3.0 * E / (2 * (1 - nu**2)) * np.sqrt(0.25) * delta**1.5
    assert frame.force_normal[0] == pytest.approx(hertz, rel=1e-6)
    assert np.abs(frame.force_tangential).max() < 1e-12 * hertz
    basis = contact_basis(frame)
    force, _ = particle_residuals(from_lab(frame.force_normal, frame.force_tangential, basis), basis)
    np.testing.assert_allclose(force[0], -hertz * basis.normal[0], rtol=1e-9)   # pushed apart


@pytest.mark.parametrize("dim", [2, 3])
def test_dem_forces_balance_obey_coulomb_and_match_bcm(lammps_runs, tmp_path, dim):
    src = lammps_runs[(dim, 1)]
    steps = np.loadtxt(src / "steps.txt", comments="#", ndmin=2)
    frame = _dem(tmp_path, src / "init.data", src / "atoms.dump", frame=int(steps[-1, 1]), dim=dim)
    basis = contact_basis(frame)
    F = from_lab(frame.force_normal, frame.force_tangential, basis)
    fc = np.hypot(frame.force_normal, np.linalg.norm(frame.force_tangential, axis=1)).mean()
    force, torque = particle_residuals(F, basis)
    # balanced to the DEM's own tolerance (damped dynamics stopped after the relaxation)
    assert np.abs(force).max() < 1e-2 * fc and np.abs(torque).max() < 1e-2 * fc
    assert np.all(frame.force_normal >= 0)
    ft = np.linalg.norm(frame.force_tangential, axis=1)
    assert np.all(ft <= 1.0 * frame.force_normal * (1 + 1e-9) + 1e-15)
    # tangential forces lie in the tangent plane
    assert np.abs(np.einsum("cd,cd->c", frame.force_tangential, basis.normal)).max() < 1e-9 * fc
    ff = frame_forces(frame, mu=1.0, guess="network")
    assert ff.status == "solved", ff.message
    forces_frame = ForceFrame(frame.strain, 0, {"status": ff.status},
                              {"normal": ff.normal, "tangential": ff.tangential, "contacts": frame.contacts})
    cmp_ = compare_dem(frame, forces_frame)
    assert cmp_.corr_normal > 0.999 and cmp_.median_rel_normal < 1e-2
    aqs = import_lammps(src / "atoms.dump", src / "contacts.dump", src / "steps.txt", dim).frames[-1]
    lost, of_rattlers = lost_contacts(aqs, frame)
    assert len(lost) == len(of_rattlers) <= aqs.n_contacts


def test_dem_shear_protocol_frames_are_consistent(lammps_runs, tmp_path):
    """The shear protocol's frames import as valid networks (positions, Lees-Edwards box
    and branch vectors of one state), strain grows by dgamma_out, Coulomb holds."""
    from analysis.observables.strain_series import strain_series
    src = lammps_runs[(3, 1)]
    args = ["-in", TEMPLATES / "dem_shear.lmp", "-var", "dim", 3, "-var", "data", src / "init.data",
            "-var", "contacts_model", TEMPLATES / "dem_contacts.lmp", "-var", "row", TEMPLATES / "dem_row.lmp",
            "-var", "gamma_max", 0.04, "-var", "dgamma_out", 0.01, "-var", "erate", 0.01]
    r = run_lammps(tmp_path, ["atoms.dump", "contacts.dump", "steps.txt"], *args)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    net = import_lammps(tmp_path / "atoms.dump", tmp_path / "contacts.dump", tmp_path / "steps.txt", 3)
    from analysis.io.network import validate_network
    validate_network(net)
    np.testing.assert_allclose([f.strain for f in net.frames], [0, 0.01, 0.02, 0.03, 0.04])
    for f in net.frames:
        ft = np.linalg.norm(f.force_tangential, axis=1)
        assert np.all(ft <= f.force_normal * (1 + 1e-9) + 1e-15)
    s = strain_series(net)
    assert np.all(np.isfinite(s["mean_force"])) and s["mean_force"][-1] > 0


def test_inertial_number_tells_rate_made_stress_from_a_jammed_one():
    """Bagnold stress P = rho (rate d)^2 / I0^2 gives the same I0 at every rate (flowing:
    never quasistatic); an elastic, rate-independent P gives I proportional to the rate."""
    from analysis.observables.jamming import (
        QUASISTATIC_I,
        inertial_number,
        quasistatic_transition,
    )

    rho, d, I0 = 6 / np.pi, 1.0, 0.05
    for rate in (1e-2, 1e-3, 1e-4):
        P = np.full(5, rho * (rate * d) ** 2 / I0 ** 2)
        np.testing.assert_allclose(inertial_number(rate, P, d, rho), I0, rtol=1e-12)
    elastic = inertial_number(np.array([1e-2, 1e-3]), 0.5, d, rho)
    assert elastic[0] / elastic[1] == pytest.approx(10.0)
    assert np.isinf(inertial_number(1e-3, np.array([0.0, -1.0]), d, rho)).all()
    strain = np.linspace(0, 0.3, 7)
    assert quasistatic_transition(strain, np.full(7, 10 * QUASISTATIC_I)).kind == "never"
    t = quasistatic_transition(strain, [np.inf, 0.1, 0.02, 5e-4, 2e-4, 2e-4, 3e-4])
    assert t.kind == "found" and t.strain == pytest.approx(0.15)
    assert quasistatic_transition(strain, np.full(7, 1e-5)).kind == "from-start"
