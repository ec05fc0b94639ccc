"""What accuracy costs in time: force balance on steady-state networks.

    python benchmarks/force_cost.py NET.h5 [NET.h5 ...] [--frame -1] [--dense]

For each network (its frame ``--frame``) and mu in (inf, 1), side by side in one run:
* ``dual`` (the default method: L-BFGS on the dual of the projection + polish);
* ``cone`` (the same projection by Clarabel's own API + polish) at Clarabel tolerances
  1e-6, 1e-8, 1e-10: residual before and after the polish, seconds in set-up, the
  interior-point solve and the polish;
* ``cvxpy`` (the same projection as a readable cvxpy model, solved by Clarabel + polish;
  its set-up is the model's construction, its first solve includes canonicalisation);
* ``nullspace`` (dense SVD of M, then L-BFGS-B) and ``direct`` (L-BFGS-B on |MF|^2);
* with ``--dense``: the paper's baseline, the dense eigen-decomposition of H = M^T M.
Then the cost per solution of an ensemble of 5 (set-up reused).  Results go to
``benchmarks/results/force_cost.json`` and a figure ``force_cost.png`` (relative residual
vs seconds).  Networks: any file of ``python -m analysis import-lammps``, e.g. the
steady state of ``results/<scene>/3d/N2000/phi0.630/seed1/network.h5``.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from analysis.forces.balance import ForceBalance, random_guess  # noqa: E402
from analysis.forces.equilibrium import (  # noqa: E402
    contact_basis,
)
from analysis.io.network import read_network  # noqa: E402


def one(fb, guess, label):
    sol = fb.solve(guess)
    t = sol.timings
    return {"method": label, "status": sol.status, "seconds": t.get("total", float("nan")),
            "setup_s": t.get("setup"), "solve_s": t.get("solve"), "polish_s": t.get("polish"),
            "iterations": sol.iterations, "rel_residual": sol.rel_residual,
            "rel_residual_unpolished": sol.residual_unpolished / sol.scale}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("networks", nargs="+")
    ap.add_argument("--frame", type=int, default=-1)
    ap.add_argument("--dense", action="store_true", help="also the paper's dense eigh(M^T M)")
    ap.add_argument("--skip-nullspace", action="store_true")
    args = ap.parse_args()
    out = []
    for path in args.networks:
        net = read_network(path)
        frame = net.frames[args.frame]
        basis = contact_basis(frame)
        case = {"network": str(path), "N": frame.n_particles, "C": frame.n_contacts, "dim": net.dim}
        for mu in (float("inf"), 1.0):
            guess = random_guess(basis, mu, np.random.default_rng(1))
            rows = []
            rows.append(one(ForceBalance(basis, mu=mu, method="dual"), guess, "dual (default)"))
            for tol in (1e-6, 1e-8, 1e-10):
                rows.append(one(ForceBalance(basis, mu=mu, method="cone", tol=tol), guess, f"cone tol={tol:g}"))
            rows.append(one(ForceBalance(basis, mu=mu, method="cvxpy"), guess, "cvxpy"))
            fb = ForceBalance(basis, mu=mu, method="dual")
            if not args.skip_nullspace:
                rows.append(one(ForceBalance(basis, mu=mu, method="nullspace"), guess, "nullspace"))
            rows.append(one(ForceBalance(basis, mu=mu, method="direct"), guess, "direct"))
            if args.dense:
                t0 = time.perf_counter()
                H = (fb.M.T @ fb.M).toarray()
                w, _ = np.linalg.eigh(H)
                rows.append({"method": "paper: dense eigh(M^T M)", "seconds": time.perf_counter() - t0,
                             "null_space_dim": int(np.sum(w < w.max() * 1e-12))})
            t0 = time.perf_counter()
            rng = np.random.default_rng(2)
            ens = [fb.solve(random_guess(basis, mu, rng)) for _ in range(5)]
            rows.append({"method": "dual ensemble of 5", "seconds_per_solution": (time.perf_counter() - t0) / 5,
                         "statuses": [s.status for s in ens]})
            for r in rows:
                print(json.dumps({**case, "mu": mu, **r}), flush=True)
            out.append({**case, "mu": "inf" if not np.isfinite(mu) else mu, "rows": rows})
    res = ROOT / "benchmarks/results"
    res.mkdir(parents=True, exist_ok=True)
    (res / "force_cost.json").write_text(json.dumps(out, indent=1))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for case in out:
        for r in case["rows"]:
            if "rel_residual" in r and r.get("seconds"):
                ax.loglog(r["seconds"], max(r["rel_residual"], 1e-17), "o")
                ax.annotate(f"{r['method']} N={case['N']} mu={case['mu']}", (r["seconds"], max(r["rel_residual"], 1e-17)), fontsize=5)
    ax.set_xlabel("seconds per solution")
    ax.set_ylabel("max per-particle residual / <f_c>")
    fig.tight_layout()
    fig.savefig(res / "force_cost.png", dpi=150)


if __name__ == "__main__":
    main()
