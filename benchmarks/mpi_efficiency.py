"""MPI efficiency of the LAMMPS stages of a large 2D run: wall time on 1 and on R ranks,
side by side, E = T_1 / (R T_R) (the cost model charges an MPI job R x its wall time and
assumes E = 0.5: workflow/costs.py, MPI_EFFICIENCY).

    python benchmarks/mpi_efficiency.py                       # N = 2 * 10^4 and 10^5, ~15 min
    python benchmarks/mpi_efficiency.py --N 2000 --steps 2    # a smoke run

Needs an otherwise idle machine: it measures wall time.  Per N: the compressed-fluid
initial state (init_fluid.lmp, the O(N) insertion, --md-steps MD steps and its
minimisations) on each rank count, then --steps AQS steps of dgamma = 1e-3 (aqs.lmp, as
the templates are) from the 1-rank initial state on each rank count, --repeats rounds
interleaved.  Prints the median wall time and E per stage and rank count.
"""

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from lammps_settings import T, lammps, run  # noqa: E402  (the same LAMMPS calls)


def timed(cmd, log):
    t = time.perf_counter()
    run(cmd, log)
    return time.perf_counter() - t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--N", type=int, nargs="+", default=[20000, 100000])
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2], help="rank counts (default 1 2; 1 must be one)")
    ap.add_argument("--phi", type=float, default=0.82)
    ap.add_argument("--md-steps", type=int, default=2000, help="MD steps of the initial state (default 2000)")
    ap.add_argument("--steps", type=int, default=5, help="AQS steps (default 5)")
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--json", help="also write the numbers here")
    args = ap.parse_args(argv)
    if 1 not in args.ranks:
        ap.error("--ranks must include 1 (the reference)")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for N in args.N:
            walls = {(stage, R): [] for stage in ("init", "aqs") for R in args.ranks}
            hold = max(args.md_steps // 9, 1)
            for r in range(args.repeats):
                for R in args.ranks:
                    init = Path(tmp) / f"N{N}/init_R{R}_r{r}"
                    init.mkdir(parents=True)
                    walls[("init", R)].append(timed(lammps(
                        init, ["init.data"], T / "init_fluid.lmp", T / "minimize.lmp", "-var", "insertion", "relax",
                        "-var", "phi_start", 0.4, "-var", "temperature", 1e-5, "-var", "damping", 1.0,
                        "-var", "timestep", 0.05, "-var", "compress_steps", args.md_steps - hold,
                        "-var", "hold_steps", hold, "-var", "N", N, "-var", "phi", args.phi, "-var", "seed", 1,
                        ranks=R), init / "run.log"))
                for R in args.ranks:
                    out = Path(tmp) / f"N{N}/aqs_R{R}_r{r}"
                    out.mkdir()
                    walls[("aqs", R)].append(timed(lammps(
                        out, ["atoms.dump", "contacts.dump", "steps.txt"], T / "aqs.lmp", T / "minimize.lmp",
                        "-var", "data", Path(tmp) / f"N{N}/init_R1_r{r}/init.data", "-var", "dgamma", 1e-3,
                        "-var", "gamma_max", 1e-3 * args.steps, ranks=R), out / "run.log"))
                print(json.dumps({"N": N, "round": r, **{f"{s}_R{R}": round(w[-1], 2) for (s, R), w in walls.items()}}),
                      flush=True)
            for (stage, R), w in walls.items():
                t1 = statistics.median(walls[(stage, 1)])
                rows.append({"N": N, "stage": stage, "ranks": R, "wall_s": statistics.median(w),
                             "efficiency": t1 / (R * statistics.median(w))})
    print(f"\n{'N':>8} {'stage':<6}{'ranks':>6}{'wall s':>9}{'E':>6}")
    for row in rows:
        print(f"{row['N']:>8} {row['stage']:<6}{row['ranks']:>6}{row['wall_s']:>9.1f}{row['efficiency']:>6.2f}")
    if args.json:
        Path(args.json).write_text(json.dumps({"args": vars(args), "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
