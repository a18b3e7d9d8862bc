#!/usr/bin/env python3
"""Our element's two rubber laws side by side with OpenSees's KikuchiAikenLRB (type 1) in
one openseespy process: effective stiffness and energy dissipated per cycle against the
rubber shear strain amplitude, 25 % to 400 %, on three bearings, each at its design axial
load and at a near-zero one (docs/validation.md §10).

    .venv/bin/python scripts/large-strain/kikuchi-compare.py \
        [--csv docs/data/large-strain-kikuchi.csv] [--svg docs/img/large-strain-kikuchi.svg] \
        [--write docs/validation.md]

(after ffi/opensees/ci.sh, or pip install ./ffi/opensees into a venv with a supported
openseespy). It prints the Markdown tables; --write replaces the generated part of
docs/validation.md between the `kikuchi:begin` and `kikuchi:end` markers.

Protocol (every model the same): the axial load P as a nodal load on the top node (10
load steps, held), then displacement control of the top node's lateral DOF, top rotation
fixed: three cycles 0 -> +A -> -A -> 0 at each amplitude A = gamma Tr in increasing order,
steps of Tr/200 (0.5 % strain). Reported: the third cycle of each amplitude, Keff =
(F(+A) - F(-A))/(2A) and EDC = the loop's area (trapezoids).

Models: ours (2-D, kN-mm) with the thesis law (c = 0.25) and with the large-strain law
(`[rubber.large_strain]`, its defaults: Kikuchi et al. 2010's CKd); KikuchiAikenLRB as the
shear material of a 2-D twoNodeLink (N-m; elastic axial Kv and rotation k_theta, no P-Delta:
the uniaxial spring alone), its parameters from our bearing by compare.py's
`kikuchi_aiken_mapping` (the same Qd, post-yield and initial stiffness at 100 %).
"""

from __future__ import annotations

import argparse
import csv
import importlib.util
import json
import math
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# compare.py is the comparison's home: its Specimen, models, protocol and SVG helpers are
# reused, not copied (it imports the installed lead_rubber_opensees, not the sources).
_spec = importlib.util.spec_from_file_location("compare", ROOT / "ffi" / "opensees" / "compare.py")
compare = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare)
ops, lro = compare.ops, compare.lro

STRAINS = (0.25, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0)
CYCLES = 3  # per amplitude; the last one is reported
STEPS_PER_TR = 200  # displacement steps per Tr of travel (0.5 % strain)
NEAR_ZERO = 0.001  # near-zero axial load: this fraction of the design load
# Kikuchi's lead defaults, the rule of the 600 mm bearing's lead (docs/validation.md §10)
KIKUCHI_ALPH = 0.588e-3  # kN/mm^2: the lead's post-yield shear modulus
KIKUCHI_BETA = 13.0  # initial / post-yield stiffness


# ------------------------------------------------------------------ bearings --

def lead_from_kikuchi(params: dict, sigma_l: float, alph=KIKUCHI_ALPH, beta=KIKUCHI_BETA):
    """`params` with our lead written from Kikuchi's data (the inverse of
    compare.kikuchi_aiken_mapping): Qd = sigma_L A_L, post-yield stiffness
    Kd = ke + alph A_L/Tr, initial K1 = beta Kd; our lead then has k = K1 - ke,
    alpha k = alph A_L/Tr and (1 - alpha) k uy = Qd (Bouc-Wen n = 2, beta 0.1, gamma 0.9).
    ke = G0 Ab/Tr, Ab = pi (Do^2 - Di^2)/4, A_L = pi Di^2/4 (kN, mm)."""
    g = params["geometry"]
    do, di = g["outer_diameter"], g["inner_diameter"]
    tr = g["rubber_layer_thickness"] * g["rubber_layers"]
    ke = params["rubber"]["shear_modulus"] * math.pi * (do ** 2 - di ** 2) / 4.0 / tr
    a_l = math.pi * di ** 2 / 4.0
    kd_lead = alph * a_l / tr
    k = beta * (ke + kd_lead) - ke
    alpha = kd_lead / k
    out = json.loads(json.dumps(params))
    uy = sigma_l * a_l / ((1 - alpha) * k)
    out["lead"] = dict(stiffness=k, alpha=alpha, yield_displacement=uy, exponent=2.0,
                       beta=0.1, gamma=0.9)
    return out


