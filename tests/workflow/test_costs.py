"""The cost model (workflow/costs.py) and the per-job requests the SLURM profile makes."""

import copy
import math
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "workflow"))
import costs  # noqa: E402
import scene as scene_model  # noqa: E402

SCENE = {"scene": "costs", "figures": [], "lammps": {"mpi_ranks": 1},
         "aqs": {"dgamma": 0.01, "gamma_max": 1.0, "min_style": "cg", "ftol": 1e-12, "epp_tol": 0.0, "maxiter": 1000},
         "systems": {"3d": {"N": 100, "phi": [0.6], "seeds": 1}},
         "forces": {"mu": [float("inf")], "every": 10, "solutions": 2}}


def resolved(config):
    """The Scene of a scene mapping (resolved on a copy: the schema's defaults fill it in)."""
    return scene_model.resolve(copy.deepcopy(config))
TABLE = {"aqs": {"3d": {"N_ref": 100, "jobs": 3, "exponent": 1.5, "exponent_measured": True,
                        "seconds_per_unit": {0.55: 1.0, 0.61: 4.0}, "mem_mb": [50.0, 0.5]}}}


def test_units_count_the_work_of_a_job():
    assert costs.units(resolved(SCENE), "aqs", "3d") == 101                  # strain steps 0 ... 1.0
    assert costs.units(resolved(SCENE), "forces_muinf", "3d") == 11 * 2      # every 10th frame, 2 solutions
    assert costs.n_selected(101, 10) == 11 and costs.n_selected(101, 30) == 5   # + the last frame
    own = {**SCENE, "systems": {"3d": {**SCENE["systems"]["3d"], "forces": {"every": 50}}}}
    assert costs.units(resolved(own), "forces_muinf", "3d") == 3 * 2          # the system's own every: 0, 50, 100
    fluid = {**SCENE, "init": {"protocol": "fluid", "compress_steps": 25000, "hold_steps": 5000}}
    assert costs.units(resolved(fluid), "init", "3d") == 30000 and costs.units(resolved(SCENE), "init", "3d") == 1


def test_one_compression_per_seed_is_priced_apart_from_each_runs_hold(tmp_path):
    """init.compression: per_seed: the compression job's units are the compression's MD
    steps, each run's initial state its hold's; until a compression is measured it is
    priced per step as the initial state; a finished scene's compression benchmarks are
    read at the densest run of their size, and measured as their own stage."""
    fluid = {**SCENE, "systems": {"3d": {"N": 100, "phi": [0.58, 0.6], "seeds": 1}},
             "init": {"protocol": "fluid", "compress_steps": 25000, "hold_steps": 5000}}
    per_seed = {**fluid, "init": {**fluid["init"], "compression": "per_seed"}}
    assert costs.units(resolved(fluid), "compress", "3d") is None
    assert costs.units(resolved(per_seed), "compress", "3d") == 25000
    assert costs.units(resolved(per_seed), "init", "3d") == 5000
    init = {"init": {"3d": {"N_ref": 100, "jobs": 1, "exponent": 1.0, "exponent_measured": False,
                            "seconds_per_unit": {0.6: 1e-3}, "mem_mb": [50.0, 0.5]}}}
    assert costs.CostModel(init).seconds("compress", "3d", 100, 0.6, 25000) == pytest.approx(25.0)
    for phi in ("0.580", "0.600"):
        d = tmp_path / f"3d/N100/phi{phi}/seed1/benchmarks"
        d.mkdir(parents=True)
        (d / "init.tsv").write_text("s\th:m:s\tmax_rss\n" "10.0\t0:00:10\t60.0\n")
    d = tmp_path / "3d/N100/compression/benchmarks"
    d.mkdir(parents=True)
    (d / "seed1.tsv").write_text("s\th:m:s\tmax_rss\n" "50.0\t0:00:50\t70.0\n")
    assert ("compress", "3d", 100, 0.6, 50.0, 70.0) in costs.benchmark_rows(tmp_path)
    table = costs.measure(tmp_path, resolved(per_seed))
    assert table["compress"]["3d"]["seconds_per_unit"] == {0.6: pytest.approx(50.0 / 25000)}
    assert table["init"]["3d"]["seconds_per_unit"] == {0.58: pytest.approx(10.0 / 5000), 0.6: pytest.approx(2e-3)}


