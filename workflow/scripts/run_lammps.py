"""Run one LAMMPS job so that it either succeeds completely or leaves no data file.

    python workflow/scripts/run_lammps.py --log LOG --outdir DIR --outputs a b \
        [--launch "mpirun -np 4 lmp"] -- -in TEMPLATE -var ...

LAMMPS runs in a fresh temporary folder inside DIR (passed as -var outdir); the
listed outputs are moved into DIR only when LAMMPS exits 0 and its log shows no
ERROR.  On failure the log is kept at LOG, the temporary folder is removed, and
the exit status is non-zero with the reason and the log path on one line.

The input templates (-in FILE, and every -var whose value is a .lmp file, e.g. the
included minimize.lmp) are copied into the folder first and LAMMPS reads the copies:
LAMMPS reads its input as it goes (and `jump SELF` re-reads it), so a template edited
while a long job runs would otherwise feed that job half of each version.  LAMMPS runs
with OMP_NUM_THREADS=1: its parallelism here is MPI ranks, and a Snakemake job with
`threads: R` exports OMP_NUM_THREADS=R, which would give each rank R more threads than
cores (2D N = 10^5 MD, 2 ranks: 20.0 s against 17.0 s per 2000 steps; docs/performance.md).

The log must show one LAMMPS on the ranks the launcher was asked for (`-np K`, `-n K`,
`--ntasks K`; its processor grid). A launcher whose
ranks do not find each other (`srun -n 2` where SLURM's default PMI is not the one the
`lammps[mpi]` wheel's MPICH speaks) starts separate one-rank copies of the same run,
all writing the same outputs; that is refused here, not taken as a result.
"""

import argparse
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path


def reason_from_log(log_text):
    for line in log_text.splitlines():
        if line.startswith("SHEARJAM_ERROR"):
            return line.removeprefix("SHEARJAM_ERROR").strip()
    for line in log_text.splitlines():
        if line.startswith("ERROR"):
            return line.strip()
    return None


def asked_ranks(launch):
    """The ranks a launch command asks for: the count after -np, -n or --ntasks (mpirun,
    mpiexec, srun), 1 for plain `lmp`, None where it cannot be read."""
    words = shlex.split(launch)
    if len(words) == 1:
        return 1
    for flag, value in zip(words, words[1:]):
        if flag in ("-np", "-n", "--np", "--ntasks") and value.isdigit():
            return int(value)
    m = re.search(r"--ntasks=(\d+)", launch)
    return int(m.group(1)) if m else None


def rank_problem(log_text, ranks):
    """Why the log does not show one LAMMPS run on ``ranks`` MPI ranks (None: it does, or
    the ranks asked for are unknown)."""
    grids = [math.prod(int(n) for n in g) for g in re.findall(r"(\d+) by (\d+) by (\d+) MPI processor grid", log_text)]
    if ranks is None or not grids or all(g == ranks for g in grids):
        return None
    return (f"LAMMPS ran on {min(grids)} MPI rank(s), not the {ranks} asked (processor grids "
            f"{sorted(set(grids))}): the launcher started separate copies whose ranks do not "
            f"see each other. With srun, name the PMI the lammps[mpi] wheel's MPICH speaks: "
            f"lammps.launcher: \"srun --mpi=pmi2 -n {{ranks}}\", or use mpirun")


def frozen_inputs(lammps_args, folder):
    """``lammps_args`` with the input file (-in) and every .lmp file given as a -var value
    replaced by a copy in ``folder`` (the job reads the templates as they were at its start)."""
    out, k = list(lammps_args), 0
    while k < len(out):
        slot = k + 1 if out[k] in ("-in", "-i") else k + 2 if out[k] in ("-var", "-v") else None
        if slot is not None and slot < len(out) and out[slot].endswith(".lmp") and Path(out[slot]).is_file():
            folder.mkdir(exist_ok=True)
            copy = folder / f"{k}_{Path(out[slot]).name}"
            shutil.copyfile(out[slot], copy)
            out[slot] = str(copy)
        k += 1
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--log", required=True)
    ap.add_argument("--outdir", required=True)
    ap.add_argument("--outputs", nargs="+", required=True)
    ap.add_argument("--launch", default="lmp")
    ap.add_argument("lammps_args", nargs=argparse.REMAINDER)
    args = ap.parse_args()
    lammps_args = [a for a in args.lammps_args if a != "--"]

    outdir = Path(args.outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    log = Path(args.log)
    log.parent.mkdir(parents=True, exist_ok=True)
    # the folder is named after the outputs: a killed earlier attempt at the same outputs
    # (only one job writes them at a time) left its folder behind, removed here
    prefix = ".lammps-" + "+".join(sorted(Path(name).name for name in args.outputs)) + "-"
    for stale in outdir.glob(prefix + "*"):
        shutil.rmtree(stale, ignore_errors=True)
    tmp = Path(tempfile.mkdtemp(prefix=prefix, dir=outdir))
    tmp_log = tmp / "log.lammps"
    try:
        tail = ["-var", "outdir", str(tmp), "-log", str(tmp_log), "-screen", "none"]
        cmd = shlex.split(args.launch) + frozen_inputs(lammps_args, tmp / "inputs") + tail
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                              env={**os.environ, "OMP_NUM_THREADS": "1"})
        text = tmp_log.read_text() if tmp_log.exists() else ""
        asked = shlex.split(args.launch) + lammps_args + tail        # the templates' own paths
        log.write_text(" ".join(shlex.quote(c) for c in asked) + "\n" + text + proc.stdout)
        reason = reason_from_log(text + proc.stdout) or rank_problem(text, asked_ranks(args.launch))
        missing = [name for name in args.outputs if not (tmp / name).exists()]
        if proc.returncode != 0 or reason or missing:
            why = reason or (f"outputs {missing} not written" if missing else "no ERROR line")
            print(f"LAMMPS failed (exit {proc.returncode}): {why}. Log: {log}", file=sys.stderr)
            return proc.returncode or 1
        for name in args.outputs:
            os.replace(tmp / name, outdir / name)
        return 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
