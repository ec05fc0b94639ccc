"""Two initial-state protocols side by side on the same 2D runs: the rigidity percolation
thresholds (pooled over seeds, P = 1/2 in strain and in Z_all, with the binomial error)
and each seed's Z_all at strain 0 and over the last quarter of the strain.

    python benchmarks/compare_protocols.py \
        "results/finite_size@insertion=rsa,compress_steps=400000,hold_steps=50000/2d/N2000/phi0.820" \
        results/finite_size/2d/N2000/phi0.820

Each argument is a density folder with seed*/series.csv and percolation/ (the percolation
rule's tables over its seeds). Prints one table: each quantity for A, for B, and B - A
with the combined error; |B - A| within 2 errors is printed as "same within 2 sigma".
"""

import argparse
import glob
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
from analysis.io.table import read_table  # noqa: E402
from analysis.observables.claims import pooled_threshold  # noqa: E402
from analysis.observables.verdicts import Estimate  # noqa: E402
from analysis.observables.finite_size import KINDS  # noqa: E402


def summary(folder):
    """{quantity: Estimate} of one density folder."""
    folder = Path(folder)
    series = [read_table(p) for p in sorted(glob.glob(str(folder / "seed*/series.csv")))]
    if not series:
        raise SystemExit(f"compare_protocols: no seed*/series.csv under {folder}")
    missing = [name for name in ("percolation_strain.csv", "percolation_z.csv")
               if not (folder / "percolation" / name).is_file()]
    if missing:
        raise SystemExit(f"compare_protocols: {folder}/percolation/ lacks {', '.join(missing)} "
                         f"(run the percolation rule for this density first)")
    by_strain = read_table(folder / "percolation/percolation_strain.csv")
    by_z = read_table(folder / "percolation/percolation_z.csv")
    n = len(series)
    out = {}
    for kind, column in KINDS:
        out[f"{kind}: strain at P = 1/2"] = pooled_threshold(by_strain["strain"], by_strain[column], n)
        out[f"{kind}: Z_all at P = 1/2"] = pooled_threshold(by_z["z"], by_z[column], n)
    out["Z_all at strain 0"] = Estimate.of([s["z_all"][0] for s in series])
    out["Z_all, last quarter of the strain"] = Estimate.of(
        [float(np.mean(s["z_all"][s["strain"] >= 0.75 * s["strain"][-1]])) for s in series])
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", help="density folder of protocol A")
    ap.add_argument("b", help="density folder of protocol B")
    args = ap.parse_args(argv)
    a, b = summary(args.a), summary(args.b)
    print(f"A: {args.a}\nB: {args.b}\n")
    print(f"| quantity | A | B | B - A |\n|---|---|---|---|")
    for key in a:
        ea, eb = a[key], b[key]
        d = eb.value - ea.value
        err = math.sqrt(np.nan_to_num(ea.error) ** 2 + np.nan_to_num(eb.error) ** 2)
        same = "same within 2 sigma" if abs(d) <= 2 * err else "differs"
        print(f"| {key} | {ea.text()} | {eb.text()} | {d:+.3g} +- {err:.2g} ({same}) |")


if __name__ == "__main__":
    main()