def building_load_per_bearing(path: Path) -> float:
    """The building's gravity load per bearing (kN): base + storey weights over the
    bearings of its grid (the mean; the slab is rigid, so corner and edge bearings differ
    little in a static gravity analysis)."""
    b = tomllib.loads(path.read_text())
    weight = b["base"]["weight"] + sum(s["weight"] for s in b["storeys"])
    count = sum(len(g["x"]) * len(g["y"]) for g in b["bearings"])
    return weight / count


def bearings():
    """[(label, our parameters (kN-mm), design load kN, [other loads])]."""
    ex = ROOT / "docs" / "examples"
    thesis = tomllib.loads((ex / "thesis-lrb.toml").read_text())
    lrb900 = tomllib.loads((ex / "full-scale-lrb.toml").read_text())
    lrb600 = lead_from_kikuchi(
        tomllib.loads((Path(__file__).resolve().parent / "lrb600.toml").read_text()),
        sigma_l=8.7e-3)
    for p in (thesis, lrb900, lrb600):
        p.pop("name", None)
    p600 = 12.0e-3 * math.pi * 600.0 ** 2 / 4.0  # 12 MPa on the gross area pi Do^2/4
    return [
        ("thesis-lrb", thesis, 89.0, [178.0, 268.0, 356.0]),
        ("LRB900", lrb900, building_load_per_bearing(ex / "building-3d.toml"), []),
        ("LRB600", lrb600, p600, []),
    ]


def laws(params: dict) -> dict:
    """Our two rubber laws on `params`: the thesis law c = 0.25 and the large-strain law
    with its defaults (the same G0, the modulus at 0 and at 100 % respectively)."""
    thesis = json.loads(json.dumps(params))
    thesis["rubber"]["shear_softening"] = 0.25
    thesis["rubber"].pop("large_strain", None)
    large = json.loads(json.dumps(thesis))
    large["rubber"]["large_strain"] = {}
    return {"thesis law": thesis, "large-strain law": large}


# -------------------------------------------------------------------- models --

class KikuchiLink(compare.Model):
    """KikuchiAikenLRB (type 1, no MSS factors) as the shear material of a 2-D twoNodeLink
    in N, m: axial Elastic Kv, rotation Elastic k_theta; twoNodeLink adds no P-Delta, so
    this is the uniaxial spring alone."""

    name = "KikuchiAikenLRB"
    si = True

    def build(self):
        s = self.s
        ops.uniaxialMaterial("Elastic", 401, s.Kv * 1e6)  # kN/mm -> N/m
        compare.kikuchi_aiken_lrb(402, s)
        ops.uniaxialMaterial("Elastic", 403, s.k_theta)  # kN mm/rad -> N m/rad (x 1)
        ops.element("twoNodeLink", 1, 1, 2, "-mat", 401, 402, 403, "-dir", 1, 2, 3)


def models(label: str, params: dict):
    """[(model name, Model)] of a bearing: ours with each law (2-D), KikuchiAikenLRB."""
    out = []
    for law, p in laws(params).items():
        spec = compare.Specimen(label, p)
        out.append((f"ours, {law}", compare.TensionOurs(spec, f"ours, {law}", dict(params=p))))
    spec = compare.Specimen(label, laws(params)["large-strain law"])
    out.append((KikuchiLink.name, KikuchiLink(spec)))
    return out


# ------------------------------------------------------------------ protocol --

