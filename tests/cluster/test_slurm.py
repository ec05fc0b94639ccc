"""The cluster path, run for real: the test scene through profiles/slurm on a one-node
SLURM cluster of this machine (tests/cluster/start_slurm.sh), checked against what the
cost model asks for, against a local run of the same scene, and under `scancel`.

    python -m pytest -q -m cluster tests/cluster      # ~15 min on 2 cores; needs root

Skipped, with the reason, only where SLURM cannot be installed or started here (not
root, no apt, a SLURM configuration of this machine's own)."""

import importlib.util
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml

from tests.conftest import ROOT

sys.path.insert(0, str(ROOT / "workflow"))
import costs  # noqa: E402
import scene as scene_model  # noqa: E402

_spec = importlib.util.spec_from_file_location("slurm_overhead", ROOT / "benchmarks/slurm_overhead.py")
bench = importlib.util.module_from_spec(_spec)          # the cluster helpers the benchmark uses too
_spec.loader.exec_module(bench)

pytestmark = [pytest.mark.cluster, pytest.mark.slow]

SCENE = "workflow/scenes/test.yaml"
NODE_RUNTIME = 600              # minutes: the local partition has no limit; a site's would


def _snakemake(cwd, *args, timeout=1800):
    return subprocess.run(["snakemake", *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    state = tmp_path_factory.mktemp("slurm")
    code, err, node = bench.start_cluster(state)
    if code == 3:                    # cannot install SLURM, or must not touch this machine's own
        pytest.skip(err.strip().splitlines()[-1])
    try:
        assert code == 0, err
        yield node
    finally:
        bench.stop_cluster(state)


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    d = bench.copy_workflow(tmp_path_factory.mktemp("local"))
    r = _snakemake(d, "--cores", "2", "--configfile", SCENE)
    assert r.returncode == 0, r.stderr[-3000:]
    return d


def _site(d, node):
    return bench.site_profile(d, node["cpus"], node["mem_mb"], NODE_RUNTIME)


@pytest.fixture(scope="module")
def slurm_run(tmp_path_factory, cluster):
    d = bench.copy_workflow(tmp_path_factory.mktemp("slurm_wf"))
    profile = _site(d, cluster)
    r = _snakemake(d, "--workflow-profile", bench.SITE, "--configfile", SCENE)
    assert r.returncode == 0, r.stderr[-3000:]
    return {"dir": d, "profile": profile, "node": cluster}


def _minutes(limit):
    """SLURM's TimeLimit ([D-]HH:MM:SS) in minutes."""
    days, _, hms = limit.rpartition("-")
    h, m, s = (int(x) for x in hms.split(":"))
    return (int(days or 0) * 24 + h) * 60 + m + (s > 0)


def _mb(text):
    value, unit = float(text[:-1]), text[-1]
    return int(value * {"M": 1, "G": 1024, "T": 1024 ** 2}[unit])


def _planned_jobs(workdir):
    """(rule, wildcards) of every job of the scene (a local dry run from scratch)."""
    r = _snakemake(workdir, "-n", "--forceall", "--workflow-profile", "none", "--cores", "2", "--configfile", SCENE)
    assert r.returncode == 0, r.stderr[-2000:]
    jobs = set()
    for block in re.split(r"\n\s*rule ", r.stdout)[1:]:
        rule = block.split(":", 1)[0].strip()
        w = re.search(r"wildcards: (.*)", block.split("\n\n")[0])
        if rule != "all":                       # a target-only rule, never submitted
            jobs.add((rule, w.group(1) if w else ""))
    return jobs


def test_every_job_ran_as_slurm_job_with_the_requests_of_the_cost_model(slurm_run):
    workdir, node, profile = slurm_run["dir"], slurm_run["node"], slurm_run["profile"]
    records, subs = bench.records(), bench.submissions(workdir)
    assert subs and set(subs) <= set(records)
    ran = [(j["rule"], ", ".join(f"{k}={v}" for k, v in j["wildcards"].items())) for jobs in subs.values() for j in jobs]
    assert sorted(ran) == sorted(_planned_jobs(workdir))          # every job once, each in SLURM
    scene = scene_model.load(ROOT / SCENE)
    model, groups = costs.CostModel.load(), dict(g.split("=") for g in profile["groups"])
    grouped = 0
    for jobid, jobs in subs.items():
        rec = records[jobid]
        assert rec["JobState"] == "COMPLETED" and rec["ExitCode"] == "0:0", rec
        assert rec["Partition"] == "local"
        limit, mem, cpus = _minutes(rec["TimeLimit"]), _mb(rec["MinMemoryNode"]), int(rec["NumCPUs"])
        asked = []
        for rule, w, res in ((j["rule"], j["wildcards"], j["resources"]) for j in jobs):
            runtime, mem_mb, tasks = int(res["runtime"]), int(res["mem_mb"]), int(res.get("tasks", 1))
            if rule in costs.STAGE:          # a per-run job: the model's request for its own N and phi
                stage = costs.STAGE[rule].format(**w)
                want = costs.request(model, scene.variant(w["scene"]), stage, w["dim"], w["N"], w["phi"], 1, tasks)
                assert (runtime, mem_mb) == (want[0] or 60, want[1] or 2000), (rule, w)
            else:                            # figures, percolation: the profile's defaults
                assert (runtime, mem_mb) == (profile["default-resources"]["runtime"],
                                             profile["default-resources"]["mem_mb"]), rule
            asked.append((runtime, mem_mb, tasks))
        if len(jobs) == 1:                   # one job, one submission: exactly its request
            assert (limit, mem, cpus) == asked[0], (jobid, jobs[0])
        else:                                # a group: one submission, fitted within the node
            grouped += 1
            assert len({groups[j["rule"]] for j in jobs}) == 1, jobs
            assert max(a[0] for a in asked) <= limit <= sum(a[0] for a in asked)
            assert max(a[1] for a in asked) <= mem <= node["mem_mb"]
            assert cpus <= node["cpus"]
        assert limit <= NODE_RUNTIME
    assert grouped >= 3                      # the LAMMPS pairs and the analysis chains


@pytest.mark.parametrize("limit", ["runtime", "mem_mb"])
def test_a_submission_larger_than_the_node_is_refused_before_anything_is_submitted(cluster, tmp_path, limit):
    """runtime: a partition of 60 minutes, where every job of the test scene fits (5-10
    minutes each) and a group (the sum of its layers) does not: exit 2 with the group and
    its number. mem_mb: a node of 400 MB, below every job's 500 MB floor: the first job's
    rule, wildcards and number. Either way nothing is submitted, and no lock is left
    behind (the corrected command runs at once)."""
    d = bench.copy_workflow(tmp_path)
    node = {"runtime": 60, "mem_mb": cluster["mem_mb"], **({"mem_mb": 400} if limit == "mem_mb" else {})}
    bench.site_profile(d, cluster["cpus"], node["mem_mb"], node["runtime"])
    before = set(bench.records())
    r = _snakemake(d, "--workflow-profile", bench.SITE, "--configfile", SCENE)
    if limit == "runtime":
        assert r.returncode == 2, r.stderr[-3000:]
        assert re.search(r"\nerror: group \w+ \(\d+ jobs\) asks for more than one node: runtime=\d+ minutes, "
                         r"one node has 60 ", r.stderr), r.stderr[-3000:]
    else:
        assert r.returncode != 0
        assert re.search(r"rule \w+ \(scene=test, dim=\dd, N=64, .*\) asks for more than one node: mem_mb=500 MB, "
                         r"one node has 400 ", r.stderr), r.stderr[-3000:]
    assert set(bench.records()) == before                        # nothing was submitted
    assert _snakemake(d, "-n", "--workflow-profile", bench.SITE, "--configfile", SCENE,
                      "--resources", "runtime=600", f"mem_mb={cluster['mem_mb']}").returncode == 0


def test_the_tables_are_byte_identical_to_a_local_run(slurm_run, local_run):
    """Every table the scene writes (figure data, percolation, Table 1, the claims), and
    every result file's numbers: the same bytes through SLURM as on one machine."""
    a, b = Path(slurm_run["dir"]) / "results/test", Path(local_run) / "results/test"
    tables = sorted(p.relative_to(b) for p in b.rglob("*") if p.suffix in (".csv", ".md", ".json")
                    and "benchmarks" not in p.parts)
    assert len(tables) >= 20
    differ = [str(t) for t in tables if (a / t).read_bytes() != (b / t).read_bytes()]
    assert not differ, differ


MPI_RUN = "results/test_mpi/3d/N64/phi0.620/seed1"


def _mpi_run(d, launcher, node=None):
    """The 2-rank initial state of one run (lammps.mpi_ranks: 2, ``launcher``) in a copy
    of the workflow: through the site profile where ``node`` is given, else locally."""
    scene = yaml.safe_load((ROOT / SCENE).read_text())
    scene.update(scene="test_mpi", lammps={"mpi_ranks": 2, **({"launcher": launcher} if launcher else {})})
    bench.copy_workflow(d)
    (d / "mpi.yaml").write_text(yaml.safe_dump(scene))
    where = ["--workflow-profile", bench.SITE] if node else ["--cores", "2"]
    if node:
        _site(d, node)
    return _snakemake(d, f"{MPI_RUN}/init.data", *where, "--configfile", "mpi.yaml")


def _grids(log):
    return {int(a) * int(b) * int(c) for a, b, c in re.findall(r"(\d+) by (\d+) by (\d+) MPI processor grid", log)}


@pytest.mark.parametrize("launcher", [None, "srun --mpi=pmi2 -n {ranks}"], ids=["mpirun", "srun-pmi2"])
def test_lammps_on_two_ranks_starts_inside_its_allocation(cluster, tmp_path, launcher):
    """A 2-rank LAMMPS job (lammps.mpi_ranks: 2) with the default launcher (mpirun) and the
    paper scene's (srun): one submission of 2 tasks, one LAMMPS on a 2-rank processor grid
    inside it, and the same initial state as a local 2-rank run."""
    runs = {"slurm": tmp_path / "slurm", "local": tmp_path / "local"}
    for where, d in runs.items():
        r = _mpi_run(d, launcher if where == "slurm" else None, cluster if where == "slurm" else None)
        assert r.returncode == 0, r.stderr[-3000:]
        log = (d / MPI_RUN / "logs/init.log").read_text()
        assert _grids(log) == {2} and "on 2 procs" in log and "on 1 procs" not in log
    (jobid,) = [j for j, jobs in bench.submissions(runs["slurm"]).items()
                if any(job["rule"] == "lammps_init" for job in jobs)]
    rec = bench.records()[jobid]
    assert (rec["NumTasks"], rec["NumCPUs"], rec["JobState"]) == ("2", "2", "COMPLETED")
    assert (runs["slurm"] / MPI_RUN / "init.data").read_bytes() == (runs["local"] / MPI_RUN / "init.data").read_bytes()


def test_a_launcher_whose_ranks_do_not_meet_is_refused(cluster, tmp_path):
    """`srun -n 2` without the PMI the wheel's MPICH speaks starts two one-rank LAMMPS
    runs of the same state: the job fails with the reason, and no initial state is kept."""
    r = _mpi_run(tmp_path, "srun -n {ranks}", cluster)
    assert r.returncode != 0
    log = (tmp_path / MPI_RUN / "logs/init.log").read_text()
    assert _grids(log) == {1}
    slurm_log = next((tmp_path / ".snakemake/slurm_logs").rglob("*.log")).read_text()
    assert "LAMMPS ran on 1 MPI rank(s), not the 2 asked" in slurm_log and "--mpi=pmi2" in slurm_log
    assert not (tmp_path / MPI_RUN / "init.data").exists()


def test_scancel_is_reported_and_the_same_command_finishes_the_rest(slurm_run):
    """Two figures made again; one of their jobs is cancelled while it runs: Snakemake
    reports the cancelled SLURM job and fails (no retries here: the profile's would rerun
    it at once); the same command then makes what is missing, with the same bytes."""
    workdir = slurm_run["dir"]
    figures = workdir / "results/test/figures"
    targets = sorted(figures.glob("force_strain*")) + sorted(figures.glob("z_stress*"))
    assert targets
    kept = {p: p.read_bytes() for p in targets}
    for p in targets:
        p.unlink()
    command = ["snakemake", "--workflow-profile", bench.SITE, "--configfile", SCENE, "--retries", "0"]
    before = set(bench.records())
    proc = subprocess.Popen(command, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    cancelled, deadline = None, time.time() + 300
    while cancelled is None and time.time() < deadline and proc.poll() is None:
        for jobid, rec in bench.records().items():
            if jobid not in before and rec["JobState"] == "RUNNING":
                subprocess.run(["scancel", str(jobid)], check=True)
                cancelled = jobid
                break
        time.sleep(0.5)
    out, _ = proc.communicate(timeout=600)
    assert cancelled is not None, out[-3000:]
    assert proc.returncode != 0
    assert re.search(rf"SLURM.*{cancelled}.*CANCELLED|CANCELLED.*{cancelled}", out), out[-3000:]
    r = subprocess.run(command, cwd=workdir, capture_output=True, text=True, timeout=1800)
    assert r.returncode == 0, r.stderr[-3000:]
    for p, data in kept.items():
        assert p.suffix == ".png" or p.read_bytes() == data, p
        assert p.exists()
