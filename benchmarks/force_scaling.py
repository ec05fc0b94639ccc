"""Force balance at scale: seconds per solution against the number of contacts.

    python benchmarks/force_scaling.py              # 3D N = 2e3 .. 1e5, 2D N = 1e4 .. 1e6
    python benchmarks/force_scaling.py --quick      # 3D up to 1.1e4, 2D up to 1e5
    python benchmarks/force_scaling.py --dims 3     # one dimension

Networks: disordered compressed crystals, not jammed packings (a LAMMPS compression
of 10^5-10^6 particles is its own job): 3D FCC with every nearest neighbour in
contact (radius 1.03 x half the neighbour distance, positions jiggled by +-0.003 of the
cell), 2D triangular lattices the same way (radius 0.515, jiggle +-0.003); contacts from
the positions (the gap rule at h_c = 0).  Each case runs in its own process, one after
the other, one BLAS thread (as the solver runs): time per solution (set-up, solve,
polish), iterations, peak resident memory, final relative residual, for the default
``dual`` at mu = inf and 1 (3D: the exact cone; 2D from 20 000 contacts with its AMG
preconditioner), up to ``--plain-max`` contacts the 2D dual without it, and up to
``--cone-max`` contacts ``cone``.  Then the exponent a of time ~ C^a between consecutive sizes and over all.
Results: ``benchmarks/results/force_scaling.json``.
"""

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def crystal(dim, n, seed=0):
    from analysis.io.arrays import network_frame

    rng = np.random.default_rng(seed)
    if dim == 3:
        cell = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]])
        grid = np.stack(np.meshgrid(*[np.arange(n)] * 3, indexing="ij"), -1).reshape(-1, 3)
        pos = (grid[:, None, :] + cell[None]).reshape(-1, 3)
        box, radius = [float(n)] * 3, 1.03 / np.sqrt(8)
    else:
        i, j = np.meshgrid(np.arange(n), np.arange(n))
        pos = np.column_stack([(i + 0.5 * (j % 2)).ravel(), (j * np.sqrt(3) / 2).ravel()])
        box, radius = [float(n), n * np.sqrt(3) / 2], 0.515
    pos = pos + rng.uniform(-0.003, 0.003, pos.shape)
    return network_frame(np.mod(pos, box), radius, box)


def one(dim, n, mu, method, precondition="auto"):
    sys.path.insert(0, str(ROOT))
    from analysis.forces.balance import ForceBalance, random_guess
    from analysis.forces.equilibrium import contact_basis

    t0 = time.perf_counter()
    frame = crystal(dim, n)
    basis = contact_basis(frame)
    build = time.perf_counter() - t0
    fb = ForceBalance(basis, mu=mu, method=method, precondition=precondition)
    sol = fb.solve(random_guess(basis, mu, np.random.default_rng(1)))
    t = sol.timings
    return {"dim": dim, "N": frame.n_particles, "C": frame.n_contacts, "mu": mu, "method": method,
            "precondition": precondition, "amg": bool(fb.precondition),
            "status": sol.status, "iterations": sol.iterations, "build_s": build,
            "setup_s": t.get("setup"), "solve_s": t.get("solve"), "polish_s": t.get("polish"),
            "total_s": t.get("total"), "rel_residual": sol.rel_residual, "message": sol.message,
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def exponent(rows, key):
    """a of key ~ C^a by least squares in log-log over the rows."""
    C = np.log([r["C"] for r in rows])
    y = np.log([r[key] for r in rows])
    return float(np.polyfit(C, y, 1)[0]) if len(rows) > 1 else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--cone-max", type=int, default=30000, help="run cone up to this many contacts")
    ap.add_argument("--dims", type=int, nargs="+", default=[3, 2], choices=(2, 3))
    ap.add_argument("--plain-max", type=int, default=0,
                    help="also run the dual without its preconditioner (precondition=none) up to this many "
                         "contacts, where auto would use it: side by side")
    ap.add_argument("--child", nargs=5, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        dim, n, mu, method, precondition = args.child
        print(json.dumps(one(int(dim), int(n), float(mu), method, precondition)))
        return
    # 3D FCC: N = 4 n^3 = 2 048, 10 976, 48 668, 97 556; 2D: N = n^2 = 10^4, 10^5, 10^6
    sizes = {3: [8, 14] + ([] if args.quick else [23, 29]), 2: [100, 316] + ([] if args.quick else [1000])}
    rows = []
    for dim, ns in ((d, sizes[d]) for d in args.dims):
        for mu in (float("inf"), 1.0):
            for n in ns:
                contacts = (6 if dim == 3 else 1.5) * (4 * n ** 3 if dim == 3 else n * n)
                cases = [("dual", "auto")] + ([("dual", "none")] if dim == 2 and contacts <= args.plain_max else [])
                cases += [("cone", "auto")] if contacts <= args.cone_max else []
                for method, precondition in cases:
                    out = subprocess.run([sys.executable, __file__, "--child", str(dim), str(n), str(mu), method,
                                          precondition],
                                         capture_output=True, text=True,
                                         env={"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1",
                                              "PATH": "/usr/bin:/bin"})
                    if out.returncode != 0:
                        print(f"{dim}D n {n} mu {mu} {method}: failed: {out.stderr.strip()[-300:]}", flush=True)
                        continue
                    r = json.loads(out.stdout.strip().splitlines()[-1])
                    rows.append(r)
                    label = method + (" amg" if r["amg"] else "")
                    print(f"{dim}D N {r['N']:>8} C {r['C']:>8} mu {mu:<4g} {label:<8} {r['status']:<9} "
                          f"it {r['iterations']:>5}  solve {r['solve_s']:8.2f} s  polish {r['polish_s'] or 0:7.2f} s  "
                          f"total {r['total_s'] or float('nan'):8.2f} s  residual {r['rel_residual']:.1e}  "
                          f"peak {r['peak_rss_mb']:.0f} MB", flush=True)
    print("exponents a (time ~ C^a), dual:")
    for dim in args.dims:
        for mu in (float("inf"), 1.0):
            sel = [r for r in rows if r["dim"] == dim and r["mu"] == mu and r["method"] == "dual"
                   and r["precondition"] == "auto" and r["status"] == "solved"]
            if len(sel) > 1:
                steps = ", ".join(f"{exponent([a, b], 'total_s'):.2f}" for a, b in zip(sel, sel[1:]))
                print(f"  {dim}D mu {mu:g}: total {exponent(sel, 'total_s'):.2f} (steps {steps}); "
                      f"solve {exponent(sel, 'solve_s'):.2f}, polish {exponent(sel, 'polish_s'):.2f}, "
                      f"iterations {exponent(sel, 'iterations'):.2f}")
    res = ROOT / "benchmarks/results"
    res.mkdir(parents=True, exist_ok=True)
    (res / "force_scaling.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
