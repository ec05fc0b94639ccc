"""Warm starts of the dual solver along an AQS strain path: cold against warm, per frame.

    python benchmarks/warm_start.py NET.h5 --frames 200:400 --mu 1

Consecutive frames of an AQS run share most contacts, so the previous frame's dual
multipliers (one per particle and component: a displacement-like field) are a natural
starting point for the next frame's projection.  A warm start only makes sense when the
projection's target is the same from frame to frame: the initial guess is then fixed
per pair of particles (a hash of the pair and the seed: f_n in (0, 2), f_t inside the
cone), not drawn anew per frame as ``python -m analysis forces`` does.  Three modes on
the same frames, one after the other, one BLAS thread:

  cold-random   a fresh random guess per frame (today's semantics), multipliers from 0
  cold-pair     the per-pair guess, multipliers from 0
  warm-pair     the per-pair guess, multipliers from the previous frame's solution

Per mode: dual iterations and seconds per frame (mean, median), the polished relative
residual (the same polish as every solution), and how much the problem changes between
frames (contacts lost and gained, |F_k - F_{k-1}| / |F_{k-1}| on the common contacts,
the starting gradient warm / cold).  Results: ``benchmarks/results/warm_start.json``.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from threadpoolctl import threadpool_limits  # noqa: E402

from analysis.forces import balance  # noqa: E402
from analysis.forces.methods import dual  # noqa: E402
from analysis.forces.equilibrium import contact_basis, equilibrium_matrix, max_residual  # noqa: E402
from analysis.forces.friction import Friction, contact_norm_mean  # noqa: E402
from analysis.forces.polish import polish  # noqa: E402
from analysis.io.network import read_network  # noqa: E402


def _hash_uniform(i, j, n, k, seed):
    """A uniform number in [0, 1) fixed by the pair (i, j), the component k and the seed
    (splitmix64 of one integer)."""
    with np.errstate(over="ignore"):
        x = ((i.astype(np.uint64) * np.uint64(n) + j.astype(np.uint64)) * np.uint64(4) + np.uint64(k)
             + np.uint64(seed) * np.uint64(0x9E3779B97F4A7C15))
        x = (x ^ (x >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
        x = (x ^ (x >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
        x = x ^ (x >> np.uint64(31))
    return (x >> np.uint64(11)).astype(float) / float(2 ** 53)


def pair_guess(basis, n_particles, mu, seed=1):
    """The initial guess fixed per pair: the distribution of ``balance.random_guess``."""
    i, j = basis.contacts[:, 0], basis.contacts[:, 1]
    fn = 2.0 * _hash_uniform(i, j, n_particles, 0, seed)
    mag = min(float(mu), 1.0) * fn * _hash_uniform(i, j, n_particles, 1, seed)
    angle = 2 * np.pi * _hash_uniform(i, j, n_particles, 2, seed)
    ft = [mag * np.cos(angle)] if basis.dim == 2 else [mag * np.cos(angle), mag * np.sin(angle)]
    return np.concatenate([fn] + ft)


def run(path, frames, mu, seed=1):
    net = read_network(path, frames=frames)
    N, D = net.frames[0].n_particles, net.dim
    friction = Friction(D, mu)
    rng = np.random.default_rng(seed)
    out = {}
    prev = None          # (pairs -> index, F, lam) of the previous frame, warm-pair mode
    changes = []
    for mode in ("cold-random", "cold-pair", "warm-pair"):
        rows = []
        prev = None
        for frame in net.frames:
            basis = contact_basis(frame)
            M = equilibrium_matrix(basis)
            C = basis.n_contacts
            F0 = balance.random_guess(basis, mu, rng) if mode == "cold-random" else pair_guess(basis, N, mu, seed)
            F0 = F0 / contact_norm_mean(F0, D, C)
            lam0 = prev[2] if (mode == "warm-pair" and prev is not None) else None
            t0 = time.perf_counter()
            with threadpool_limits(limits=1, user_api="blas"):
                F, _, nit, state, lam = dual.solve_dual(M, F0, friction, C, lam0=lam0)
                t1 = time.perf_counter()
                Fp, res, _, ok, _ = polish(F, M, basis, friction, 1.0)
            t2 = time.perf_counter()
            mean = contact_norm_mean(Fp, D, C)
            rows.append({"iterations": nit, "state": state, "solve_s": t1 - t0, "polish_s": t2 - t1,
                         "rel_residual": max_residual(Fp, basis) / mean if mean > 0 else 0.0, "polished": ok})
            pairs = {tuple(p): k for k, p in enumerate(basis.contacts.tolist())}
            if mode == "warm-pair" and prev is not None:
                common = [(k, prev[0][p]) for p, k in pairs.items() if p in prev[0]]
                a = F.reshape(D, C)[:, [k for k, _ in common]]
                b = prev[1].reshape(D, -1)[:, [k for _, k in common]]
                cold_g = np.abs(M @ dual.project_admissible(F0, friction, D, C)).max()
                warm_g = np.abs(M @ dual.project_admissible(F0 - M.T @ prev[2], friction, D, C)).max()
                changes.append({"lost": len(prev[0]) - len(common), "gained": C - len(common), "contacts": C,
                                "rel_change": float(np.linalg.norm(a - b) / np.linalg.norm(b)),
                                "start_gradient_warm_over_cold": float(warm_g / cold_g)})
            prev = (pairs, F, lam)
        it = np.array([r["iterations"] for r in rows], float)
        sec = np.array([r["solve_s"] + r["polish_s"] for r in rows])
        out[mode] = {"frames": len(rows), "iterations_mean": float(it.mean()), "iterations_median": float(np.median(it)),
                     "seconds_mean": float(sec.mean()), "seconds_median": float(np.median(sec)),
                     "solve_seconds_mean": float(np.mean([r["solve_s"] for r in rows])),
                     "max_rel_residual": float(max(r["rel_residual"] for r in rows)),
                     "not_converged": sum(r["state"] != "converged" for r in rows)}
        print(f"{mode:12} {len(rows)} frames: iterations {it.mean():7.1f} (median {np.median(it):.0f}), "
              f"{sec.mean():.4f} s per frame (solve {out[mode]['solve_seconds_mean']:.4f}), "
              f"max polished residual {out[mode]['max_rel_residual']:.1e}", flush=True)
    ch = {k: float(np.median([c[k] for c in changes])) for k in changes[0]} if changes else {}
    if ch:
        print(f"between frames (median): contacts {ch['contacts']:.0f}, lost {ch['lost']:.0f}, gained "
              f"{ch['gained']:.0f}; |F_k - F_k-1| / |F_k-1| = {ch['rel_change']:.3f}; starting gradient "
              f"warm / cold = {ch['start_gradient_warm_over_cold']:.2f}")
    return {"network": str(path), "frames": [frames[0], frames[-1]], "n_particles": N, "dim": D, "mu": mu,
            "modes": out, "between_frames_median": ch}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("network")
    p.add_argument("--frames", default="0:50", help="A:B, consecutive network frames A .. B-1")
    p.add_argument("--mu", type=float, default=1.0)
    p.add_argument("-o", "--output", default=str(ROOT / "benchmarks/results/warm_start.json"))
    args = p.parse_args(argv)
    a, b = (int(x) for x in args.frames.split(":"))
    result = run(args.network, list(range(a, b)), args.mu)
    results = json.loads(Path(args.output).read_text()) if Path(args.output).exists() else []
    results.append(result)
    Path(args.output).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