def run(m: compare.Model, p_axial: float, tr: float, strains=STRAINS):
    """{strain (of `strains`): dict(Keff kN/mm, EDC kN mm, F+ and F- at +-A kN, Fmax |F| kN,
    w mm)} of the reported cycle of each amplitude done, and a note (where it stopped, or "")."""
    if not compare.setup(m, p_axial):
        return {}, "the axial load did not converge"
    out = {}
    for gamma in strains:
        path = compare.cyclic_path([gamma * tr], 1, tr / STEPS_PER_TR)
        for c in range(CYCLES):  # every cycle starts and ends at u = 0
            start = m.read()
            rec, _, failed = compare.push(m, path)
            if failed is not None:
                return out, (f"no convergence at {100 * gamma:g} %, cycle {c + 1}, "
                             f"u = {path[failed]:.1f} mm")
        pts = [start] + rec  # the last cycle, a closed loop
        area = sum(0.5 * (f0 + f1) * (u1 - u0)
                   for (u0, f0, _), (u1, f1, _) in zip(pts, pts[1:]))
        up = max(pts, key=lambda r: r[0])
        dn = min(pts, key=lambda r: r[0])
        out[gamma] = dict(keff=(up[1] - dn[1]) / (up[0] - dn[0]), edc=area, f_pos=up[1],
                          f_neg=dn[1], f_max=max(abs(r[1]) for r in pts),
                          w=max(r[2] for r in pts))
    return out, ""


# ------------------------------------------------------------------- results --

def c_heq(gamma: float) -> float:
    """KikuchiAikenLRB type 1's equivalent-damping factor on the bilinear loop's
    (calcCHeqType1): 1 up to 200 %, 1 + 0.036375 (gamma - 2)^2 past it. The loop's area
    scales with it, so EDC (1 - 1/CHeq) is the energy its rubber-damping growth adds."""
    return 1.0 if gamma < 2.0 else 1.0 + 0.036375 * (gamma - 2.0) ** 2


def compute():
    """[dict(bearing, P, load, model, strain, keff, edc, f_pos, f_neg, f_max, w, note)], and
    the bearings' Specimens and loads (for the tables)."""
    rows, info = [], {}
    for label, params, p_design, others in bearings():
        loads = [("near-zero", NEAR_ZERO * p_design), ("design", p_design)]
        loads += [("thesis", p) for p in others]
        info[label] = (compare.Specimen(label, laws(params)["large-strain law"]), p_design,
                       compare.kikuchi_aiken_mapping(compare.Specimen(label, params)))
        for load, p in loads:
            for name, m in models(label, params):
                res, note = run(m, p, m.s.Tr)
                print(f"{label} P = {p:.4g} kN {name}: {len(res)} amplitudes {note}",
                      file=sys.stderr)
                for gamma in STRAINS:
                    r = res.get(gamma)
                    rows.append(dict(bearing=label, P=p, load=load, model=name, strain=gamma,
                                     note="" if r else note, **(r or {})))
    return rows, info


def write_csv(rows, path: Path):
    keys = ["bearing", "load", "P_kN", "model", "strain_percent", "Keff_kN_per_mm",
            "EDC_kN_mm", "F_pos_kN", "F_neg_kN", "F_max_kN", "w_max_mm", "note"]
    with open(path, "w", newline="") as f:
        f.write("# Generated by scripts/large-strain/kikuchi-compare.py (docs/validation.md "
                "§10): third cycle of three at each amplitude; F at +-A; w = the largest "
                "shortening in the cycle.\n")
        out = csv.writer(f, lineterminator="\n")
        out.writerow(keys)
        for r in rows:
            num = [r.get(k) for k in ("keff", "edc", "f_pos", "f_neg", "f_max", "w")]
            out.writerow([r["bearing"], r["load"], f"{r['P']:.6g}", r["model"],
                          f"{100 * r['strain']:g}"] + ["" if x is None else f"{x:.6g}"
                                                       for x in num] + [r["note"]])
    print(f"wrote {path}", file=sys.stderr)


def lookup(rows):
    return {(r["bearing"], r["load"], r["P"], r["model"], r["strain"]): r for r in rows}


# ------------------------------------------------------------------ Markdown --

