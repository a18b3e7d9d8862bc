#!/usr/bin/env python3
"""Record-by-record table of the sample building with and without the large-strain rubber
law (docs/validation.md §12) from the CSVs of scripts/building-runs.sh.

    python3 scripts/large-strain/building-compare.py OFF.csv ON.csv [NO-STIFFENING.csv]

OFF: the thesis law (docs/data/building-runs.csv); ON: the large-strain law; the optional
third: the large-strain law with `stiffening = 0` (its softening alone). Prints a Markdown
table per scale (1 and 2) and the medians of the ratios ON/OFF.
"""
import csv
import statistics
import sys


def rows(path):
    with open(path) as f:
        return {(r["record"], r["scale"]): r for r in csv.DictReader(l for l in f if not l.startswith("#"))}


def num(r, k):
    try:
        return float(r[k])
    except (KeyError, ValueError):
        return float("nan")


def shear(r):
    return max(num(r, "peak_base_shear_x_W"), num(r, "peak_base_shear_y_W"))


def limits(r):
    names = sorted({x.split("@")[0] for x in r.get("limit_states", "").split()})
    return " ".join(names) if names else "–"


def main():
    runs = [rows(p) for p in sys.argv[1:]]
    labels = ["thesis law", "large-strain", "no stiffening"][: len(runs)]
    for scale in ("1", "2"):
        keys = sorted(k for k in runs[1] if k[1] == scale)
        print(f"\n**{scale}× the recorded accelerations**\n")
        head = "| record | " + " | ".join(f"disp. (mm) {l}" for l in labels) + " | " + \
            " | ".join(f"V/W {l}" for l in labels) + " | limit states " + " / ".join(labels) + " |"
        print(head)
        print("|" + "---|" * (1 + 2 * len(runs) + 1))
        dr, vr = [], []
        for k in keys:
            rs = [r.get(k) for r in runs]
            if any(r is None for r in rs):
                continue
            disp = [num(r, "peak_base_displacement_mm") for r in rs]
            v = [shear(r) for r in rs]
            ends = ["" if r["end"] == "completed" else f" ({r['end']})" for r in rs]
            dr.append(disp[1] / disp[0])
            vr.append(v[1] / v[0])
            print(f"| {k[0]} | " + " | ".join(f"{d:.0f}{e}" for d, e in zip(disp, ends)) + " | " +
                  " | ".join(f"{x:.3f}" for x in v) + " | " + " / ".join(limits(r) for r in rs) + " |")
        print(f"\nmedian ratio large-strain / thesis law: displacement {statistics.median(dr):.3f} "
              f"(range {min(dr):.2f}–{max(dr):.2f}), base shear {statistics.median(vr):.3f} "
              f"(range {min(vr):.2f}–{max(vr):.2f}), {len(dr)} records")


if __name__ == "__main__":
    main()