def test_seconds_scale_with_the_exponent_and_take_the_density_at_or_above():
    model = costs.CostModel(TABLE)
    assert model.seconds("aqs", "3d", 100, 0.55, 10) == pytest.approx(10.0)
    assert model.seconds("aqs", "3d", 100, 0.58, 10) == pytest.approx(40.0)      # the denser one
    assert model.seconds("aqs", "3d", 100, 0.63, 10) == pytest.approx(40.0)      # the densest
    assert model.seconds("aqs", "3d", 400, 0.55, 10) == pytest.approx(10.0 * 4 ** 1.5)
    assert model.seconds("aqs", "2d", 100, 0.55, 10) is None                    # not measured
    assert model.mem_mb("aqs", "3d", 1000) == pytest.approx(550.0)


def test_requests_have_a_floor_a_safety_factor_and_double_at_each_retry():
    model = costs.CostModel(TABLE)
    scene = {**SCENE, "systems": {"3d": {"N": 100000, "phi": [0.6], "seeds": 1}}}
    secs = model.seconds("aqs", "3d", 100000, 0.6, 101)
    r1, m1 = costs.request(model, resolved(scene), "aqs", "3d", 100000, 0.6, attempt=1)
    r2, _ = costs.request(model, resolved(scene), "aqs", "3d", 100000, 0.6, attempt=2)
    assert r1 == math.ceil(costs.RUNTIME_SAFETY * secs / 60) and r2 == math.ceil(2 * costs.RUNTIME_SAFETY * secs / 60)
    assert m1 == math.ceil(costs.MEMORY_SAFETY * (50 + 0.5 * 100000))
    small = costs.request(model, resolved({**SCENE, "aqs": {**SCENE["aqs"], "dgamma": 0.05, "gamma_max": 0.05}}),
                          "aqs", "3d", 10, 0.55)
    assert small == (costs.MIN_RUNTIME_MIN, costs.MIN_MEM_MB)


def test_measure_fits_the_exponent_between_two_sizes(tmp_path):
    """Benchmark files of a 2-size scene: the exponent is the measured ratio, the memory a
    line through both sizes' peaks."""
    scene = {**SCENE, "systems": {"3d": {"N": 800, "phi": [0.6], "seeds": 1, "sizes": [{"N": 100, "seeds": 1}]}}}
    for N, secs, rss in ((100, 10.1, 60.0), (800, 80.8 * 2, 410.0)):
        d = tmp_path / f"3d/N{N}/phi0.600/seed1/benchmarks"
        d.mkdir(parents=True)
        (d / "aqs.tsv").write_text("s\th:m:s\tmax_rss\n" f"{secs}\t0:00:10\t{rss}\n")
    entry = costs.measure(tmp_path, resolved(scene))["aqs"]["3d"]
    assert entry["N_ref"] == 800 and entry["exponent_measured"]
    assert entry["exponent"] == pytest.approx(math.log(16) / math.log(8), abs=1e-3)
    assert entry["mem_mb"] == pytest.approx([10.0, 0.5])
    assert entry["seconds_per_unit"] == {0.6: pytest.approx(161.6 / 101)}


