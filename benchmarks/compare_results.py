"""Two results trees of one scene, compared: the check behind "byte-identical before and
after" in docs/measurements.md.

    python benchmarks/compare_results.py OLD/results/default NEW/results/default

Every CSV, MD, JSON, TXT and TSV file outside `benchmarks/` and `logs/` (timings) is
compared byte for byte; every backbone file frame by frame by what decides it (status and
contact set; its timers, rounds and bounds may differ).  Exit status 1 if anything
differs or a file is in one tree only.
"""

import argparse
import sys
from pathlib import Path

import h5py
import numpy as np

TEXT = (".csv", ".md", ".json", ".txt", ".tsv")


def result_files(root):
    return {str(p.relative_to(root)): p for p in root.rglob("*")
            if p.is_file() and not {"benchmarks", "logs"} & set(p.relative_to(root).parts)}


def backbone_differences(a, b):
    """Frames (key, status a, status b) whose status or contact set differ; frames compared."""
    out, n = [], 0
    with h5py.File(a, "r") as x, h5py.File(b, "r") as y:
        if sorted(x["frames"]) != sorted(y["frames"]):
            return [("frames", sorted(x["frames"]), sorted(y["frames"]))], 0
        for key in x["frames"]:
            gx, gy = x["frames"][key]["backbone"], y["frames"][key]["backbone"]
            n += 1
            if gx.attrs["status"] != gy.attrs["status"] or not np.array_equal(gx["contact"][()], gy["contact"][()]):
                out.append((key, gx.attrs["status"], gy.attrs["status"]))
    return out, n


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old", type=Path)
    ap.add_argument("new", type=Path)
    args = ap.parse_args()
    old, new = result_files(args.old), result_files(args.new)
    alone = sorted(set(old) ^ set(new))
    for rel in alone:
        print(f"only in {'old' if rel in old else 'new'}: {rel}")
    both = sorted(set(old) & set(new))
    text = [r for r in both if r.endswith(TEXT)]
    differ = [r for r in text if old[r].read_bytes() != new[r].read_bytes()]
    for rel in differ:
        print(f"differs: {rel}")
    frames = bad = 0
    for rel in (r for r in both if Path(r).name.startswith("backbone_mu") and r.endswith(".h5")):
        diffs, n = backbone_differences(old[rel], new[rel])
        frames += n
        bad += len(diffs)
        for d in diffs:
            print(f"backbone differs: {rel} frame {d[0]}: {d[1]} -> {d[2]}")
    print(f"{len(text) - len(differ)} of {len(text)} text files byte-identical; "
          f"{frames - bad} of {frames} backbone frames the same; {len(alone)} files in one tree only")
    return 1 if differ or bad or alone else 0


if __name__ == "__main__":
    sys.exit(main())
