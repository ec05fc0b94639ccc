"""What the large 2D systems cost (the paper's N = 2 * 10^4 ... 10^6): measured per stage,
exponents between the sizes, and the extrapolation to N the machine cannot run.

    python benchmarks/large_n.py --N 2000 20000 100000 --ranks 2        # ~1.5 h on 2 cores
    python benchmarks/large_n.py --N 2000 --md-steps 2000 --aqs-steps 3  # a smoke run

For each N, one after the other (so the timings compare): the compressed-fluid initial
state with 2 MD steps (the insertion of the discs and the final minimisation: LAMMPS's
random insertion with an overlap check is O(N^2)) and with `--md-steps` MD steps instead
of the scene's 450 000 (the difference gives the seconds per MD step; the compression's
cost is linear in its steps); `--aqs-steps` AQS
steps of dgamma = 1e-3 from that state (seconds and minimiser iterations per step, from
steps.txt); the network import; the pebble game with clusters and percolation on every
frame; force balance (dual, mu = inf) on the last frame. LAMMPS runs under `mpirun -np
R` with the settings of lammps_inputs/. Each stage's wall time and peak memory
(/usr/bin/time) are printed, then the exponent a of t ~ N^a between consecutive sizes
and the extrapolation to --extrapolate (default 10^6) with the largest pair's exponent.
Which numbers are measured and which are extrapolated is printed beside each.

The AQS stopping rule is the scene's: the global force norm |F| < ftol = 1e-12. |F| of
N independent residual forces grows like sqrt(N), so at fixed ftol the iterations per
step grow with N; `--ftol` sets it (e.g. 1e-8 sqrt(N), the paper group's rule) to see
what that costs.
"""

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
WRAP = ROOT / "workflow/scripts/run_lammps.py"
T = ROOT / "lammps_inputs"


def timed(cmd, log):
    """Run ``cmd``; (wall seconds, peak memory MB of the largest process) via /usr/bin/time."""
    t = time.perf_counter()
    with open(log, "w") as fh:
        r = subprocess.run(["/usr/bin/time", "-f", "PEAK_KB %M", *cmd], stdout=fh, stderr=subprocess.STDOUT)
    wall = time.perf_counter() - t
    text = Path(log).read_text()
    if r.returncode != 0:
        raise SystemExit(f"large_n: {' '.join(map(str, cmd[:4]))} ... failed (exit {r.returncode}); see {log}")
    peak = max((int(line.split()[1]) for line in text.splitlines() if line.startswith("PEAK_KB")), default=0)
    return wall, peak / 1024


def lammps(outdir, outputs, ranks, *args):
    launch = "lmp" if ranks <= 1 else f"mpirun -np {ranks} lmp"
    return [sys.executable, str(WRAP), "--log", str(outdir / f"{outputs[0]}.lammps.log"), "--outdir", str(outdir),
            "--outputs", *outputs, "--launch", launch, "--", *map(str, args)]