def test_exponents_of_a_size_series_replace_the_defaults_of_a_one_size_table(tmp_path):
    """A one-size scene (the table's per-density times) and a size series at one density
    (its exponent): the table keeps the first's times and takes the second's exponent,
    marked measured, with the sizes it came from."""
    def bench(root, N, phi, secs):
        d = root / f"3d/N{N}/phi{phi:.3f}/seed1/benchmarks"
        d.mkdir(parents=True)
        (d / "aqs.tsv").write_text("s\th:m:s\tmax_rss\n" f"{secs}\t0:00:10\t50\n")
    one = {**SCENE, "systems": {"3d": {"N": 100, "phi": [0.55, 0.6], "seeds": 1}}}
    bench(tmp_path / "one", 100, 0.55, 10.1)
    bench(tmp_path / "one", 100, 0.6, 20.2)
    series = {**SCENE, "systems": {"3d": {"N": 100, "phi": [0.6], "seeds": 1, "sizes": [{"N": 10000, "seeds": 1}]}}}
    bench(tmp_path / "series", 100, 0.6, 30.3)
    bench(tmp_path / "series", 10000, 0.6, 30.3 * 100 ** 1.25)
    exps = costs.size_exponents(tmp_path / "series", resolved(series))
    assert exps[("aqs", "3d")][:3] == (pytest.approx(1.25, abs=1e-3), 100, 10000)
    entry = costs.measure(tmp_path / "one", resolved(one), exps)["aqs"]["3d"]
    assert entry["exponent"] == pytest.approx(1.25, abs=1e-3) and entry["exponent_measured"]
    assert entry["exponent_sizes"] == [100, 10000] and entry["N_ref"] == 100
    assert entry["mem_mb"] == pytest.approx([50.0, 0.0])      # the same 50 MB at both sizes
    assert entry["seconds_per_unit"] == {0.55: pytest.approx(0.1), 0.6: pytest.approx(0.2)}
    assert costs.measure(tmp_path / "one", resolved(one))["aqs"]["3d"]["exponent_measured"] is False


def test_rescale_measures_the_exponent_against_a_larger_run_of_a_variant(tmp_path):
    """A table measured at N_ref = 100 and a run at N = 10^4 in a variant's directory
    (gamma_max 0.5 over the scene's 1.0 and the system's own aqs keys): the exponent is the
    ratio per unit of the variant's work (51 steps, not 101), the memory line goes through
    the table's m(N_ref) and the run's peak, and what the run did not measure is kept."""
    table = {"aqs": {"2d": {"N_ref": 100, "jobs": 4, "exponent": 1.0, "exponent_measured": False,
                            "seconds_per_unit": {0.6: 0.2}, "mem_mb": [50.0, 0.5]}},
             "rigidity": {"2d": {"N_ref": 100, "jobs": 4, "exponent": 1.1, "exponent_measured": False,
                                 "seconds_per_unit": {0.6: 0.1}, "mem_mb": [10.0, 0.1]}}}
    scene = {**SCENE, "systems": {"2d": {"N": 100, "phi": [0.6], "seeds": 1, "aqs": {"dgamma": 0.01},
                                         "sizes": [{"N": 10000, "seeds": 1}]}}}
    run = tmp_path / "fs@gamma_max=0.5"
    assert costs.units(costs.scene_of_run(resolved(scene), run), "aqs", "2d") == 51
    for N, secs, rss in ((100, 1e6, 1e6), (10000, 0.2 * 51 * 100 ** 1.25, 5050.0)):   # N_ref: ignored
        d = run / f"2d/N{N}/phi0.600/seed1/benchmarks"
        d.mkdir(parents=True)
        (d / "aqs.tsv").write_text("s\th:m:s\tmax_rss\n" f"{secs}\t0:00:10\t{rss}\n")
    new, changed = costs.rescale(table, [(run, resolved(scene))])
    assert changed == {("aqs", "2d"): (1.0, pytest.approx(1.25, abs=1e-3), 10000)}
    aqs = new["aqs"]["2d"]
    assert aqs["exponent_measured"] and aqs["exponent_sizes"] == [100, 10000]
    assert aqs["seconds_per_unit"] == {0.6: 0.2} and aqs["N_ref"] == 100
    assert aqs["mem_mb"] == pytest.approx([50.0, 0.5])      # 100 MB at 100, 5050 MB at 10^4
    assert new["rigidity"] == table["rigidity"] and table["aqs"]["2d"]["exponent"] == 1.0


