"""Run one LAMMPS job so that it either succeeds completely or leaves no data file.

    python workflow/scripts/run_lammps.py --log LOG --outdir DIR --outputs a b \
        [--launch "mpirun -np 4 lmp"] -- -in TEMPLATE -var ...

LAMMPS runs in a fresh temporary folder inside DIR (passed as -var outdir); the
listed outputs are moved into DIR only when LAMMPS exits 0 and its log shows no
ERROR.  On failure the log is kept at LOG, the temporary folder is removed, and
the exit status is non-zero with the reason and the log path on one line.
"""

import argparse
import os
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
    cmd = shlex.split(args.launch) + lammps_args + [
        "-var", "outdir", str(tmp), "-log", str(tmp_log), "-screen", "none"]
    try:
        proc = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        text = tmp_log.read_text() if tmp_log.exists() else ""
        log.write_text(" ".join(shlex.quote(c) for c in cmd) + "\n" + text + proc.stdout)
        reason = reason_from_log(text + proc.stdout)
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
