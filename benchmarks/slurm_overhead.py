"""What a SLURM submission costs beyond its jobs: a scene through profiles/slurm on the
one-node cluster of tests/cluster, side by side with the same scene run locally.

    python benchmarks/slurm_overhead.py [--scene workflow/scenes/test.yaml] [--keep DIR]

Needs root (it starts slurmctld, slurmd and munge: tests/cluster/start_slurm.sh, and
stops them). Per submission, from slurmctld's records and the jobs' own benchmark files:

- wait:       StartTime - SubmitTime (the queue; on one node of 2 CPUs mostly other jobs)
- allocation: EndTime - StartTime (the submission's time on the node)
- jobs:       the wall seconds its jobs' benchmark files record (in series, as run)
- overhead:   allocation - jobs (Snakemake starting inside the allocation, srun, I/O)

and for the whole run: wall time through SLURM against the local run's.

The helpers (site_profile, records, submissions) are also the cluster tests'."""

import argparse
import csv
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
CLUSTER = ROOT / "tests/cluster"
COPY = ("Snakefile", "workflow", "lammps_inputs", "profiles")
SITE = "slurm-site"             # the profile a site writes from profiles/slurm


def copy_workflow(d):
    """A copy of the workflow (no results) in directory ``d``."""
    d.mkdir(parents=True, exist_ok=True)
    for name in COPY:
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, d / name)
    return d


def site_profile(workdir, cpus, mem_mb, runtime):
    """profiles/<SITE> in ``workdir``: profiles/slurm with what a user changes for a site
    (docs/running.md: the partition, no account, one node's size), and what reading the
    run back needs: the logs of successful jobs, squeue for status (no slurmdbd), a short
    first wait before status checks. Returns the profile as a dict."""
    profile = yaml.safe_load((ROOT / "profiles/slurm/config.yaml").read_text())
    profile["default-resources"].pop("slurm_account")
    profile["default-resources"]["slurm_partition"] = "local"
    profile["resources"] = {"cpus_per_task": cpus, "mem_mb": mem_mb, "runtime": runtime}
    profile.update({"slurm-no-account": True, "slurm-status-command": "squeue",
                    "slurm-keep-successful-logs": True, "slurm-init-seconds-before-status-checks": 5})
    d = workdir / "profiles" / SITE
    d.mkdir(parents=True)
    (d / "config.yaml").write_text(yaml.safe_dump(profile, sort_keys=False))
    return profile


def start_cluster(state):
    """Start the one-node cluster; (returncode, stderr, {cpus, mem_mb})."""
    r = subprocess.run(["bash", str(CLUSTER / "start_slurm.sh"), str(state)], capture_output=True, text=True)
    m = re.search(r"partition local, (\d+) CPUs, (\d+) MB", r.stderr)
    node = {"cpus": int(m.group(1)), "mem_mb": int(m.group(2))} if m else None
    return r.returncode, r.stderr, node


def stop_cluster(state):
    subprocess.run(["bash", str(CLUSTER / "stop_slurm.sh"), str(state)])


def records():
    """{jobid: {field: value}} of every job slurmctld still holds (the local cluster's
    MinJobAge keeps finished ones a day)."""
    out = subprocess.run(["scontrol", "show", "job", "--oneliner"], capture_output=True, text=True).stdout
    found = {}
    for line in out.splitlines():
        fields = dict(kv.split("=", 1) for kv in line.split() if "=" in kv)
        if "JobId" in fields:
            found[int(fields["JobId"])] = fields
    return found


def _pairs(text):
    return dict(kv.split("=", 1) for kv in text.split(", ")) if text else {}


def submissions(workdir):
    """{jobid: [job]}: the jobs each SLURM submission ran, as the Snakemake inside it
    printed them in the executor's log of that submission; a job is a dict of rule,
    wildcards, resources, benchmark (path or None)."""
    subs = {}
    for log in (Path(workdir) / ".snakemake/slurm_logs").rglob("*.log"):
        jobs = []
        for block in re.split(r"\n\s*rule ", "\n" + log.read_text())[1:]:
            get = {key: re.search(rf"\n\s*{key}: (.*)", block) for key in ("wildcards", "resources", "benchmark")}
            jobs.append({"rule": block.split(":", 1)[0].strip(),
                         "wildcards": _pairs(get["wildcards"].group(1)) if get["wildcards"] else {},
                         "resources": _pairs(get["resources"].group(1)) if get["resources"] else {},
                         "benchmark": get["benchmark"].group(1).strip() if get["benchmark"] else None})
        subs[int(log.stem)] = jobs
    return subs


