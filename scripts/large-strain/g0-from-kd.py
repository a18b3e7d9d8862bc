#!/usr/bin/env python3
"""G0 from a data sheet's post-yield stiffness Kd (docs/validation.md §11).

The element adds its own P-Δ, so the rubber's G0 is the one for which the element, at the
data sheet's axial load P and 100 % shear strain, has the stated Kd, measured as a test
report measures it: Keff = (F+ − F−)/(u+ − u−) and Qd = the mean |F| at u = 0 of the third
cycle, Kd = Keff − Qd/umax. Three cycles at 100 %, P held; G0 by the secant method from
G0 = Kd·Tr/Ab.

    python3 scripts/large-strain/g0-from-kd.py --params FILE.toml --kd KD --load P [--lrb PATH]

KD and P in the file's units (e.g. kN/mm and kN). Prints G0 and writes nothing else.
Only the standard library is used; `lrb` is target/release/lrb (build it first with
`cargo build --release -p lrb-cli`).
"""
import argparse
import csv
import io
import math
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def with_g0(text: str, g0: float) -> str:
    out, n = re.subn(r"(?m)^(\s*shear_modulus\s*=\s*)[^#\n]+", lambda m: f"{m.group(1)}{g0!r} ", text)
    if n != 1:
        sys.exit("the parameter file must have exactly one `shear_modulus = ...` line")
    return out


def measured_kd(lrb: str, text: str, tr: float, load: float) -> float:
    umax = tr
    n = 400
    rows = ["u,P"] + [f"{umax * math.sin(2 * math.pi * i / n)!r},{load!r}" for i in range(3 * n + 1)]
    with tempfile.TemporaryDirectory() as d:
        pf, hf = os.path.join(d, "p.toml"), os.path.join(d, "h.csv")
        open(pf, "w").write(text)
        open(hf, "w").write("\n".join(rows) + "\n")
        res = subprocess.run([lrb, "run", "-q", "--params", pf, "--history", hf, "--axial", "P"],
                             capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit(f"lrb run failed: {res.stderr.strip()}")
    data = list(csv.DictReader(l for l in io.StringIO(res.stdout) if not l.startswith("#")))
    last = data[2 * n:]
    u = [float(r["u"]) for r in last]
    f = [float(r["F"]) for r in last]
    keff = (max(f) - min(f)) / (max(u) - min(u))
    qd = [abs(f[i]) for i in range(len(u) - 1) if u[i] == 0.0 or u[i] * u[i + 1] < 0.0]
    return keff - sum(qd) / len(qd) / umax


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--params", required=True, help="parameter file (TOML) with a shear_modulus line")
    ap.add_argument("--kd", type=float, required=True, help="stated post-yield stiffness (file units)")
    ap.add_argument("--load", type=float, required=True, help="axial load of the stated Kd (file units; 0 if none)")
    ap.add_argument("--lrb", default=os.path.join(ROOT, "target", "release", "lrb"))
    a = ap.parse_args()
    text = open(a.params).read()
    get = lambda k: float(re.search(rf"(?m)^\s*{k}\s*=\s*([0-9.eE+-]+)", text).group(1))
    do, di = get("outer_diameter"), get("inner_diameter")
    tr = get("rubber_layer_thickness") * get("rubber_layers")
    ab = math.pi * (do * do - di * di) / 4.0
    g = [a.kd * tr / ab]
    k = [measured_kd(a.lrb, with_g0(text, g[0]), tr, a.load)]
    g.append(g[0] * a.kd / k[0])
    for _ in range(8):
        k.append(measured_kd(a.lrb, with_g0(text, g[-1]), tr, a.load))
        if abs(k[-1] / a.kd - 1.0) < 1e-4:
            break
        g.append(g[-1] + (a.kd - k[-1]) * (g[-1] - g[-2]) / (k[-1] - k[-2]))
    print(f"G0 = {g[len(k) - 1]:.6g} (Kd·Tr/Ab = {g[0]:.6g}; element's Kd at P = {a.load:g}: "
          f"{k[-1]:.6g}, stated {a.kd:g})")


if __name__ == "__main__":
    main()