OURS = ("ours, thesis law", "ours, large-strain law")
KIK = KikuchiLink.name


def _ratio(num, den, key):
    if num is None or den is None or key not in num or key not in den:
        return None
    return num[key] / den[key]


def _pc(x):
    return "–" if x is None else f"{100 * (x - 1):+.1f} %"


def markdown(rows, info):
    t = lookup(rows)
    lines = []
    add = lines.append
    add("Mapping (compare.py's `kikuchi_aiken_mapping`; kN, mm):\n")
    add("| bearing | Ab mm² | Tr mm | G0 MPa | ke kN/mm | our lead k kN/mm, α, uy mm | Qd kN "
        "| KikuchiAikenLRB ap mm², tp MPa, alph MPa, beta | design P kN (σ on Ab) "
        "| near-zero P kN |")
    add("|---|---|---|---|---|---|---|---|---|---|")
    for label, (s, p, k) in info.items():
        add(f"| {label} | {s.Ab:.0f} | {s.Tr:g} | {s.G * 1e3:g} | {s.ks:.4f} | {s.k_lead:.4g}, "
            f"{s.alpha:.4g}, {s.uy:.4g} | {s.Qd:.2f} | {k['ap'] * 1e6:.0f}, {k['tp'] * 1e-6:.2f}, "
            f"{k['alph'] * 1e-6:.3f}, {k['beta']:.2f} | {p:.0f} ({p / s.Ab * 1e3:.2f} MPa) "
            f"| {NEAR_ZERO * p:.3g} |")
    add("")
    for label, (s, p_design, _) in info.items():
        pz = NEAR_ZERO * p_design
        add(f"**{label}**: ratios ours/KikuchiAikenLRB − 1 (Keff, EDC) at the near-zero load "
            f"({pz:.3g} kN) and at the design load ({p_design:.0f} kN); KikuchiAikenLRB's own "
            "values (they do not depend on P); ΔEDC = the EDC its damping growth past 200 % "
            "adds, EDC·(1 − 1/CHeq), as a share of our large-strain law's EDC at the "
            "near-zero load, and as equivalent damping Δheq = ΔEDC/(2π·Keff·A²).\n")
        add("| strain | Keff thesis law, P≈0 | Keff large-strain, P≈0 | EDC thesis law, P≈0 "
            "| EDC large-strain, P≈0 | Keff thesis law, design | Keff large-strain, design "
            "| EDC thesis law, design | EDC large-strain, design | Kikuchi Keff kN/mm "
            "| Kikuchi EDC kN·mm | ΔEDC / ours (Δheq) |")
        add("|---|" + "---|" * 11)
        for g in STRAINS:
            cells = []
            for load, p in (("near-zero", pz), ("design", p_design)):
                kik = t.get((label, load, p, KIK, g))
                for key in ("keff", "edc"):
                    for name in OURS:
                        cells.append(_pc(_ratio(t.get((label, load, p, name, g)), kik, key)))
            kik = t[(label, "near-zero", pz, KIK, g)]
            ours = t[(label, "near-zero", pz, OURS[1], g)]
            d_edc = kik["edc"] * (1 - 1 / c_heq(g))
            d_heq = d_edc / (2 * math.pi * kik["keff"] * (g * s.Tr) ** 2)
            add(f"| {100 * g:g} % | " + " | ".join(cells) + f" | {kik['keff']:.4g} | "
                f"{kik['edc']:.4g} | {100 * d_edc / ours['edc']:.1f} % "
                f"({100 * d_heq:.2f} points) |")
        notes = sorted({(r["P"], r["model"], r["note"]) for r in rows
                        if r["bearing"] == label and r["note"]})
        for p, name, note in notes:
            add(f"\n({name}, P = {p:g} kN: {note}; '–' from there on)")
        add("")
    add("**P-Δ alone**: ours (large-strain law) at the design load / ours at the near-zero "
        "load − 1, Keff / EDC\n")
    add("| strain | " + " | ".join(info) + " |")
    add("|---|" + "---|" * len(info))
    for g in STRAINS:
        cells = []
        for label, (_, p_design, _) in info.items():
            d = t.get((label, "design", p_design, OURS[1], g))
            z = t.get((label, "near-zero", NEAR_ZERO * p_design, OURS[1], g))
            cells.append(f"{_pc(_ratio(d, z, 'keff'))} / {_pc(_ratio(d, z, 'edc'))}")
        add(f"| {100 * g:g} % | " + " | ".join(cells) + " |")
    add("")
    others = sorted({r["P"] for r in rows if r["load"] == "thesis"})
    if others:
        add("**thesis-lrb at the thesis's other loads**: Keff / EDC ratio ours (large-strain "
            "law) / KikuchiAikenLRB − 1\n")
        add("| strain | " + " | ".join(f"P = {p:.0f} kN" for p in others) + " |")
        add("|---|" + "---|" * len(others))
        for g in STRAINS:
            cells = []
            for p in others:
                o = t.get(("thesis-lrb", "thesis", p, OURS[1], g))
                k = t.get(("thesis-lrb", "thesis", p, KIK, g))
                cells.append(f"{_pc(_ratio(o, k, 'keff'))} / {_pc(_ratio(o, k, 'edc'))}")
            add(f"| {100 * g:g} % | " + " | ".join(cells) + " |")
        add("")
    return "\n".join(lines)