def _jobs(stdout):
    """[(rule, wildcards, resources)] of a dry run's job blocks."""
    out = []
    for block in re.split(r"\n\s*(?=(?:local)?rule \w+:)", stdout):
        m = re.match(r"(?:local)?rule (\w+):", block)
        w = re.search(r"wildcards: (.*)", block)
        r = re.search(r"resources: (.*)", block)
        if m and w and r:
            out.append((m.group(1), dict(kv.split("=", 1) for kv in w.group(1).split(", ")),
                        dict(kv.split("=", 1) for kv in r.group(1).split(", "))))
    return out


def test_every_per_run_job_of_the_slurm_profile_asks_what_the_model_says(tmp_path):
    """A dry run through the SLURM profile at sizes nobody runs here (3D N = 2 * 10^6):
    each per-run job's runtime and mem_mb are the model's request for its own N and
    density (the profile's defaults where the table has no measurement), and the LAMMPS
    jobs of the large size ask for more than the floor."""
    scene = yaml.safe_load((ROOT / "workflow/scenes/test.yaml").read_text())
    scene["scene"] = "costcheck"
    scene["systems"]["3d"]["N"] = 2000000
    scene["allow_large"] = True               # above the sanity bound of workflow/scene.py: meant here
    scene["lammps"] = {"mpi_ranks": 4, "atoms_per_rank": 5000}  # 2D small on 1 rank, 3D on 4
    path = tmp_path / "costcheck.yaml"
    path.write_text(yaml.safe_dump(scene))
    # a node large enough for the 3D force balance (up to 10 days and 292 GB: the profile's node refuses it)
    r = subprocess.run(["snakemake", "-n", "-p", "--forceall", "--workflow-profile", "slurm", "--configfile", str(path),
                        "--resources", "runtime=100000", "mem_mb=1000000"],
                       cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    model, checked, rank_counts = costs.CostModel.load(), 0, set()
    for rule, w, res in _jobs(r.stdout):
        if rule not in costs.STAGE:
            continue
        stage = costs.STAGE[rule].format(**w)
        ranks = 1
        if rule.startswith("lammps_"):
            ranks = -(-int(w["N"]) // 5000) if int(w["N"]) < 20000 else 4   # ceil(N / 5000), at most 4
            assert int(res["tasks"]) == ranks, (rule, w)
            rank_counts.add(ranks)
        want = costs.request(model, resolved(scene).variant(w["scene"]), stage, w["dim"], w["N"], w["phi"], 1, ranks)
        assert int(res["runtime"]) == (want[0] or 60), (rule, w)
        assert int(res["mem_mb"]) == (want[1] or 2000), (rule, w)
        checked += 1
        if rule == "lammps_aqs" and w["N"] == "2000000" and model.entry("aqs", "3d"):
            assert int(res["runtime"]) > costs.MIN_RUNTIME_MIN
    assert checked >= 10 and rank_counts == {1, 4}
    assert "mpirun -np 4 lmp" in r.stdout and "-np 1 " not in r.stdout   # one rank: plain lmp


def test_a_job_larger_than_the_node_is_refused_with_its_rule_and_number(tmp_path):
    """A node of 64 GB and 2 days: the 3D N = 2 * 10^6 force balance (the model's request:
    over 64 GB and over 2 days) is refused during planning, naming the rule, its
    wildcards and the number, instead of being capped by Snakemake at the node's size."""
    scene = yaml.safe_load((ROOT / "workflow/scenes/test.yaml").read_text())
    scene.update(scene="costcheck", allow_large=True)
    scene["systems"]["3d"]["N"] = 2000000
    path = tmp_path / "costcheck.yaml"
    path.write_text(yaml.safe_dump(scene))
    model = costs.CostModel.load()
    runtime, mem = costs.request(model, resolved(scene), "forces_mu1", "3d", 2000000, 0.62)
    assert mem > 64000 and runtime > 2880          # the premise, from the model
    r = subprocess.run(["snakemake", "-n", "--forceall", "--workflow-profile", "slurm", "--configfile", str(path),
                        "--resources", "mem_mb=64000", "runtime=100000"],
                       cwd=ROOT, capture_output=True, text=True)
    out = r.stdout + r.stderr
    assert r.returncode != 0
    assert f"mem_mb={mem} MB, one node has 64000" in out and "N=2000000" in out and "rule forces" in out


def test_oversized_names_each_limit_a_request_exceeds():
    node = {"runtime": 60, "mem_mb": 1000, "cpus_per_task": None}
    assert costs.oversized({"runtime": 60, "mem_mb": 1000, "cpus_per_task": 64}, node) == []
    assert costs.oversized({"runtime": 61, "mem_mb": 1001, "cpus_per_task": 1}, node) == [
        ("runtime", 61, 60), ("mem_mb", 1001, 1000)]
    assert costs.oversized({"runtime": None, "mem_mb": 10, "cpus_per_task": 1}, node) == []


def test_ranks_follow_atoms_per_rank_within_one_and_mpi_ranks():
    lammps = {"mpi_ranks": 8, "atoms_per_rank": 5000}
    assert [costs.lammps_ranks(lammps, N) for N in (256, 2000, 5001, 20000, 10 ** 6)] == [1, 1, 2, 4, 8]
    assert costs.lammps_ranks({"mpi_ranks": 8}, 256) == 8       # without it: every job on mpi_ranks
    # a job on one rank costs its CPU time; on several, ranks x wall at the assumed efficiency
    assert costs.core_seconds(100.0, 1) == 100.0
    assert costs.core_seconds(100.0, 4) == pytest.approx(100.0 / costs.MPI_EFFICIENCY)


def test_a_size_is_priced_as_measured_interpolated_or_extrapolated():
    """scene_cost's note per size: a table entry measured at N_ref = 2000 with its exponent
    measured between 2000 and 10^5 prices 10^5 as measured, 2 * 10^4 between, 10^6 above."""
    import importlib.util
    spec = importlib.util.spec_from_file_location("scene_cost", ROOT / "benchmarks" / "scene_cost.py")
    scene_cost = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(scene_cost)
    entry = {"N_ref": 2000, "exponent_sizes": [2000, 100000]}
    status = {N: scene_cost.SIZE_NOTE[scene_cost.size_status(entry, N)] for N in (256, 2000, 20000, 100000, 10**6)}
    assert status == {256: "", 2000: "", 20000: "interpolated in N", 100000: "measured at this N",
                      10**6: "extrapolated in N"}
    assert scene_cost.size_status({"N_ref": 2000}, 20000) == 3        # no second size: extrapolated


def test_rescale_refuses_a_bad_variant_or_a_missing_directory_in_one_line(tmp_path):
    """scene_cost --rescale: a results directory that is not there, or whose variant is not
    KEY=VALUE of known keys, is one line on stderr and exit 2; the table is not rewritten."""
    table = tmp_path / "costs.yaml"
    table.write_text(yaml.safe_dump({"source": "x", "stages": TABLE}))
    before = table.read_text()
    scene = tmp_path / "scene.yaml"
    scene.write_text(yaml.safe_dump(SCENE))
    (tmp_path / "run@bogus=1").mkdir()
    for results in (tmp_path / "absent", tmp_path / "run@bogus=1"):
        r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "scene_cost.py"), "--table", str(table),
                            "--rescale", str(scene), str(results)], capture_output=True, text=True)
        assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
        assert "Traceback" not in r.stderr and table.read_text() == before
