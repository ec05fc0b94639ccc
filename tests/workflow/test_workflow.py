"""The Snakemake workflow end to end on the tiny `test` scene, and the DAG of every scene."""

import csv
import os
import re
import shutil
import signal
import subprocess
import time

import numpy as np
import pytest
import yaml

from analysis.io.backbone_file import read_backbone
from analysis.io.force_file import read_forces
from analysis.io.network import read_network
from analysis.io.rigidity_file import read_rigidity
from analysis.io.table import read_table
from analysis.observables.contacts import contact_number
from tests.conftest import ROOT

pytestmark = pytest.mark.slow

SCENES = sorted(p.stem for p in (ROOT / "workflow/scenes").glob("*.yaml"))
FIGURES = yaml.safe_load((ROOT / "workflow/figures.yaml").read_text())
FIGURE_NAMES = tuple(FIGURES)


def snakemake(cwd, *args):
    return subprocess.run(["snakemake", *args], cwd=cwd, capture_output=True, text=True)


def job_counts(dry_run_output):
    """{rule: count} from the job-stats table of `snakemake -n`."""
    table = dry_run_output.split("Job stats:")[1].split("total")[0]
    return {m.group(1): int(m.group(2)) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)}


@pytest.fixture(scope="module")
def test_scene_run(workdir):
    r = snakemake(workdir, "--cores", "2", "--configfile", "workflow/scenes/test.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    return workdir / "results/test"


def test_test_scene_outputs_consistent_with_contact_files(test_scene_run):
    for dim in ("2d", "3d"):
        assert (test_scene_run / f"figures/z_stress_{dim}.png").stat().st_size > 10_000
        assert (test_scene_run / f"figures/dem_{dim}.png").stat().st_size > 10_000
        assert (test_scene_run / f"figures/force_strain_{dim}.png").stat().st_size > 10_000
        with open(test_scene_run / f"figures/dem_{dim}.csv") as fh:
            rows = list(csv.DictReader(fh))
        assert len(rows) == (2 if dim == "3d" else 1)            # one per run
        for row in rows:
            assert row["bcm_status"] in ("solved", "unjammed")
            if row["bcm_status"] == "solved":                   # (how close: tests/workflow/test_dem.py)
                assert 0 < float(row["corr_normal"]) <= 1
    nets = sorted(test_scene_run.glob("*/N*/phi*/seed*/network.h5"))
    assert len(nets) == 3
    for path in nets:
        net = read_network(path)
        with open(path.with_name("series.csv")) as fh:
            rows = list(csv.DictReader(fh))
        assert len(rows) == len(net.frames) == 13
        for f, row in zip(net.frames, rows):
            z = float(row["z"])
            assert np.isfinite(z) and np.isfinite(float(row["shear_stress"]))
            assert z == contact_number(f.n_particles, f.contacts, net.dim).z
            assert float(row["z_all"]) == 2 * f.n_contacts / f.n_particles
        assert net.attrs["phi"] in (0.62, 0.82) and net.attrs["protocol"] == "aqs"
    forces = sorted(test_scene_run.glob("*/N*/phi*/seed*/forces_mu*.h5"))
    assert {p.name for p in forces} == {"forces_muinf.h5", "forces_mu1.h5"} and len(forces) == 6
    for path in forces:
        frames = read_forces(path).frames
        assert [f.network_frame for f in frames] == [0, 4, 8, 12]
        for f in frames:
            assert f.attrs["status"] in ("solved", "unjammed"), f.attrs["message"]
            if f.attrs["status"] == "solved":
                assert f.attrs["rel_residual"] <= 1e-12
    rig = sorted(test_scene_run.glob("2d/N*/phi*/seed*/rigidity.h5"))
    assert len(rig) == 1 and not list(test_scene_run.glob("3d/N*/phi*/seed*/rigidity.h5"))
    frames = read_rigidity(rig[0]).frames
    assert [f.network_frame for f in frames] == list(range(0, 13, 2))
    with open(next(test_scene_run.glob("2d/N*/phi*/percolation/percolation_strain.csv"))) as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 7
    assert all(float(row["percolates_rigid_all"]) in (0.0, 1.0) for row in rows)   # one seed
    for log in test_scene_run.glob("*/N*/phi*/seed*/logs/*.log"):
        assert log.stat().st_size > 0


def test_test_scene_builds_every_figure_and_table_1(test_scene_run):
    scene = yaml.safe_load((ROOT / "workflow/scenes/test.yaml").read_text())
    for fig in scene["figures"]:
        for dim in ("2d", "3d"):
            if dim not in FIGURES[fig]["systems"]:
                assert not (test_scene_run / f"figures/{fig}_{dim}.png").exists()
                continue
            assert (test_scene_run / f"figures/{fig}_{dim}.png").stat().st_size > 10_000, fig
            with open(test_scene_run / f"figures/{fig}_{dim}.csv") as fh:
                assert len(list(csv.reader(fh))) >= 2, fig            # a header and numbers
    for dim in ("2d", "3d"):
        table = (test_scene_run / f"figures/table1_{dim}.md").read_text().splitlines()
        assert table[0].startswith("Table 1 analog") and len(table) == 5   # one density each
    # ensembles: 3 solutions on steady-state frames, D_ns in 3D only
    for path in test_scene_run.glob("*/N*/phi*/seed*/ensemble.h5"):
        result = read_forces(path)
        attrs, frames = result.attrs, result.frames
        assert attrs["solutions"] == 3 and all(f.strain >= 0.3 for f in frames)
        for f in frames:
            assert (f.attrs["null_space_dim"] >= 0) == ("/3d/" in str(path))


def test_test_scene_backbone_agrees_with_force_balance_on_which_frames_are_jammed(test_scene_run):
    """Every run has a backbone file per mu on the frames asked for; in every frame the
    backbone (one conic program) is empty exactly when BCM (the dual projection, another
    solver) finds only F = 0; the 2D overlap with the over-constrained discs is a Jaccard
    index."""
    from analysis.io.backbone_file import read_backbone

    paths = sorted(test_scene_run.glob("*/N*/phi*/seed*/backbone_mu*.h5"))
    assert len(paths) == 2 * 3 and {p.name for p in paths} == {"backbone_muinf.h5", "backbone_mu1.h5"}
    for path in paths:
        frames = read_backbone(path).frames
        assert [f.network_frame for f in frames] == [0, 4, 8, 12]
        for f in frames:
            assert f.contact.shape == (len(f.contacts),)
            particle = np.zeros_like(f.particle)
            particle[f.contacts[f.contact].ravel()] = True
            assert np.array_equal(particle, f.particle)
            assert (f.attrs["status"] == "unjammed") == (not f.contact.any())
    for dim in ("2d", "3d"):
        with open(test_scene_run / f"figures/backbone_thresholds_{dim}.csv") as fh:
            rows = [r for r in csv.DictReader(fh) if r["threshold"].startswith("backbone")]
        assert len(rows) == 2                            # one density, two mu
        for r in rows:
            assert int(r["frames_compared_with_bcm"]) > 0
            assert r["frames_agreeing_with_bcm"] == r["frames_compared_with_bcm"], r
    with open(test_scene_run / "figures/backbone_2d.csv") as fh:
        jaccard = np.array([float(r["jaccard_overconstrained_mean"]) for r in csv.DictReader(fh)])
    assert np.all(np.isnan(jaccard) | ((jaccard >= 0) & (jaccard <= 1))) and np.isfinite(jaccard).any()


def test_report_collects_the_figures(workdir, test_scene_run):
    r = snakemake(workdir, "--configfile", "workflow/scenes/test.yaml", "--report", "report.html")
    assert r.returncode == 0, r.stderr[-2000:]
    assert "ERROR/" not in r.stdout + r.stderr          # every caption is valid reStructuredText
    html = (workdir / "report.html").read_text(errors="replace")
    assert len(html) > 100_000 and "marginal_stability_3d.png" in html


def _tables_without_timings(folder):
    """{figure table: its rows without wall-time columns} (timings differ run to run)."""
    out = {}
    for path in sorted(folder.glob("*.csv")):
        with open(path) as fh:
            rows = list(csv.reader(fh))
        keep = [k for k, name in enumerate(rows[0]) if "time" not in name and "seconds" not in name]
        out[path.name] = [[row[k] for k in keep] for row in rows]
    return out


def test_a_scene_killed_mid_run_recovers_after_unlock_with_the_same_command(workdir, test_scene_run):
    """SIGKILL to Snakemake and its jobs (a lost node) while one run is being remade;
    `snakemake --unlock`, then the README's command: every file validates, nothing a
    killed job was writing is left behind, and the figures' tables equal the
    uninterrupted run's."""
    command = ["snakemake", "--cores", "2", "--configfile", "workflow/scenes/test.yaml"]
    uninterrupted = _tables_without_timings(test_scene_run / "figures")
    run = test_scene_run / "3d/N64/phi0.620/seed2"
    shutil.rmtree(run)
    shutil.rmtree(test_scene_run / "figures")
    proc = subprocess.Popen(command, cwd=workdir, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 300
    # kill while a job of the remade run is writing (LAMMPS's folder or a .part file)
    while not any(p.name.startswith(".") for p in run.glob("*")) if run.exists() else True:
        assert proc.poll() is None and time.monotonic() < deadline, "the run ended before the kill"
        time.sleep(0.02)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    locked = subprocess.run(command, cwd=workdir, capture_output=True, text=True)
    assert locked.returncode != 0 and "--unlock" in locked.stderr + locked.stdout
    assert snakemake(workdir, "--unlock").returncode == 0
    r = subprocess.run(command, cwd=workdir, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-3000:]
    assert "workflow specific profile profiles/default" in r.stderr
    assert not [p for p in test_scene_run.rglob(".*") if p.name.startswith((".lammps-",)) or p.suffix == ".part"]
    for path in test_scene_run.rglob("*.h5"):
        if path.name == "network.h5":
            read_network(path)
        elif path.name.startswith(("forces", "jamming", "ensemble", "methods")):
            read_forces(path)
        elif path.name.startswith("rigidity"):
            read_rigidity(path)
        elif path.name.startswith("backbone"):
            read_backbone(path)
        else:
            raise AssertionError(f"{path}: a result file this test does not validate")
    for path in test_scene_run.rglob("series.csv"):
        read_table(path)
    assert _tables_without_timings(test_scene_run / "figures") == uninterrupted


def _run_study(workdir, scene, figure):
    """Run a study scene end to end; (its results folder, the rows of its figure's table)."""
    r = snakemake(workdir, "--cores", "2", "--configfile", f"workflow/scenes/{scene}.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    out = workdir / f"results/{scene}"
    assert (out / f"figures/{figure}.png").stat().st_size > 50_000
    with open(out / f"figures/{figure}.csv") as fh:
        return out, list(csv.DictReader(fh))


def test_claims_table_end_to_end_has_every_claim_family_and_computed_verdicts(workdir):
    """The tiny claims scene: the table has a row for each claim family the paper makes,
    and every value row's verdict follows from its own columns by the documented rule."""
    from analysis.observables.verdicts import EXPLORATION, UNDECIDED, Estimate, claim_verdict, value_verdict
    r = snakemake(workdir, "--cores", "2", "--configfile", "workflow/scenes/test_claims.yaml")
    assert r.returncode == 0, r.stderr[-3000:]
    out = workdir / "results/test_claims/figures"
    with open(out / "claims.csv") as fh:
        rows = list(csv.DictReader(fh))
    families = {row["key"] for row in rows}
    assert families >= {"z_at_jamming", "gamma_J", "lower_limit_3d_inf", "lower_limit_2d_inf", "lower_limit_2d_1",
                        "z_curve", "steady_z", "alpha_mean", "d_ns", "table1", "stability", "marginal_strain", "z_windows", "anisotropy",
                        "stress_correlation", "rigid_before_z3", "stress_at_jamming", "intermediate_phase",
                        "z_c_rigid", "z_c_stressed", "z_convention", "mean_z_c", "cluster_exponent", "dem",
                        "rigid_before_jamming", "stressed_one_after_rigid", "dem_at_d_plus_1", "dem_bcm_2d",
                        "dem_bcm_3d"}
    # both 3D sizes (the system's N = 64 and its further size N = 32) have their rows
    assert any("3D N = 32" in row["statement"] for row in rows if row["key"] == "z_at_jamming")
    recomputed = 0
    for row in rows:
        assert row["verdict"] in ("agrees", "differs", UNDECIDED, EXPLORATION)
        assert (row["verdict"] == EXPLORATION) == (row["key"] in ("z_convention", "dem_bcm_3d"))
        if row["rule"] == "value" and row["verdict"] != EXPLORATION and "not steady" not in row["note"]:
            est = Estimate(float(row["value"]), float(row["error"]), int(row["n"]), int(row["n_runs"]))
            assert value_verdict(est, float(row["paper_value"]), float(row["resolution"])) == row["verdict"], row
            recomputed += 1
    assert recomputed >= 20
    assert {row["verdict"] for row in rows} >= {"differs", UNDECIDED}
    md = (out / "claims.md").read_text()
    # per distinct claim: its verdict over its rows, recomputed from the CSV, as the table says
    claims = {}
    for row in rows:
        if row["verdict"] != EXPLORATION:
            claims.setdefault((row["source"], row["claim"]), []).append(row["verdict"])
    for (source, claim), verdicts in claims.items():
        assert f"| {source} | {claim} | **{claim_verdict(verdicts)}** |" in md, (source, claim)
    explored = sum(row["verdict"] == EXPLORATION for row in rows)
    # one line per distinct claim, per row and per exploration row, and each table's header
    assert md.count("\n| ") == len(claims) + 1 + (len(rows) - explored) + 1 + explored + 1
    # the percolation-only 2D size (forces: 0) has its percolation rows and no force file
    assert any("2D N = 32" in row["statement"] for row in rows if row["key"] == "z_c_rigid")
    assert not list((workdir / "results/test_claims/2d/N32").glob("phi*/seed*/forces_mu*.h5"))
    # ... and keep_networks: false: its network files are gone once read, its rigidity
    # files and series stay; the sizes that keep theirs (2D N = 64, 3D N = 32) have them
    small = sorted((workdir / "results/test_claims/2d/N32").glob("phi*/seed*"))
    assert len(small) == 4
    for run in small:
        assert not (run / "network.h5").exists() and (run / "rigidity.h5").is_file() and (run / "series.csv").is_file()
    for kept in ("2d/N64", "3d/N32"):
        assert len(list((workdir / "results/test_claims" / kept).glob("phi*/seed*/network.h5"))) >= 4
    with open(out / "finite_size_2d.csv") as fh:
        sizes = list(csv.DictReader(fh))
    assert {(row["N"], row["kind"]) for row in sizes} == {(N, k) for N in ("32", "64") for k in ("rigid", "rigid + stress")}
    assert {int(row["configurations"]) for row in sizes if row["N"] == "32"} == {2}
    # the contact scan: at h = 0 its count from positions is the scene's overlap rule,
    # which reads LAMMPS's own pair list (two independent contact searches)
    from analysis.observables.contact_scan import SCAN_GAPS, calibrate_gap, column_name
    scans = sorted((workdir / "results/test_claims/3d/N64/phi0.610").glob("seed*/contact_scan.csv"))
    assert len(scans) == 3
    for path in scans + sorted((workdir / "results/test_claims/2d/N64").glob("phi*/seed*/contact_scan.csv")):
        scan, series = read_table(path), read_table(path.with_name("series.csv"))
        np.testing.assert_array_equal(scan[column_name(0.0)], series["z_all"])
        z = np.array([scan[column_name(h)] for h in SCAN_GAPS])
        assert np.all(np.diff(z, axis=0) >= 0)
    with open(out / "contact_calibration.csv") as fh:
        cal = {row["seed"]: float(row["h_s"]) for row in csv.DictReader(fh)}
    again = calibrate_gap([read_table(p) for p in scans], 5.175)
    assert [cal[s] for s in ("1", "2", "3")] == pytest.approx(list(again.per_seed), nan_ok=True)
    assert (out / "contact_scan_3d.png").is_file() and (out / "contact_scan_2d.png").is_file()


def test_accuracy_sweep_end_to_end_shows_failed_settings(workdir):
    out, rows = _run_study(workdir, "test_accuracy", "accuracy")
    out = out / "figures"
    def value(stage, setting, quantity):
        return [row["value"] for row in rows
                if row["stage"] == stage and row["setting"].startswith(setting) and row["quantity"] == quantity]
    # maxiter = 2 cannot converge a sheared step: all 12 are kept and counted as
    # unconverged (step 0 is the scene's minimised initial configuration: converged)
    assert value("aqs", "maxiter=2", "n_unconverged") == ["12"]
    assert value("aqs", "dgamma=0.1", "n_unconverged") == ["0"]
    assert value("aqs", "scene", "n_unconverged") == ["0"]
    # every force-balance setting has a time per solution and a residual
    for setting in ("scene mu=inf", "scene mu=1", "method=cone,tol=1e-06 mu=inf"):
        assert float(value("forces", setting, "seconds_per_solution")[0]) > 0
    assert [row["setting"] for row in rows if row["stage"] == "sizes" and row["quantity"] == "job_seconds"] == ["32", "64"]
    table = (out / "accuracy.md").read_text()
    assert "maxiter=2" in table and "S = 4" in table


def test_editing_a_template_reruns_exactly_its_jobs(workdir, test_scene_run):
    template = workdir / "lammps_inputs/aqs.lmp"
    template.write_text(template.read_text() + "\n# edited by a user\n")
    r = snakemake(workdir, "-n", "--configfile", "workflow/scenes/test.yaml")
    counts = job_counts(r.stdout)
    assert counts.get("lammps_aqs") == 3 and "lammps_init" not in counts


def test_one_density_point_by_its_target(workdir, test_scene_run):
    target = "results/test/3d/N64/phi0.600/seed1/network.h5"
    r = snakemake(workdir, target, "-n", "--configfile", "workflow/scenes/test.yaml")
    assert r.returncode == 0, r.stderr[-2000:]
    assert job_counts(r.stdout) == {"lammps_init": 1, "lammps_aqs": 1, "import_network": 1}


def test_run_variant_reuses_the_stages_it_does_not_change(workdir, test_scene_run):
    target = "results/test@dgamma=0.1,overlap_min=1e-6,method=cone/3d/N64/phi0.620/seed1/forces_muinf.h5"
    r = snakemake(workdir, target, "-n", "-p", "--configfile", "workflow/scenes/test.yaml")
    assert r.returncode == 0, r.stderr[-2000:]
    # the scene's initial configuration is shared; AQS runs once for the dgamma variant
    assert job_counts(r.stdout) == {"lammps_aqs": 1, "import_network": 1, "forces": 1}
    assert "results/test@dgamma=0.1/3d/N64/phi0.620/seed1/aqs/steps.txt" in r.stdout
    assert "-var dgamma 0.1 " in r.stdout
    assert "--overlap-min 1e-06" in r.stdout and "--method cone" in r.stdout
    r = snakemake(workdir, "results/test@dgamma=0.1/3d/N64/phi0.620/seed1/forces_muinf.h5", "-n",
                  "--configfile", "workflow/scenes/test.yaml")
    assert job_counts(r.stdout) == {"lammps_aqs": 1, "import_network": 1, "forces": 1}
    r = snakemake(workdir, "results/test@colour=red/3d/N64/phi0.620/seed1/series.csv", "-n",
                  "--configfile", "workflow/scenes/test.yaml")
    assert r.returncode != 0 and "colour=red" in r.stdout + r.stderr


@pytest.mark.parametrize("scene", SCENES)
def test_dry_run_lists_only_what_the_scene_needs(workdir, scene):
    cfg = yaml.safe_load((ROOT / f"workflow/scenes/{scene}.yaml").read_text())
    scene_file = f"workflow/scenes/{scene}.yaml"
    if scene == "paper":
        # the same scene with 3 seeds per system: every rule and key of it, and a DAG of
        # ~100 jobs instead of 24 829 (38 s to build; its size is in docs/running.md)
        for s in cfg["systems"].values():
            for size in [s, *s.get("sizes", [])]:
                size["seeds"] = min(size["seeds"], 3) if isinstance(size["seeds"], int) else size["seeds"][:3]
        scene_file = "workflow/scenes/paper_3_seeds.yaml"
        (workdir / scene_file).write_text(yaml.safe_dump(cfg))
    r = snakemake(workdir, "-n", "--configfile", scene_file, "--forceall")
    assert r.returncode == 0, r.stderr[-2000:]
    counts = job_counts(r.stdout)
    if "accuracy" in cfg:
        return _check_accuracy_counts(cfg, counts)
    if "protocol" in cfg:
        return _check_protocol_counts(cfg, counts)
    if "claims" in cfg["figures"] or any("sizes" in s for s in cfg["systems"].values()):
        return _check_design_counts(cfg, counts)
    n_runs = 0
    for dim, s in cfg["systems"].items():
        seeds = s["seeds"] if isinstance(s["seeds"], int) else len(s["seeds"])
        n_runs += len(s["phi"]) * seeds
    assert counts["lammps_init"] == counts["lammps_aqs"] == n_runs
    needs_network = "z_stress" in cfg["figures"] or "forces" in cfg or "rigidity" in cfg
    assert counts.get("import_network", 0) == (n_runs if needs_network else 0)
    for fig in FIGURE_NAMES:
        drawn = [d for d in cfg["systems"] if d in FIGURES[fig]["systems"]] if fig in cfg["figures"] else []
        expected = min(len(drawn), 1) if FIGURES[fig].get("once") else len(drawn)
        assert counts.get(f"figure_{fig}", 0) == expected, fig
    three = cfg["systems"].get("3d")
    n_3d = len(three["phi"]) * (three["seeds"] if isinstance(three["seeds"], int) else len(three["seeds"])) if three else 0
    ensembles = {"ensemble", "force_distributions", "stress_correlation"} & set(cfg["figures"])
    assert counts.get("forces_ensemble", 0) == (n_runs if ensembles else 0)
    assert counts.get("forces_method", 0) == (2 * n_3d if "methods" in cfg["figures"] else 0)
    for rule in ("lammps_dem", "import_dem", "forces_dem"):    # DEM only when asked for
        assert counts.get(rule, 0) == (n_runs if "dem" in cfg["figures"] else 0)
    backbones = n_runs * len(cfg["backbone"]["mu"]) if "backbone" in cfg["figures"] else 0
    assert counts.get("backbone", 0) == backbones      # only the backbone figure asks for them
    if "forces" in cfg:
        assert counts["forces"] == n_runs * len(cfg["forces"]["mu"])
    else:
        assert "forces" not in counts                  # no force balance unless asked for
    two = cfg["systems"].get("2d")
    if "rigidity" in cfg and two:
        seeds = two["seeds"] if isinstance(two["seeds"], int) else len(two["seeds"])
        assert counts["rigidity"] == len(two["phi"]) * seeds
        assert counts["percolation"] == len(two["phi"])
    else:
        assert "rigidity" not in counts and "percolation" not in counts
    for dim in ("2d", "3d"):
        assert (f"/{dim}/" in r.stdout) == (dim in cfg["systems"])


def _seed_count(seeds):
    return seeds if isinstance(seeds, int) else len(seeds)


def _section_seeds(cfg, section, dim):
    """How many seeds of system ``dim`` an analysis section runs on."""
    have = _seed_count(cfg["systems"][dim]["seeds"])
    want = (cfg.get(section) or {}).get("seeds")
    if isinstance(want, dict):
        want = want.get(dim)
    return have if want is None else min(have, _seed_count(want))


def _size_seeds(size, section):
    """How many seeds of a further size an analysis runs on (its own count, default all)."""
    want = size.get(section)
    have = _seed_count(size["seeds"])
    return have if want is None else min(have, _seed_count(want))


def _check_design_counts(cfg, counts):
    """A scene with per-analysis sample counts or further sizes (claims, paper, finite_size): every run of
    every size is simulated and has a strain series; each analysis runs on its section's
    seeds at the system's N and on the size's own count at a further size; the
    figure-only analyses (ensembles, the paper's methods, DEM) at the system's N."""
    systems = cfg["systems"]
    phis = {d: len(s["phi"]) for d, s in systems.items()}
    main = {d: phis[d] * _seed_count(s["seeds"]) for d, s in systems.items()}
    sizes = {d: phis[d] * sum(_seed_count(x["seeds"]) for x in s.get("sizes", [])) for d, s in systems.items()}
    n_runs = sum(main.values()) + sum(sizes.values())
    # a size with keep_networks: false imports through the rule whose output is temporary
    transient = sum(phis[d] * sum(_seed_count(x["seeds"]) for x in s.get("sizes", [])
                                  if not x.get("keep_networks", True)) for d, s in systems.items())
    assert counts.get("import_network_transient", 0) == transient
    imports = counts.get("import_network", 0) + counts.get("import_network_transient", 0)
    assert counts["lammps_init"] == counts["lammps_aqs"] == imports == n_runs
    assert counts["strain_series"] == n_runs

    def at(section, dims=systems):
        return sum(phis[d] * _section_seeds(cfg, section, d) for d in dims)

    def at_sizes(section, d):
        return phis[d] * sum(_size_seeds(x, section) for x in systems[d].get("sizes", []))

    def n_mu(d):       # a system may solve a subset of forces.mu (systems.<dim>.forces.mu)
        return len(systems[d].get("forces", {}).get("mu", cfg["forces"]["mu"])) if "forces" in cfg else 0
    assert counts.get("forces", 0) == sum(n_mu(d) * (at("forces", [d]) + at_sizes("forces", d)) for d in systems)
    ensembles = {"ensemble", "force_distributions", "stress_correlation"} & set(cfg["figures"])
    assert counts.get("forces_ensemble", 0) == (at("ensemble") if ensembles else 0)
    assert counts.get("lammps_dem", 0) == (at("dem") if "dem" in cfg["figures"] else 0)
    assert counts.get("lammps_dem_shear", 0) == (at("dem_shear") if "dem_shear" in cfg["figures"] else 0)
    assert counts.get("forces_method", 0) == (2 * at("methods", ["3d"]) if "methods" in cfg["figures"] else 0)
    if "2d" not in systems or "rigidity" not in cfg:        # no pebble game asked for: none runs
        assert "rigidity" not in counts and "percolation" not in counts
    else:
        two = systems["2d"]
        assert counts["rigidity"] == phis["2d"] * _section_seeds(cfg, "rigidity", "2d") + at_sizes("rigidity", "2d")
        percolating = 1 + sum(_size_seeds(x, "rigidity") > 0 for x in two.get("sizes", []))
        assert counts["percolation"] == phis["2d"] * percolating
    for fig in cfg["figures"]:               # (the claims table also asks for figure tables it reads)
        drawn = [d for d in systems if d in FIGURES[fig]["systems"]]
        assert counts.get(f"figure_{fig}", 0) == (min(len(drawn), 1) if FIGURES[fig].get("once") else len(drawn)), fig


def _check_accuracy_counts(cfg, counts):
    """The accuracy scene: each sweep entry is one variant of every 3D run, each size one
    set of 2D runs; stages a variant does not change are not rerun."""
    acc, three, two = cfg["accuracy"], cfg["systems"]["3d"], cfg["systems"]["2d"]
    n3 = len(three["phi"]) * len(three["seeds"])
    n2 = len(two["phi"]) * len(two["seeds"])
    n_aqs, n_con, n_for = len(acc["aqs"]), len(acc["contacts"]), len(acc["forces"])
    n_mu = len(cfg["forces"]["mu"])
    assert counts["lammps_init"] == n3 + len(acc["sizes"]) * n2           # variants share them
    assert counts["lammps_aqs"] == n3 * (1 + n_aqs) + len(acc["sizes"]) * n2
    assert counts["import_network"] == n3 * (1 + n_aqs + n_con) + len(acc["sizes"]) * n2
    # mu = inf on every 3D variant, every mu on the scene and the force variants, and in
    # 2D every mu at the scene's own N and mu = inf at the other sizes
    assert counts["forces"] == (n3 * (n_mu + n_aqs + n_con + n_for * n_mu)
                                + n2 * n_mu + (len(acc["sizes"]) - 1) * n2)
    assert counts["forces_ensemble"] == n3
    assert counts["rigidity"] == len(acc["sizes"]) * n2
    assert counts["percolation"] == len(acc["sizes"]) * len(two["phi"])
    assert counts["figure_accuracy"] == 1 and "lammps_dem" not in counts


STAGE_OF = {"init": "init", "insertion": "init", "temperature": "init", "compress_steps": "init", "hold_steps": "init",
            "phi_start": "init", "dgamma": "aqs", "ftol": "aqs", "epp_tol": "aqs",
            "min_style": "aqs", "gap": "contacts", "overlap_min": "contacts", "every": "forces"}


def _check_protocol_counts(cfg, counts):
    """The protocol scene: each setting is a variant of every run of its systems; a stage
    runs once per distinct set of the keys of it and the stages before it."""
    order = ("init", "aqs", "contacts", "forces")
    systems = cfg["systems"]
    n_runs = {d: len(s["phi"]) * (s["seeds"] if isinstance(s["seeds"], int) else len(s["seeds"]))
              for d, s in systems.items()}
    distinct = {stage: set() for stage in order}
    for entry in [{}] + cfg["protocol"]["settings"]:
        entry = dict(entry)
        dims = entry.pop("dims", list(systems))
        for dim in dims:
            for k, stage in enumerate(order):
                kept = tuple(sorted((key, v) for key, v in entry.items() if STAGE_OF[key] in order[:k + 1]))
                distinct[stage].add((dim, kept))
    def jobs(stage):
        return sum(n_runs[dim] for dim, _ in distinct[stage])
    large = cfg["protocol"].get("large")
    n_large = len(large["phi"]) * len(large["seeds"]) if large else 0
    assert counts["lammps_init"] == jobs("init") + n_large
    assert counts["lammps_aqs"] == jobs("aqs") + n_large
    assert counts["import_network"] == counts["strain_series"] == jobs("contacts") + n_large
    # mu = inf on every setting, the other mu on the scene's own runs
    n_scene = sum(n_runs.values())
    assert counts["forces"] == jobs("forces") + n_scene * (len(cfg["forces"]["mu"]) - 1) + n_large
    assert counts["figure_protocol"] == 1 and "lammps_dem" not in counts and "rigidity" not in counts


def test_protocol_study_end_to_end(workdir):
    """The tiny protocol study: figure and tables; a gap variant re-imports the same AQS
    dumps (its contacts contain the h_c = 0 ones), the quench variant has its own
    initial state; the table has a row per setting, system and density."""
    out, rows = _run_study(workdir, "test_protocol", "protocol")
    assert sorted((row["setting"], row["dim"]) for row in rows) == sorted(
        [("scene", "3"), ("scene", "2"), ("gap=0", "3"), ("gap=0", "2"), ("init=quench", "3")])
    for row in rows:
        assert int(row["n_found"]) + int(row["n_from_start"]) + int(row["n_never"]) == int(row["n_seeds"])
        assert float(row["seconds_per_run"]) > 0
        assert 0 <= float(row["solved_steady"]) <= 1
    run = "3d/N64/phi0.600/seed1/network.h5"
    wide, narrow = read_network(out.parent / f"test_protocol/{run}"), read_network(out.parent / f"test_protocol@gap=0/{run}")
    assert wide.attrs["contact_rule"] == "gap" and wide.attrs["contact_gap"] == 1e-4
    assert narrow.attrs["contact_gap"] == 0.0 and wide.attrs["init_protocol"] == "fluid"
    assert not (out.parent / "test_protocol@gap=0/3d/N64/phi0.600/seed1/init.data").exists()
    for fw, fn in zip(wide.frames, narrow.frames):
        np.testing.assert_array_equal(fw.position, fn.position)        # the same AQS run
        assert {tuple(c) for c in fn.contacts} <= {tuple(c) for c in fw.contacts}
    quench = (out.parent / "test_protocol@init=quench/3d/N64/phi0.600/seed1/init.data").read_text()
    assert quench != (out / "3d/N64/phi0.600/seed1/init.data").read_text()
    assert "| init=quench | 3D | 0.600 |" in (out / "figures/protocol.md").read_text()


def test_slurm_profile_groups_short_jobs_and_a_local_run_does_not(workdir):
    """The SLURM profile's groups (profiles/slurm/config.yaml): initial state + AQS per
    run, the analysis chain 5 runs at a time, the DEM tails 20 and 100 at a time; the
    local default profile runs every job on its own."""
    args = ("-n", "--forceall", "--configfile", "workflow/scenes/test.yaml")
    r = snakemake(workdir, "--workflow-profile", "slurm", *args)
    assert r.returncode == 0, r.stderr[-2000:]
    counts = job_counts(r.stdout)
    groups = {name: len(re.findall(rf"Group job {name} \(", r.stdout)) for name in ("aqs", "run", "dem", "dem_shear")}
    runs = counts["import_network"]
    assert groups == {"aqs": counts["lammps_aqs"], "run": -(-runs // 5),
                      "dem": -(-counts["import_dem"] // 20), "dem_shear": -(-counts["dem_shear_series"] // 100)}
    single = len(re.findall(r"^(?:local)?rule (\w+):", r.stdout, re.M))
    profile = yaml.safe_load((workdir / "profiles/slurm/config.yaml").read_text())
    grouped = [g.split("=")[0] for g in profile["groups"]]
    assert single == sum(counts.values()) - sum(counts.get(rule, 0) for rule in grouped)
    local = snakemake(workdir, *args)
    assert "Group job" not in local.stdout and "profiles/default" in local.stderr


def test_density_override_and_dims(workdir):
    r = snakemake(workdir, "-n", "--forceall", "--config", "phi=[0.600]", "dims=[3d]")
    assert r.returncode == 0, r.stderr[-2000:]
    assert "phi0.600" in r.stdout and "/2d/" not in r.stdout
    assert job_counts(r.stdout)["lammps_aqs"] == 2          # default scene: 2 seeds


@pytest.mark.parametrize("override, named", [("bogus=1", "bogus"),
                                             ("aqs={'dgamma': -1}", "dgamma")])
def test_bad_config_stops_with_a_message_naming_it(workdir, override, named):
    r = snakemake(workdir, "-n", "--config", override)
    assert r.returncode != 0
    assert named in r.stderr + r.stdout


@pytest.mark.parametrize("contacts, named", [("{gap: .nan}", "contacts.gap = nan"),
                                             ("{gap: .inf}", "contacts.gap = inf"),
                                             ("{gap: 1.0e-5, overlap_min: 0.0}", "both gap and overlap_min")])
def test_a_scene_with_a_contact_rule_it_cannot_have_is_refused_before_any_job(workdir, contacts, named):
    """NaN passes JSON Schema's minimum (every comparison with it is false) and two contact
    rules would silently use the gap: both refused at validation, naming the key."""
    scene = yaml.safe_load((workdir / "workflow/scenes/test.yaml").read_text())
    scene.update(scene="badcontacts", contacts=yaml.safe_load(contacts))
    _assert_refused(workdir, scene, named)


def _assert_refused(workdir, scene, named):
    """The scene (a dict, written as <its name>.yaml) stops its dry run with a message
    containing ``named``, and nothing is written under results/<its name>."""
    path = workdir / f"{scene['scene']}.yaml"
    path.write_text(yaml.safe_dump(scene))
    r = snakemake(workdir, "-n", "--configfile", path)
    assert r.returncode != 0 and named in r.stderr + r.stdout, (r.stderr + r.stdout)[-2000:]
    assert not (workdir / f"results/{scene['scene']}").exists()


def test_a_valid_scene_validates_without_a_schema_warning(workdir):
    """The schema's draft is the one Snakemake's validator uses, so a real warning is seen."""
    r = snakemake(workdir, "-n", "--configfile", "workflow/scenes/test.yaml")
    assert r.returncode == 0, r.stderr[-2000:]
    assert "No validator found" not in r.stderr + r.stdout


def _subset_scene(workdir, name="subset", **seeds):
    scene = yaml.safe_load((workdir / "workflow/scenes/test.yaml").read_text())
    scene["scene"] = name
    for section, value in seeds.items():
        scene.setdefault(section, {})["seeds"] = value
    path = workdir / f"{name}.yaml"
    path.write_text(yaml.safe_dump(scene))
    return path


SUBSET = dict(forces=1, backbone={"3d": [1]}, ensemble={"3d": [2]}, methods=1, dem={"3d": [2]},
              dem_shear=1)


def test_per_analysis_seeds_shrink_the_dag_to_the_runs_each_analysis_names(workdir):
    """The test scene has 3D seeds [1, 2] and 2D [1]; each analysis section's `seeds` keeps
    its jobs to those runs (the AQS runs and series stay on every seed)."""
    full = job_counts(snakemake(workdir, "-n", "--forceall", "--configfile", "workflow/scenes/test.yaml").stdout)
    r = snakemake(workdir, "-n", "--forceall", "--configfile", _subset_scene(workdir, **SUBSET))
    assert r.returncode == 0, r.stderr[-2000:]
    sub = job_counts(r.stdout)
    runs = {"3d": 2, "2d": 1}
    kept = {"forces": {"3d": 1, "2d": 1}, "backbone": {"3d": 1, "2d": 1}, "ensemble": {"3d": 1, "2d": 1},
            "methods": {"3d": 1}, "dem": {"3d": 1, "2d": 1}, "dem_shear": {"3d": 1, "2d": 1}}
    for rule, section, per_run in (("forces", "forces", 2), ("backbone", "backbone", 2),
                                   ("forces_ensemble", "ensemble", 1), ("forces_method", "methods", 2),
                                   ("lammps_dem", "dem", 1), ("lammps_dem_shear", "dem_shear", 1)):
        assert full[rule] == per_run * sum(runs[d] for d in kept[section]), rule
        assert sub[rule] == per_run * sum(kept[section].values()), rule
    for rule in ("lammps_aqs", "strain_series", "rigidity"):
        assert sub[rule] == full[rule]


def test_per_analysis_seeds_run_end_to_end_and_each_figure_counts_its_own_runs(workdir):
    r = snakemake(workdir, "--cores", "2", "--configfile", _subset_scene(workdir, "subsetrun", **SUBSET))
    assert r.returncode == 0, r.stderr[-3000:]
    with open(workdir / "results/subsetrun/figures/phase_diagram_3d.csv") as fh:
        rows = {row["threshold"]: row for row in csv.DictReader(fh)}
    counts = {k.split(",")[0].split(" =")[0]: sum(int(row[c]) for c in ("n_found", "n_from_start", "n_never"))
              for k, row in rows.items()}
    assert counts == {"Z": 2, "BCM jamming": 1, "DEM jamming": 1}, counts


@pytest.mark.parametrize("seeds, named", [({"ensemble": [2]}, "not among the 2d system's seeds"),
                                          ({"forces": 1, "backbone": 2}, "backbone.seeds must be among forces.seeds")])
def test_per_analysis_seeds_that_a_system_lacks_are_refused(workdir, seeds, named):
    r = snakemake(workdir, "-n", "--configfile", _subset_scene(workdir, "badseeds", **seeds))
    assert r.returncode != 0 and named in r.stderr + r.stdout, (r.stderr + r.stdout)[-2000:]


@pytest.mark.parametrize("size_seeds, named", [({"forces": [7]}, "seeds [7] are not among that size's seeds"),
                                               ({"rigidity": -1}, "rigidity")])
def test_a_further_size_with_analysis_seeds_it_lacks_is_refused(workdir, size_seeds, named):
    """A further size's own analysis counts (systems.<dim>.sizes[].forces / .rigidity)
    name its seeds: one it does not have, or a negative count, stops before any job."""
    scene = yaml.safe_load((workdir / "workflow/scenes/test_claims.yaml").read_text())
    scene["scene"] = "badsizeseeds"
    scene["systems"]["2d"]["sizes"][0].update(size_seeds)
    _assert_refused(workdir, scene, named)


def test_a_system_solves_only_its_own_friction_coefficients(workdir):
    """systems.3d.forces.mu = [inf]: no 3D force balance at mu = 1 (and no figure asks for
    it), 2D keeps both; a coefficient outside forces.mu is refused, naming the system."""
    scene = yaml.safe_load((workdir / "workflow/scenes/test.yaml").read_text())
    scene["scene"] = "ownmu"
    scene["systems"]["3d"]["forces"] = {"mu": [float("inf")]}
    scene["backbone"]["mu"] = [float("inf")]           # (the backbone figure compares with BCM)
    path = workdir / "ownmu.yaml"
    path.write_text(yaml.safe_dump(scene))
    r = snakemake(workdir, "-n", "--forceall", "--configfile", path)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "/3d/" in r.stdout and not re.search(r"3d/N\d+/phi[\d.]+/seed\d+/forces_mu1\.h5", r.stdout)
    assert re.search(r"3d/N\d+/phi[\d.]+/seed\d+/forces_muinf\.h5", r.stdout)
    assert re.search(r"2d/N\d+/phi[\d.]+/seed\d+/forces_mu1\.h5", r.stdout)
    _assert_refused(workdir, {**scene, "scene": "ownmu_bad", "systems": {
        **scene["systems"], "3d": {**scene["systems"]["3d"], "forces": {"mu": [0.5]}}}},
        "systems.3d.forces.mu has ['0.5'], not in forces.mu")
    _assert_refused(workdir, {**scene, "scene": "ownmu_backbone", "backbone": {**scene["backbone"], "mu": [float("inf"), 1.0]}},
                    "each must be in the 3d system's forces.mu ['inf']")   # the backbone figure compares with BCM


def test_a_system_makes_its_initial_states_with_its_own_init_keys(workdir):
    """systems.2d.init over the scene's fluid protocol: the 2D initial states run with the
    O(N) insertion and their own compression, the 3D ones with the scene's; a value the
    schema does not know is refused."""
    scene = yaml.safe_load((workdir / "workflow/scenes/test.yaml").read_text())
    scene["scene"] = "owninit"
    scene["init"] = {"protocol": "fluid", "phi_start": {"3d": 0.25, "2d": 0.4}, "compress_steps": 4000,
                     "hold_steps": 400}
    scene["systems"]["2d"]["init"] = {"insertion": "relax", "compress_steps": 2000}
    path = workdir / "owninit.yaml"
    path.write_text(yaml.safe_dump(scene))
    r = snakemake(workdir, "-n", "-p", "--forceall", "--configfile", path)
    assert r.returncode == 0, r.stderr[-2000:]
    inits = [line for line in r.stdout.splitlines() if "init_fluid.lmp" in line and "-var N" in line]
    two = [line for line in inits if "-var dim 2" in line]
    three = [line for line in inits if "-var dim 3" in line]
    assert two and three and len(two) + len(three) == len(inits)
    assert all("-var insertion relax" in x and "-var compress_steps 2000 -var hold_steps 400" in x for x in two)
    assert all("-var insertion rsa" in x and "-var compress_steps 4000 -var hold_steps 400" in x for x in three)
    bad = {**scene, "scene": "owninit_bad",
           "systems": {**scene["systems"], "2d": {**scene["systems"]["2d"], "init": {"insertion": "grid"}}}}
    _assert_refused(workdir, bad, "grid")


def test_one_compression_per_seed_feeds_every_density_of_its_seed(workdir):
    """init.compression: per_seed: one compression job per seed and size, through the
    system's densities in ascending order to the densest; each run's initial state holds
    its own density's snapshot of its own seed (and only that); the real jobs of one seed
    write the snapshots and an initial state at the density asked; a run at a density the
    compression does not pass is refused, naming the densities."""
    scene = yaml.safe_load((workdir / "workflow/scenes/test.yaml").read_text())
    scene["scene"] = "perseed"
    scene["init"] = {"protocol": "fluid", "phi_start": {"3d": 0.25, "2d": 0.4}, "compress_steps": 3000,
                     "hold_steps": 300, "compression": "per_seed"}
    scene["systems"]["3d"]["phi"] = [0.62, 0.58]
    path = workdir / "perseed.yaml"
    path.write_text(yaml.safe_dump(scene))
    r = snakemake(workdir, "-n", "-p", "--forceall", "--configfile", path)
    assert r.returncode == 0, r.stderr[-2000:]
    lines = r.stdout.splitlines()
    series = [x for x in lines if "-var mode series" in x]
    holds = [x for x in lines if "-var mode hold" in x]
    assert len(series) == 2 + 1                      # 3D seeds 1, 2; 2D seed 1
    three = [x for x in series if "-var dim 3" in x]
    assert all("-var snapshots 0.580 0.620 -var N 64 -var phi 0.620" in x for x in three), three
    assert len(holds) == 2 * 2 + 1
    for x in holds:
        dim, N, phi, seed = re.search(r"results/perseed/(\dd)/N(\d+)/phi([\d.]+)/seed(\d+)/init\.data", x).groups()
        assert (f"-var from_snapshot results/perseed/{dim}/N{N}/compression/seed{seed}/phi{phi}.data"
                in x), x
    r = snakemake(workdir, "--cores", "1", "results/perseed/3d/N64/phi0.580/seed2/init.data",
                  "--configfile", path)
    assert r.returncode == 0, r.stderr[-3000:]
    snapshots = sorted(p.name for p in (workdir / "results/perseed/3d/N64/compression/seed2").glob("*.data"))
    assert snapshots == ["phi0.580.data", "phi0.620.data"]
    data = (workdir / "results/perseed/3d/N64/phi0.580/seed2/init.data").read_text()
    lo, hi = map(float, re.search(r"(\S+) (\S+) xlo xhi", data).groups())
    assert 64 * np.pi / 6 / (hi - lo) ** 3 == pytest.approx(0.58, rel=1e-12)
    r = snakemake(workdir, "-n", "results/perseed/3d/N64/phi0.600/seed1/init.data", "--configfile", path)
    out = r.stderr + r.stdout
    assert r.returncode != 0 and "phi = 0.600 is not among the 3d system's densities ['0.580', '0.620']" in out, \
        out[-2000:]


def test_a_force_method_outside_the_registry_is_refused_naming_the_registry(workdir):
    scene = yaml.safe_load((workdir / "workflow/scenes/test.yaml").read_text())
    scene["scene"] = "badmethod"
    scene["forces"]["method"] = "simplex"
    path = workdir / "badmethod.yaml"
    path.write_text(yaml.safe_dump(scene))
    r = snakemake(workdir, "-n", "--configfile", path)
    out = r.stderr + r.stdout
    assert r.returncode != 0 and "forces.method = 'simplex'" in out and "dual, cone, cvxpy" in out, out[-2000:]


@pytest.mark.parametrize("name", FIGURE_NAMES)
def test_every_figure_of_the_table_has_its_rule_script_and_caption(name):
    """workflow/figures.yaml is the one list of figures: each has a rule figure_<name>, a
    script figure_<name>.py and a caption workflow/report/<name>.rst (valid RST: the
    report test builds them)."""
    rules = "".join(p.read_text() for p in (ROOT / "workflow/rules").glob("*.smk"))
    assert f"\nrule figure_{name}:" in rules
    assert f'"../scripts/figure_{name}.py"' in rules
    assert (ROOT / f"workflow/scripts/figure_{name}.py").exists()
    assert (ROOT / f"workflow/report/{name}.rst").exists()
    entry = FIGURES[name]
    optional = {"once", "targets", "needs_systems", "needs_mu", "mu_checks", "per_system"}
    assert {"systems", "needs", "shows"} <= set(entry) <= {"systems", "needs", "shows"} | optional
    assert set(entry["systems"]) <= {"2d", "3d"} and set(entry.get("needs_systems", [])) <= {"2d", "3d"}
    assert bool(entry.get("once")) == ("targets" in entry)        # a figure of the whole scene names its files
    assert set(entry.get("needs_mu", {})) <= {"forces", "backbone"} and set(entry.get("mu_checks", [])) <= {"backbone_in_forces"}


def test_a_figure_outside_the_table_is_refused_naming_the_table(workdir):
    r = snakemake(workdir, "-n", "--configfile", "workflow/scenes/test.yaml", "--config", "figures=[z_stres]")
    out = r.stderr + r.stdout
    assert r.returncode != 0 and "figures ['z_stres']" in out and "workflow/figures.yaml" in out, out[-2000:]


def test_aqs_dumps_marked_temporary_are_deleted_once_imported(workdir):
    """storage.keep_aqs_dumps: false: the network file is made and the dumps it was made
    from are gone (steps.txt, small, stays); the default keeps them."""
    scene = yaml.safe_load((workdir / "workflow/scenes/test.yaml").read_text())
    scene.update(scene="nodumps", figures=[], storage={"keep_aqs_dumps": False})
    path = workdir / "nodumps.yaml"
    path.write_text(yaml.safe_dump(scene))
    target = "results/nodumps/2d/N64/phi0.820/seed1/series.csv"
    r = snakemake(workdir, "--cores", "2", target, "--configfile", path)
    run = workdir / target.rsplit("/", 1)[0]
    assert r.returncode == 0, r.stderr[-2000:]
    assert (run / "network.h5").exists() and (run / "aqs/steps.txt").exists()
    assert not (run / "aqs/atoms.dump").exists() and not (run / "aqs/contacts.dump").exists()