# -------------------------------------------------------------------- figure --

_STYLE = {OURS[0]: "#1f77b4", OURS[1]: "#2ca02c", KIK: "#d62728"}


def figure(rows, info, path: Path):
    """Keff (top row) and EDC (bottom row) against the strain, one column per bearing:
    ours with each law and KikuchiAikenLRB, solid at the design load, dashed near zero
    (KikuchiAikenLRB does not depend on P: one curve)."""
    t = lookup(rows)
    panels = {"keff": [], "edc": []}
    for label, (_, p_design, _) in info.items():
        for key in panels:
            curves = []
            for load, p, dash in (("near-zero", NEAR_ZERO * p_design, "6,3"),
                                  ("design", p_design, "")):
                for name in OURS + (KIK,):
                    if name == KIK and load == "design":
                        continue
                    pts = [(100 * g, t[(label, load, p, name, g)][key]) for g in STRAINS
                           if key in t[(label, load, p, name, g)]]
                    tag = "" if name == KIK else f", {load} P"
                    curves.append((f"{name}{tag}", pts, _STYLE[name], dash if name != KIK else ""))
            panels[key].append((f"{label} (design P = {p_design:.0f} kN)", curves))
    compare.svg_plot(panels["keff"] + panels["edc"], path,
                     "Keff and EDC against the rubber shear strain: ours and KikuchiAikenLRB "
                     "(third cycle)", ylabel=["Keff = (F+ − F−)/(2A) (kN/mm)",
                                              "EDC, energy per cycle (kN·mm)"],
                     xlabel="shear strain amplitude A/Tr (%)", origin=False,
                     columns=len(info))
    print(f"wrote {path}", file=sys.stderr)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--csv", type=Path, help="write the results here (CSV)")
    ap.add_argument("--svg", type=Path, help="write the figure here (SVG)")
    ap.add_argument("--write", type=Path, help="replace the generated part of this file")
    args = ap.parse_args(argv)
    lro.set_warnings(False)
    t0 = time.perf_counter()
    rows, info = compute()
    md = markdown(rows, info)
    cmd = "scripts/large-strain/kikuchi-compare.py"
    md += (f"\n_Generated by `{cmd}` with openseespy (openseespylinux) "
           f"{lro.library().release} in {time.perf_counter() - t0:.0f} s._\n")
    if args.csv:
        write_csv(rows, args.csv)
    if args.svg:
        figure(rows, info, args.svg)
    print(md)
    if args.write:
        compare.replace_section(args.write, md, "kikuchi")


if __name__ == "__main__":
    main()