def _time(text):
    return datetime.fromisoformat(text).timestamp()


def overhead(workdir):
    """Per submission: {jobid, jobs, name (SLURM's comment: the rule or group), asked
    (CPUs, memory, time limit), wait, allocation, job_seconds, overhead} (seconds;
    job_seconds None where a job has no benchmark file)."""
    recs, rows = records(), []
    for jobid, jobs in sorted(submissions(workdir).items()):
        rec = recs[jobid]
        own = []
        for job in jobs:
            if job["benchmark"] is None:
                own = None
                break
            with open(Path(workdir) / job["benchmark"]) as f:
                own.append(float(next(csv.DictReader(f, delimiter="\t"))["s"]))
        start, end = _time(rec["StartTime"]), _time(rec["EndTime"])
        job_seconds = None if own is None else sum(own)
        rows.append({"jobid": jobid, "jobs": len(jobs), "name": rec.get("Comment", ""),
                     "asked": f"{rec['NumCPUs']} CPUs, {rec['MinMemoryNode']}, {rec['TimeLimit']}",
                     "wait": start - _time(rec["SubmitTime"]),
                     "allocation": end - start, "job_seconds": job_seconds,
                     "overhead": None if job_seconds is None else end - start - job_seconds})
    return rows


def _run(workdir, *args):
    start = time.time()
    r = subprocess.run(["snakemake", *args], cwd=workdir, capture_output=True, text=True)
    if r.returncode:
        sys.exit(f"snakemake {' '.join(args)} failed in {workdir}:\n{r.stderr[-3000:]}")
    return time.time() - start


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0], allow_abbrev=False)
    ap.add_argument("--scene", default="workflow/scenes/test.yaml")
    ap.add_argument("--keep", type=Path, help="run here and keep the directories (default: a temporary one)")
    args = ap.parse_args(argv)
    base = args.keep or Path(tempfile.mkdtemp(prefix="slurm_overhead_"))
    state = base / "cluster"
    code, err, node = start_cluster(state)
    if code:
        sys.exit(f"the local cluster did not start: {err.strip()}")
    try:
        local = _run(copy_workflow(base / "local"), "--cores", str(node["cpus"]), "--configfile", args.scene)
        wd = copy_workflow(base / "slurm")
        site_profile(wd, node["cpus"], node["mem_mb"], 600)
        through = _run(wd, "--workflow-profile", SITE, "--configfile", args.scene)
        rows = overhead(wd)
    finally:
        stop_cluster(state)
        if args.keep is None:
            shutil.rmtree(base, ignore_errors=True)
    jobs = sum(r["jobs"] for r in rows)
    print(f"scene {args.scene}: {jobs} jobs in {len(rows)} submissions on one node of {node['cpus']} CPUs")
    print(f"wall: {through:.0f} s through SLURM, {local:.0f} s local ({through / local:.2f}x)")
    timed = [r for r in rows if r["overhead"] is not None]
    for key in ("wait", "allocation", "job_seconds", "overhead"):
        values = [r[key] for r in (timed if key in ("job_seconds", "overhead") else rows)]
        print(f"{key:>12}: median {statistics.median(values):6.1f} s, max {max(values):6.1f} s"
              f"  (per submission, {len(values)} submissions)")
    for r in rows:
        if r["jobs"] > 1:
            own = "" if r["job_seconds"] is None else f", its jobs' own {r['job_seconds']:.0f} s"
            print(f"group {r['name']}: {r['jobs']} jobs, asked {r['asked']}; ran {r['allocation']:.0f} s{own}")
    single = [r["overhead"] for r in timed if r["jobs"] == 1]
    if single:
        print(f"overhead of a one-job submission: median {statistics.median(single):.1f} s ({len(single)})")


if __name__ == "__main__":
    main()