def measure(N, args, work):
    d = work / f"N{N}"
    d.mkdir()
    common = ["-var", "minimize", T / "minimize.lmp", "-var", "dim", 2, "-var", "min_style", "cg",
              "-var", "ftol", args.ftol if args.ftol else 1e-12, "-var", "epp_tol", 1e-16, "-var", "maxiter", 1000000,
              "-var", "allow_unconverged", 0]
    out = {"N": N}

    def init(md_steps, where):
        hold = max(md_steps // 9, 1)             # the scene's 400 000 : 50 000 split
        where.mkdir(exist_ok=True)
        return timed(lammps(where, ["init.data"], args.ranks, "-in", T / "init_fluid.lmp", *common,
                            "-var", "phi_start", 0.4, "-var", "temperature", 1e-5,
                            "-var", "damping", 1.0, "-var", "timestep", 0.05,
                            "-var", "compress_steps", md_steps - hold, "-var", "hold_steps", hold,
                            "-var", "N", N, "-var", "phi", args.phi, "-var", "seed", 1), where / "init.log")

    # the random sequential addition of the discs (LAMMPS create_atoms ... overlap: each
    # try is checked against every disc placed, O(N^2)) and the final minimisation,
    # then the same with md_steps MD steps: the difference is the MD's
    out["insertion_s"], _ = init(2, d / "insertion")
    out["init_s"], out["init_mb"] = init(args.md_steps, d)
    out["init_s_per_md_step"] = (out["init_s"] - out["insertion_s"]) / (args.md_steps - 2)
    out["aqs_s"], out["aqs_mb"] = timed(lammps(d, ["atoms.dump", "contacts.dump", "steps.txt"], args.ranks,
                                               "-in", T / "aqs.lmp", *common, "-var", "data", d / "init.data",
                                               "-var", "dgamma", 1e-3, "-var", "gamma_max", 1e-3 * args.aqs_steps),
                                        d / "aqs.log")
    steps = np.loadtxt(d / "steps.txt", comments="#", ndmin=2)
    out["aqs_s_per_step"] = out["aqs_s"] / args.aqs_steps
    out["aqs_iterations_per_step"] = float(steps[1:, 12].mean()) if len(steps) > 1 else float("nan")
    py = [sys.executable, "-m", "analysis"]
    out["import_s"], out["import_mb"] = timed(py + ["import-lammps", d / "atoms.dump", d / "contacts.dump", "--steps",
                                                    d / "steps.txt", "--dim", "2", "--gap", "1e-5",
                                                    "-o", d / "network.h5"], d / "import.log")
    out["network_bytes_per_frame"] = os.path.getsize(d / "network.h5") / (args.aqs_steps + 1)
    out["rigidity_s"], out["rigidity_mb"] = timed(py + ["rigidity", d / "network.h5", "-o", d / "rigidity.h5"],
                                                  d / "rigidity.log")
    out["rigidity_s_per_frame"] = out["rigidity_s"] / (args.aqs_steps + 1)
    out["rigidity_bytes_per_frame"] = os.path.getsize(d / "rigidity.h5") / (args.aqs_steps + 1)
    if N <= args.forces_max:
        out["forces_s"], out["forces_mb"] = timed(py + ["forces", d / "network.h5", "--frames", "last", "--mu", "inf",
                                                        "-o", d / "forces.h5"], d / "forces.log")
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, nargs="+", default=[2000, 20000, 100000])
    ap.add_argument("--phi", type=float, default=0.82)
    ap.add_argument("--ranks", type=int, default=2, help="MPI ranks of LAMMPS (default 2)")
    ap.add_argument("--md-steps", type=int, default=20000, help="MD steps of the initial state (default 20 000)")
    ap.add_argument("--aqs-steps", type=int, default=20, help="AQS steps of dgamma = 1e-3 (default 20)")
    ap.add_argument("--ftol", type=float, default=None, help="AQS force-norm tolerance (default the scenes' 1e-12)")
    ap.add_argument("--forces-max", type=int, default=100000, help="force balance up to this N (default 1e5)")
    ap.add_argument("--extrapolate", type=int, default=1000000)
    ap.add_argument("--json", help="also write the numbers here")
    args = ap.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for N in sorted(args.N):
            rows.append(measure(N, args, Path(tmp)))
            print(json.dumps(rows[-1]), flush=True)
    keys = ["insertion_s", "init_s_per_md_step", "aqs_s_per_step", "aqs_iterations_per_step", "import_s", "rigidity_s_per_frame",
            "forces_s", "aqs_mb", "import_mb", "rigidity_mb", "network_bytes_per_frame"]
    print(f"\n{'quantity':<26}" + "".join(f"{'N = ' + str(r['N']):>14}" for r in rows)
          + f"{'exponent':>10}{'N = ' + str(args.extrapolate) + ' (extrapolated)':>30}")
    for k in keys:
        vals = [r.get(k, float("nan")) for r in rows]
        a = float("nan")
        if len(rows) >= 2 and vals[-1] > 0 and vals[-2] > 0:
            a = math.log(vals[-1] / vals[-2]) / math.log(rows[-1]["N"] / rows[-2]["N"])
        ext = vals[-1] * (args.extrapolate / rows[-1]["N"]) ** a if math.isfinite(a) else float("nan")
        print(f"{k:<26}" + "".join(f"{v:>14.4g}" for v in vals) + f"{a:>10.2f}{ext:>30.4g}")
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
