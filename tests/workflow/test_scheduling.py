"""workflow/scheduling.py: at most one pending wake-up of Snakemake's scheduler loop."""

import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path

import pytest
from snakemake.scheduling.job_scheduler import JobScheduler

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "workflow"))
import scheduling  # noqa: E402


class Loop:
    """The two members of Snakemake's JobScheduler that the patch touches."""

    def __init__(self):
        self._open_jobs = threading.Semaphore(0)

    def _schedule_reevalutation(self, delay):
        threading.Timer(delay, self._open_jobs.release).start()


def wake_ups(loop, wait):
    time.sleep(wait)
    n = 0
    while loop._open_jobs.acquire(blocking=False):
        n += 1
    return n


def test_unpatched_timers_each_wake_the_loop():
    loop = Loop()
    for _ in range(20):
        loop._schedule_reevalutation(0.05)
    assert wake_ups(loop, 0.5) == 20


def test_patched_many_requests_wake_the_loop_once_then_again():
    class Patched(Loop):
        pass

    assert scheduling.coalesce(Patched)
    loop, other = Patched(), Patched()
    for _ in range(20):
        loop._schedule_reevalutation(0.05)
    other._schedule_reevalutation(0.05)     # one pending wake-up per scheduler, not per class
    assert wake_ups(loop, 0.5) == 1
    assert wake_ups(other, 0.0) == 1
    loop._schedule_reevalutation(0.05)      # after the wake-up the next request is kept
    assert wake_ups(loop, 0.5) == 1
    assert Loop._schedule_reevalutation is not Patched._schedule_reevalutation   # the base class untouched


def test_installed_snakemake_has_the_patched_method():
    """The patch applies to this Snakemake (a release that renames the method makes this
    fail, not the workflow silently slower)."""
    class Scheduler(JobScheduler):
        pass

    assert scheduling.coalesce(Scheduler)
    assert scheduling.coalesce(type("Other", (), {})) is False


def test_common_smk_applies_it():
    text = (ROOT / "workflow/rules/common.smk").read_text()
    assert "scheduling.coalesce(JobScheduler)" in text


@pytest.mark.parametrize("patched", [False, True])
def test_scheduler_passes_of_a_real_run(tmp_path, patched):
    """25 jobs of 0.4 s on one core.  Every pass of the loop with jobs waiting logs "Ready
    jobs"; unpatched, the k-th finished job adds a k-th timer chain (passes grow as the
    square of the jobs run); patched, a pass per job start and finish and one per
    second of the run remain."""
    jobs = 25
    setup = ("import sys; sys.path.insert(0, %r); import scheduling\n"
             "from snakemake.scheduling.job_scheduler import JobScheduler\n"
             "scheduling.coalesce(JobScheduler)\n" % str(ROOT / "workflow")) if patched else ""
    (tmp_path / "Snakefile").write_text(setup + textwrap.dedent(f"""
        rule all:
            input: expand("out/{{i}}.txt", i=range({jobs}))
        rule one:
            output: "out/{{i}}.txt"
            shell: "sleep 0.4; touch {{output}}"
        """))
    t0 = time.perf_counter()
    r = subprocess.run(["snakemake", "--cores", "1", "--verbose"], cwd=tmp_path, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    assert r.returncode == 0, r.stderr[-2000:]
    assert len(list((tmp_path / "out").iterdir())) == jobs
    passes = (r.stdout + r.stderr).count("Ready jobs")
    bound = 2 * jobs + wall + 5
    if patched:
        assert passes <= bound, (passes, wall)
    else:
        # the defect the patch removes is there; a Snakemake release that fixes it fails
        # here: then workflow/scheduling.py can go
        assert passes > bound, (passes, wall)
