"""Rigidity cost: pebble game, rigid clusters and percolation vs N at Z ~ 3.

    python benchmarks/rigidity_cost.py            # N = 2000, 2e4, 1e5, 1e6
    python benchmarks/rigidity_cost.py --quick    # up to 1e5

Networks: periodic triangular lattices of discs with each contact kept with probability
0.5 (Z = 3, the frictional isostatic point, where rigid clusters percolate).  Each N
runs in its own process (peak resident memory from getrusage), one after the other, on
one core (numba code is single-threaded); the numba compilation is done before timing.
"""

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def one(n_side, keep, seed):
    sys.path.insert(0, str(ROOT))
    from analysis.rigidity.clusters import load_compiled, rigidity
    from analysis.rigidity.lattices import diluted_triangular
    load_compiled()                                               # compile / load the cache
    frame = diluted_triangular(n_side, n_side, keep, seed=seed)
    t0 = time.perf_counter()
    r = rigidity(frame)
    total = time.perf_counter() - t0
    return {"N": frame.n_particles, "Z": 2 * frame.n_contacts / frame.n_particles,
            "total_s": total, **{f"{k}_s": v for k, v in r.timings.items()},
            "n_redundant": r.n_redundant, "largest_cluster": int(r.cluster_sizes.max()) if r.n_clusters else 0,
            "percolates_rigid_all": r.flags()["percolates_rigid_all"],
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--keep", type=float, default=0.5)
    ap.add_argument("--child", type=int, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(one(args.child, args.keep, 1)))
        return
    sides = [45, 141, 316] + ([] if args.quick else [1000])
    rows = []
    for side in sides:
        out = subprocess.run([sys.executable, __file__, "--child", str(side), "--keep", str(args.keep)],
                             check=True, capture_output=True, text=True, env={"OMP_NUM_THREADS": "1",
                                                                              "PATH": "/usr/bin:/bin"})
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
        r = rows[-1]
        print(f"N {r['N']:>8}  Z {r['Z']:.3f}  game {r['game_s']:.3f} s  clusters {r['clusters_s']:.3f} s  "
              f"percolation {r['percolation_s']:.3f} s  total {r['total_s']:.3f} s  peak {r['peak_rss_mb']:.0f} MB",
              flush=True)
    for a, b in zip(rows, rows[1:]):
        print(f"N x {b['N'] / a['N']:.1f}: time x {b['total_s'] / a['total_s']:.1f}")
    res = ROOT / "benchmarks/results"
    res.mkdir(parents=True, exist_ok=True)
    (res / "rigidity_cost.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
