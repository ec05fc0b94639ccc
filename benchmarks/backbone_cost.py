"""Cost of the load-bearing backbone per frame, side by side in one process: this
checkout's ``analysis.forces.backbone`` and one ``dual`` force solution of the same frame,
and optionally another checkout's backbone (``--against DIR``, e.g. a ``git worktree`` of
an earlier commit), frame after frame so that the machine's noise hits all alike.

    python benchmarks/backbone_cost.py results/default/2d/N1000/phi0.835/seed1/network.h5 \\
        --mu inf 1 --every 50 [--against /tmp/old]

Prints one line per frame and per mu (status, contacts in, rounds, seconds of each) and
the totals with their ratios; with --against also how many frames the two backbones
differ in (status or contact set).
"""

import argparse
import sys
import time
from pathlib import Path

import numpy as np


def _other_backbone(folder):
    """``backbone`` of the package in ``folder``, imported before this checkout's."""
    sys.path.insert(0, str(Path(folder).resolve()))
    from analysis.forces.backbone import backbone as other

    for name in [m for m in sys.modules if m == "analysis" or m.startswith("analysis.")]:
        del sys.modules[name]
    sys.path.pop(0)
    return other


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("networks", nargs="+")
    ap.add_argument("--mu", nargs="+", type=float, default=[float("inf")])
    ap.add_argument("--every", type=int, default=10, help="every k-th frame (and the last)")
    ap.add_argument("--against", help="another checkout whose backbone is timed beside this one")
    args = ap.parse_args()
    other = _other_backbone(args.against) if args.against else None
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from analysis.forces.backbone import backbone
    from analysis.forces.ensemble import frame_forces
    from analysis.io.network import read_network, read_strains

    totals = {"backbone": 0.0, "dual": 0.0, "other": 0.0}
    frames = differ = 0
    for path in args.networks:
        n = len(read_strains(path)[2])
        picked = sorted(set(range(0, n, args.every)) | {n - 1})
        net = read_network(path, frames=picked)
        for index, frame in zip(picked, net.frames):
            for mu in args.mu:
                t = time.perf_counter()
                bb = backbone(frame, mu)
                t_bb = time.perf_counter() - t
                t = time.perf_counter()
                frame_forces(frame, mu=mu)
                t_dual = time.perf_counter() - t
                line = (f"{path} frame {index} mu {mu:g}: {bb.status} {bb.n_contacts}/{frame.n_contacts} "
                        f"rounds {bb.rounds} backbone {t_bb:.3f} s dual {t_dual:.3f} s")
                totals["backbone"] += t_bb
                totals["dual"] += t_dual
                if other is not None:
                    t = time.perf_counter()
                    ob = other(frame, mu)
                    t_other = time.perf_counter() - t
                    totals["other"] += t_other
                    same = np.array_equal(ob.contact, bb.contact) and ob.status == bb.status
                    differ += not same
                    line += f" other {t_other:.3f} s ({ob.status}{'' if same else ', DIFFERENT backbone'})"
                frames += 1
                print(line, flush=True)
    print(f"{frames} frame-mu pairs: backbone {totals['backbone']:.1f} s, one dual solution "
          f"{totals['dual']:.1f} s (backbone / dual = {totals['backbone'] / max(totals['dual'], 1e-300):.2f})")
    if other is not None:
        print(f"other checkout's backbone {totals['other']:.1f} s (this / other = "
              f"{totals['backbone'] / max(totals['other'], 1e-300):.2f}); backbones differ in {differ} of {frames}")


if __name__ == "__main__":
    main()
