"""How many force-balance solutions per frame the force curves need, from a finished
scene that solved several per frame (workflow/scenes/solutions.yaml: 10):

    python benchmarks/solution_spread.py results/solutions [--seeds 3d=10 2d=15] [--csv spread.csv]

Per system (dim, N, phi) and mu, and per observable (<f_c>, the BCM shear stress), the
frames that every configuration solved give the variance between the solutions of one
frame (w) and between configurations (b) (analysis/observables/solution_spread.py).  It
prints w / (b + w) and, for S = 1, 2, 5 solutions, the force curve's standard error
against the one at --reference (10, the paper scene's) solutions: pooled over the frames,
and the largest of the frames' own ratios.  Then how many configurations S solutions
would need for the reference's error at the paper scene's seed counts (--seeds), and the
force-balance time of that design against the reference's (S x configurations, each
solution taking the same time).
"""

import argparse
import csv
import re
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from analysis.io.atomic import atomic_path
from analysis.observables.solution_spread import frame_values, pooled, spread_components

QUANTITIES = ("mean_force", "shear_stress")
RUN = re.compile(r"(?P<dim>[23]d)/N(?P<N>\d+)/phi(?P<phi>[\d.]+)/seed(?P<seed>\d+)/forces_mu(?P<mu>[^/]+)\.h5$")


def systems(results):
    """{(dim, N, phi, mu): [force files, one per configuration]} under ``results``."""
    out = defaultdict(list)
    for path in sorted(Path(results).rglob("forces_mu*.h5")):
        m = RUN.search(path.relative_to(results).as_posix())
        if m:
            out[(m["dim"], int(m["N"]), m["phi"], m["mu"])].append(path)
    return dict(sorted(out.items()))


def spread_rows(results, counts, reference, seeds):
    rows = []
    for (dim, N, phi, mu), paths in systems(results).items():
        for q in QUANTITIES:
            frames = {s: spread_components(v) for s, v in frame_values(paths, q).items()}
            row = {"dim": dim, "N": N, "phi": phi, "mu": mu, "quantity": q, "configurations": len(paths),
                   "frames": len(frames)}
            if frames:
                c = pooled(frames.values())
                row.update(solutions=c.n_solutions, strains=f"{min(frames):g}-{max(frames):g}",
                           within=c.within, between=c.between, within_fraction=c.within_fraction)
                n_paper = seeds.get(dim)
                for S in counts:
                    ratio = c.error_ratio(S, reference)
                    row[f"ratio_S{S}"] = ratio
                    row[f"ratio_S{S}_worst_frame"] = max(f.error_ratio(S, reference) for f in frames.values())
                    if n_paper:      # configurations for the reference's error, and the BCM time
                        n_S = int(np.ceil(n_paper * ratio ** 2))
                        row[f"configs_S{S}"] = n_S
                        row[f"bcm_time_S{S}"] = n_S * S / (n_paper * reference)
            rows.append(row)
    return rows


def print_table(rows, counts, reference, seeds):
    print(f"standard error of the force curve at S solutions / at {reference} (pooled over frames; "
          f"worst frame in brackets)")
    head = ["system", "mu", "quantity", "configs x frames", "w/(b+w)"] + [f"S={S}" for S in counts]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for r in rows:
        if not r["frames"]:
            print(f"| {r['dim']} N{r['N']} phi {r['phi']} | {r['mu']} | {r['quantity']} | "
                  f"{r['configurations']} x 0 (no frame solved by all) |" + " |" * (len(head) - 4))
            continue
        cells = [f"{r[f'ratio_S{S}']:.3f} ({r[f'ratio_S{S}_worst_frame']:.3f})" for S in counts]
        print(f"| {r['dim']} N{r['N']} phi {r['phi']} | {r['mu']} | {r['quantity']} | "
              f"{r['configurations']} x {r['frames']} ({r['strains']}) | {r['within_fraction']:.3f} | "
              + " | ".join(cells) + " |")
    if seeds:
        print(f"\nconfigurations at S solutions for the error of {reference} solutions on the paper "
              f"scene's seeds ({', '.join(f'{d}: {n}' for d, n in seeds.items())}), and the BCM time "
              f"against that design:")
        for r in rows:
            if r["frames"] and f"configs_S{counts[0]}" in r:
                cells = ", ".join(f"S={S}: {r[f'configs_S{S}']} configs, time x{r[f'bcm_time_S{S}']:.2f}"
                                  for S in counts)
                print(f"  {r['dim']} N{r['N']} phi {r['phi']} mu {r['mu']} {r['quantity']}: {cells}")


def write_csv(rows, path):
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, keys)
        w.writeheader()
        w.writerows(rows)


def _seeds(items):
    out = {}
    for item in items:
        dim, eq, n = item.partition("=")
        if dim not in ("2d", "3d") or not eq or not n.isdigit() or int(n) < 1:
            raise ValueError(f"--seeds {item!r}: expected 2d=N or 3d=N with N a positive integer")
        out[dim] = int(n)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results", type=Path, help="results/<scene> of a scene with several solutions per frame")
    ap.add_argument("--reference", type=int, default=10, help="the solutions per frame compared against")
    ap.add_argument("--solutions", type=int, nargs="+", default=[1, 2, 5], help="the counts S to price")
    ap.add_argument("--seeds", nargs="*", default=["3d=10", "2d=15"],
                    help="the paper scene's configurations per system for the BCM curves")
    ap.add_argument("--csv", type=Path, help="also write the rows here")
    a = ap.parse_args(argv)
    try:
        if not a.results.is_dir():
            raise ValueError(f"{a.results}: not a directory (expected results/<scene>)")
        if a.reference < 2 or any(S < 1 for S in a.solutions):
            raise ValueError("--reference must be >= 2 and every --solutions >= 1")
        seeds = _seeds(a.seeds)
        rows = spread_rows(a.results, a.solutions, a.reference, seeds)
        if not rows:
            raise ValueError(f"{a.results}: no force files (<dim>/N<N>/phi<phi>/seed<s>/forces_mu<mu>.h5)")
        print_table(rows, a.solutions, a.reference, seeds)
        if a.csv:
            write_csv(rows, a.csv)
    except (ValueError, OSError) as err:
        print(f"solution_spread: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
