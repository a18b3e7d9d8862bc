#!/usr/bin/env python3
"""Side-by-side comparison of our element with OpenSees's own bearing elements, in the
same openseespy process, on the thesis specimens (Lalwani 2017; Sanchez et al. 2013).

    .venv/bin/python ffi/opensees/compare.py [--repeats 5] [--write docs/opensees.md]
    .venv/bin/python ffi/opensees/compare.py tension [--figures docs/img] [--write docs/opensees.md]

(after ffi/opensees/ci.sh, or pip install ./ffi/opensees into a venv with a supported
openseespy). It prints Markdown; --write replaces the generated section of docs/opensees.md
(between the `compare:begin` and `compare:end` markers).

What is compared (units kN, mm, s; KikuchiBearing's materials need SI, so its model is
built in N, m and converted):

1. Critical points at constant P = 89, 178, 268, 356 kN: P as a nodal load, then a
   monotonic push u = 0 -> 150 mm in 1 mm steps by displacement control, top rotation
   fixed. Fcr and ucr are the maximum of the lateral force and where it is (parabola
   through the largest sample and its neighbours), against thesis Tables 5-1/5-2.
2. Past the critical point: at P = 268 kN (LRB) the push to 150 mm and two full cycles
   +/-150 mm: the vertical displacement at the end of the push, its extremes, and whether
   the cycle returns to its start (w and F at u = 0 after cycle 1 and after cycle 2).
3. Cost on the cyclic protocol P = 178 kN, 25/50/100/150 mm, two cycles each, 1 mm steps:
   wall time per step, Newton iterations per step, and the element's own cost per state
   determination in excess of an elastic twoNodeLink run of the same dimension; medians
   of --repeats paired runs (element, link, element, link, ...).

`tension` runs the tension protocol instead: on the thesis LRB and the 900 mm
LRB of docs/examples/full-scale-lrb.toml, at u = 0 and u = 0.5 Do, the top plate pulled to
5 uc0, let back, pulled to 10 uc0, let back and pushed to -3 uc0 (uc0 = 3 G0 Ab/Kv0, the
elastic cavitation displacement), for ours (the default Kumar law with damage, and the
preset's or file's own law) and LeadRubberX/ElastomericX with cavitation on (tag1 = 1);
--figures writes the P-w plots (SVG), --write the section between `compare-tension:begin`
and `compare-tension:end`.

The parameter mapping is derived here from the specimens' own parameters (liblrb's flat
values and derived quantities); docs/opensees.md tabulates it.
"""

from __future__ import annotations

import argparse
import csv
import ctypes
import json
import math
import os
import statistics
import sys
import time
from pathlib import Path



def _parser() -> argparse.ArgumentParser:
    """The command line: the description is the docstring's first sentence, the rest of
    it the epilog, so --help tells the whole story (and answers without openseespy)."""
    doc = __doc__.strip()
    first, _, rest = doc.partition("\n\n")
    ap = argparse.ArgumentParser(
        description=" ".join(first.split()),
        epilog=rest,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("protocol", nargs="?", default="bearing", choices=("bearing", "tension"),
                    help="bearing: critical points, past them, cost (default); tension: "
                    "the tension protocol")
    ap.add_argument("--repeats", type=int, default=5, help="paired runs per element (median)")
    ap.add_argument("--write", type=Path, help="replace the generated section of this file")
    ap.add_argument("--figures", type=Path, help="tension: write the P-w figures (SVG) here")
    return ap


if __name__ == "__main__" and ({"-h", "--help"} & set(sys.argv[1:])):
    _parser().parse_args()  # prints the help and exits before openseespy is imported

# The installed package, not its sources next to this script (they have no shim).
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]

import openseespy.opensees as ops  # noqa: E402

import lead_rubber_opensees as lro  # noqa: E402

LOADS = (89.0, 178.0, 268.0, 356.0)
# Thesis Tables 5-1 / 5-2: the one copy in the repository (also read by lrb-cli and the
# core's thesis test).
THESIS_TABLE = _HERE.parent.parent / "docs" / "data" / "thesis-critical-points.csv"


def read_thesis_table(path=THESIS_TABLE):
    """(model, experiment) from the thesis-table CSV: each {preset: {P: (Fcr kN, ucr mm)}},
    with only the loads where the thesis reports a point."""
    model, experiment = {}, {}
    with open(path, newline="") as f:
        rows = csv.DictReader(line for line in f if line.strip() and not line.startswith("#"))
        for r in rows:
            p = float(r["P_kN"])
            for table, key in ((model, "model"), (experiment, "experiment")):
                fcr, ucr = r[f"{key}_Fcr_kN"].strip(), r[f"{key}_ucr_mm"].strip()
                if fcr or ucr:
                    table.setdefault(r["preset"], {})[p] = (float(fcr), float(ucr))
    return model, experiment


THESIS_MODEL, EXPERIMENT = read_thesis_table()
TOL_MM = 1e-8  # Newton: displacement increment norm (mm) for every element and run
MAX_ITER = 200
# Kumar's kc (1/m): ours' default (converted to 1/mm by the library) and LeadRubberX's /
# ElastomericX's (given in the model's 1/mm)
KC_PER_M = 10.0


# ------------------------------------------------------------- specimen data --

class Specimen:
    """A thesis specimen's parameters (liblrb's flat values) and derived quantities."""

    class Info(ctypes.Structure):
        _fields_ = [(n, ctypes.c_double) for n in (
            "height", "rubber_thickness", "bonded_area", "shear_stiffness",
            "rotational_stiffness", "critical_load", "characteristic_strength")]

    def __init__(self, preset: str, params: dict | None = None):
        """The preset `preset`, or (`params` given) the parameter mapping `params` named
        `preset`."""
        lib = ctypes.CDLL(str(Path(lro.__file__).parent / lro.build_info()["liblrb_soname"]))
        p = ctypes.c_void_p()
        if params is None:
            assert lib.lrb_params_preset(preset.encode(), ctypes.byref(p)) == 0
        else:
            text = json.dumps(params).encode()
            assert lib.lrb_params_from_json(text, len(text), ctypes.byref(p)) == 0
        self.params = params
        vals = (ctypes.c_double * 18)()
        n = 18 if lib.lrb_params_to_values(p, vals, 18) == 0 else 12
        if n == 12:
            vals = (ctypes.c_double * 12)()
            assert lib.lrb_params_to_values(p, vals, 12) == 0
        info = Specimen.Info()
        assert lib.lrb_params_info(p, ctypes.byref(info)) == 0
        lib.lrb_params_free(p)
        v = list(vals)
        self.preset = preset
        self.Do, self.Di, self.tr, self.n, self.ts = v[0], v[1], v[2], int(v[3]), v[4]
        self.G = v[5]
        self.lead = v[12] > 0 if n == 18 else False
        self.k_lead, self.alpha, self.uy = (v[12], v[13], v[14]) if self.lead else (0, 0, 0)
        self.n_bw, self.beta_bw, self.gamma_bw = (v[15], v[16], v[17]) if self.lead else (2, .1, .9)
        self.H = info.height
        self.Tr = info.rubber_thickness
        self.Ab = info.bonded_area
        self.ks = info.shear_stiffness
        self.k_theta = info.rotational_stiffness
        self.Qd = info.characteristic_strength
        inertia = math.pi * (self.Do ** 4 - self.Di ** 4) / 64.0
        self.Ec = 3.0 * self.k_theta * self.Tr / (math.pi ** 2 * inertia)  # k_theta = pi^2 Ec/3 I/Tr
        self.Kv = self.Ab * self.Ec / self.Tr
        self.sigma_cav = 3.0 * self.G
        self.bulk = v[7]  # 0: incompressible


# ------------------------------------------------------------------ elements --

class Model:
    """One bearing element type on one specimen: builds the model (nodes 1 and 2, the
    bearing as element 1) and reads (u, F, w) in kN, mm."""

    ndm = 2
    si = False  # KikuchiBearing works in N, m

    def __init__(self, spec: Specimen):
        self.s = spec

    # unit conversions to the model's units
    def L(self, mm):
        return mm / 1000.0 if self.si else mm

    def F(self, kn):
        return kn * 1000.0 if self.si else kn

    def nodes(self):
        ops.wipe()
        if self.ndm == 2:
            ops.model("basic", "-ndm", 2, "-ndf", 3)
            ops.node(1, 0.0, 0.0)
            ops.node(2, 0.0, self.L(self.s.H))
            ops.fix(1, 1, 1, 1)
            ops.fix(2, 0, 0, 1)
        else:
            ops.model("basic", "-ndm", 3, "-ndf", 6)
            ops.node(1, 0.0, 0.0, 0.0)
            ops.node(2, 0.0, 0.0, self.L(self.s.H))
            ops.fix(1, 1, 1, 1, 1, 1, 1)
            ops.fix(2, 0, 1, 0, 1, 1, 1)

    def build(self):
        raise NotImplementedError

    def axial_dof(self):
        return 2 if self.ndm == 2 else 3

    def read(self):
        """(u mm, F kN, w mm) at node 2: lateral displacement, lateral element force,
        vertical shortening."""
        f = ops.eleForce(1)
        fx = f[3] if self.ndm == 2 else f[6]
        u = ops.nodeDisp(2, 1)
        w = -ops.nodeDisp(2, self.axial_dof())
        if self.si:
            return u * 1000.0, fx / 1000.0, w * 1000.0
        return u, fx, w


class Ours2d(Model):
    name = "ours (2-D)"

    def build(self):
        lro.lead_rubber_element(1, 1, 2, preset=self.s.preset)


class Ours3d(Model):
    name = "ours (3-D)"
    ndm = 3

    def build(self):
        lro.lead_rubber_element(1, 1, 2, preset=self.s.preset)


class Link(Model):
    """Elastic twoNodeLink with the specimen's initial stiffnesses: the baseline cost."""
    def build(self):
        s = self.s
        k0 = s.ks + (s.k_lead if s.lead else 0.0)
        ops.uniaxialMaterial("Elastic", 101, self.F(s.Kv) / self.L(1.0))
        ops.uniaxialMaterial("Elastic", 102, self.F(k0) / self.L(1.0))
        ops.uniaxialMaterial("Elastic", 103, self.F(s.k_theta) * self.L(1.0))
        if self.ndm == 2:
            ops.element("twoNodeLink", 1, 1, 2, "-mat", 101, 102, 103, "-dir", 1, 2, 3)
        else:
            ops.element("twoNodeLink", 1, 1, 2, "-mat", 101, 102, 102, 103, 103, 103,
                        "-dir", 1, 2, 3, 4, 5, 6, "-orient", 0, 0, 1, 0, 1, 0)


class Link2d(Link):
    name = "twoNodeLink (2-D, elastic)"


class Link3d(Link):
    name = "twoNodeLink (3-D, elastic)"
    ndm = 3


def kumar_shear(s: Specimen):
    """(Fy, alpha) of ElastomericX/LeadRubberX: the hysteretic term is qYield z with z in
    [-1, 1] and initial hysteretic stiffness k0 = (1/alpha - 1) ke, ke = G A/Tr. Ours: lead
    force alpha_L k u + (1 - alpha_L) k z, z saturating at uy. So qYield = Qd and
    k0 = (1 - alpha_L) k (then uy = qYield/k0 is our uy exactly); the lead's small
    post-yield stiffness alpha_L k cannot be represented. Without lead a token 0.01 kN
    hysteresis (uy = 0.01 kN / ke) keeps the Bouc-Wen term defined."""
    if s.lead:
        fy = s.Qd
        k0 = (1.0 - s.alpha) * s.k_lead
    else:
        fy = 0.01
        k0 = s.ks
    return fy, s.ks / (s.ks + k0)


class KumarModel(Model):
    ndm = 3
    kbulk = 1.0e4  # kN/mm^2: effectively incompressible, as our presets (bulk 0)
    tags = (0, 1, 1, 1)  # cavitation off; buckling load, horizontal and vertical stiffness
    # variation with P and u on (the features that make a critical point)

    def common(self):
        s = self.s
        fy, alpha = kumar_shear(s)
        return [fy, alpha, s.G, self.kbulk, s.Di, s.Do, s.ts, s.tr, s.n,
                0.0, 0.0, 1.0, 0.0, 1.0, 0.0,  # local x = Z, y = Y
                KC_PER_M / 1000.0, 0.5, 1.0, 0.5, 0.0, 0.0, 0.0]  # kc, PhiM, ac, sD, m, cd, tc


class ElastomericX(KumarModel):
    name = "ElastomericX"

    def build(self):
        ops.element("ElastomericX", 1, 1, 2, *self.common(), *self.tags)


class LeadRubberX(KumarModel):
    name = "LeadRubberX"

    def build(self):
        # heating constants (qL, cL, kS, aS) at their SI defaults; heating off (tag5 = 0):
        # a quasi-static pseudo-time analysis has no physical time to heat the lead in.
        ops.element("LeadRubberX", 1, 1, 2, *self.common(), 11200.0, 130.0, 50.0, 1.41e-5,
                    *self.tags, 0)


def boucwen_shear(s: Specimen):
    """(kInit, qd, alpha1, eta, beta, gamma) of elastomericBearingBoucWen: initial
    stiffness rubber + lead, characteristic strength Qd, post-yield stiffness
    ke + alpha_L k (alpha1 kInit), exponent n; Bouc-Wen (beta, gamma) are our
    (gamma, beta) (OpenSees's convention swaps the names; see docs/opensees.md)."""
    if s.lead:
        k_init = s.ks + s.k_lead
        return k_init, s.Qd, (s.ks + s.alpha * s.k_lead) / k_init, s.n_bw, s.gamma_bw, s.beta_bw
    k_init = 2.0 * s.ks
    return k_init, 0.01, 0.5, 2.0, 0.9, 0.1


class BoucWen2d(Model):
    name = "elastomericBearingBoucWen (2-D)"

    def build(self):
        s = self.s
        k_init, qd, a1, eta, beta, gamma = boucwen_shear(s)
        ops.uniaxialMaterial("Elastic", 201, s.Kv)
        ops.uniaxialMaterial("Elastic", 202, s.k_theta)
        ops.element("elastomericBearingBoucWen", 1, 1, 2, k_init, qd, a1, 0.0, 2.0, eta,
                    beta, gamma, "-P", 201, "-Mz", 202)


def kikuchi_aiken_mapping(s: Specimen) -> dict:
    """KikuchiAikenLRB's (type 1) parameters from our bearing, SI (m, N/m^2): rubber area
    ar = Ab, hr = Tr, gr = G0; lead area ap = pi Di^2/4, lead stress tp = Qd/ap; the lead's
    post-yield shear modulus alph from our lead's post-yield stiffness, alph ap/hr =
    alpha k; beta = initial/post-yield stiffness = (ke + k)/(ke + alpha k). So Qd, the
    post-yield stiffness ke + alpha k and the initial stiffness ke + k are ours at 100 %
    strain (docs/opensees.md, docs/validation.md)."""
    ap_mm2 = math.pi * s.Di ** 2 / 4.0
    return dict(ar=s.Ab * 1e-6, hr=s.Tr / 1000.0, gr=s.G * 1e9, ap=ap_mm2 * 1e-6,
                tp=s.Qd / ap_mm2 * 1e9, alph=s.alpha * s.k_lead * s.Tr / ap_mm2 * 1e9,
                beta=(s.ks + s.k_lead) / (s.ks + s.alpha * s.k_lead))


def kikuchi_aiken_lrb(tag: int, s: Specimen, *options):
    """uniaxialMaterial KikuchiAikenLRB `tag` (type 1, SI) of `kikuchi_aiken_mapping(s)`,
    with `options` (e.g. "-coMSS", rs, rf) appended."""
    k = kikuchi_aiken_mapping(s)
    ops.uniaxialMaterial("KikuchiAikenLRB", tag, 1, k["ar"], k["hr"], k["gr"], k["ap"],
                         k["tp"], k["alph"], k["beta"], *options)


class Kikuchi(Model):
    """KikuchiBearing (MSS + MNS), in N, m. MSS: 8 springs with KikuchiAikenLRB (LRB:
    rubber area and thickness, G, lead area, lead yield stress tau = Qd/A_lead, lead shear
    modulus from the post-yield stiffness, beta = initial/post-yield stiffness; -coMSS
    with the recommended 1/sum sin^2, 1/sum sin) or an Elastic material (`elastic_mss`, or
    no lead: each spring ke/4, i.e. the rubber alone); MNS: 30 x 30 AxialSp springs with
    our Ec, the cavitation stress 3 G in tension."""
    name = "KikuchiBearing"
    ndm = 3
    si = True
    n_mss = 8
    elastic_mss = False

    def build(self):
        s = self.s
        hr = s.Tr / 1000.0
        rs = 1.0 / sum(math.sin(math.pi * i / self.n_mss) ** 2 for i in range(self.n_mss))
        rf = 1.0 / sum(math.sin(math.pi * i / self.n_mss) for i in range(self.n_mss))
        if s.lead and not self.elastic_mss:
            kikuchi_aiken_lrb(301, s, "-coMSS", rs, rf)
        else:
            ops.uniaxialMaterial("Elastic", 301, rs * s.ks * 1e6)  # kN/mm -> N/m
        ops.uniaxialMaterial("AxialSp", 302, s.Ec * 1e9, s.sigma_cav * 1e9, -1.0e12)
        ops.element("KikuchiBearing", 1, 1, 2, "-shape", "round", "-size", s.Do / 1000.0,
                    hr, "-totalHeight", s.H / 1000.0, "-nMSS", self.n_mss, "-matMSS", 301,
                    "-nMNS", 30, "-matMNS", 302, "-orient", 0, 0, 1, 0, 1, 0)


class KikuchiElastic(Kikuchi):
    """KikuchiBearing with the rubber alone in its shear springs (Elastic, ke/4 each): the
    MSS/MNS mechanics without the Kikuchi-Aiken LRB material."""
    name = "KikuchiBearing (elastic MSS)"
    elastic_mss = True


ELEMENTS = {
    "thesis-lrb": [Ours2d, Ours3d, LeadRubberX, ElastomericX, BoucWen2d, Kikuchi,
                   KikuchiElastic],
    "thesis-elastomeric": [Ours2d, Ours3d, ElastomericX, BoucWen2d, KikuchiElastic],
}


# ------------------------------------------------------------------ analyses --

def analysis(m: Model):
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", m.L(TOL_MM), MAX_ITER, 0)
    ops.algorithm("Newton")


def setup(m: Model, p_axial: float) -> bool:
    """Builds the model and applies the axial load (10 load steps); False on failure."""
    m.nodes()
    m.build()
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    load = [0.0] * (3 if m.ndm == 2 else 6)
    load[m.axial_dof() - 1] = -m.F(p_axial)
    ops.load(2, *load)
    analysis(m)
    ops.integrator("LoadControl", 0.1)
    ops.analysis("Static")
    ok = ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    ref = [0.0] * (3 if m.ndm == 2 else 6)
    ref[0] = 1.0
    ops.load(2, *ref)
    return ok


def push(m: Model, path, record=True):
    """Displacement control through `path` (mm); returns ([(u, F, w)], iterations per
    step, failed step index or None)."""
    out, iters = [], []
    du_prev, current = None, 0.0
    for k, target in enumerate(path):
        du = target - current
        if du != du_prev:
            ops.integrator("DisplacementControl", 2, 1, m.L(du))
            ops.analysis("Static")
            du_prev = du
        if ops.analyze(1) != 0:
            return out, iters, k
        current = target
        iters.append(ops.testIter())
        if record:
            out.append(m.read())
    return out, iters, None


def cyclic_path(amplitudes, cycles, du=1.0):
    out, last = [], 0.0

    def leg(a, b):
        n = max(1, round(abs(b - a) / du))
        out.extend(a + (b - a) * i / n for i in range(1, n + 1))

    for amp in amplitudes:
        for _ in range(cycles):
            leg(last, amp)
            leg(amp, -amp)
            leg(-amp, 0.0)
    return out


def peak(records):
    """(Fcr, ucr) of the largest lateral force, parabola through its neighbours; None if
    the force still grows at the end of the push."""
    f = [r[1] for r in records]
    i = max(range(len(f)), key=lambda k: f[k])
    if i == len(f) - 1 or i == 0:
        return None
    (_, f0, _), (u1, f1, _), (u2, f2, _) = records[i - 1], records[i], records[i + 1]
    den = f0 - 2 * f1 + f2
    if den == 0:
        return f1, u1
    t = 0.5 * (f0 - f2) / den
    return f1 - 0.25 * (f0 - f2) * t, u1 + t * (u2 - u1)


# ------------------------------------------------------------------- sections --

def critical_points(specs):
    rows = []
    mono = [float(i) for i in range(1, 151)]
    for preset, spec in specs.items():
        for cls in ELEMENTS[preset]:
            if cls is Ours3d:
                continue
            m = cls(spec)
            for p in LOADS:
                note = ""
                if not setup(m, p):
                    rows.append((preset, m.name, p, None, "axial load did not converge"))
                    continue
                rec, _, failed = push(m, mono)
                if failed is not None:
                    note = f"push stopped at {failed} mm (no convergence)"
                cp = peak(rec) if len(rec) > 2 else None
                rows.append((preset, m.name, p, cp, note))
    return rows


def past_critical(spec, p_axial=268.0):
    rows = []
    path = [float(i) for i in range(1, 151)]
    cyc = cyclic_path([150.0], 2)
    for cls in ELEMENTS[spec.preset]:
        if cls is Ours3d:
            continue
        m = cls(spec)
        if not setup(m, p_axial):
            rows.append((m.name, None))
            continue
        w0 = m.read()[2]
        rec, _, failed = push(m, path)
        if failed is not None or not rec:
            rows.append((m.name, dict(failed=f"monotonic push stopped at {failed} mm")))
            continue
        w150 = rec[-1][2]
        setup(m, p_axial)
        rec, _, failed = push(m, cyc)
        res = dict(w0=w0, w150=w150)
        if failed is not None:
            res["failed"] = f"cycle stopped at step {failed} (u = {cyc[failed]:.0f} mm)"
        ws = [r[2] for r in rec]
        if ws:
            res["wmin"], res["wmax"] = min(ws), max(ws)
        n1 = len(cyclic_path([150.0], 1))
        if len(rec) >= len(cyc):
            res["end1"] = rec[n1 - 1]
            res["end2"] = rec[-1]
        rows.append((m.name, res))
    return rows


def natural_run(m: Model, path, p_axial=178.0):
    """The protocol as a user runs it (Newton, NormDispIncr): (seconds, iterations of each
    converged step, failed step or None, state determinations counted by the shim)."""
    setup(m, p_axial)
    ours = isinstance(m, (Ours2d, Ours3d))
    if ours:
        lro.reset_state_determinations()
    t0 = time.perf_counter()
    _, iters, failed = push(m, path, record=False)
    dt = time.perf_counter() - t0
    return dt, iters, failed, (lro.state_determinations() if ours else None)


def matched_run(m: Model, path, iters, p_axial=178.0):
    """The same steps with exactly `iters[k]` Newton iterations in step k (FixedNumIter):
    the framework's work is then identical for every element; returns seconds."""
    setup(m, p_axial)
    du_prev, k_prev, current = None, None, 0.0
    t0 = time.perf_counter()
    for target, k in zip(path, iters):
        if k != k_prev:
            ops.test("FixedNumIter", k, 0)
            k_prev = k
        du = target - current
        if du != du_prev:
            ops.integrator("DisplacementControl", 2, 1, m.L(du))
            ops.analysis("Static")
            du_prev = du
        ops.analyze(1)
        current = target
    return time.perf_counter() - t0


def cost(spec, repeats):
    """Per element: (name, protocol steps, wall time per step, Newton iterations per step,
    own cost per state determination, failed step, (shim count, steps + iterations), steps
    done). Own cost: the element's run with its own iteration counts forced
    (FixedNumIter) minus an elastic twoNodeLink run with the same counts, divided by the
    state determinations (one per iteration plus the step's first update)."""
    path = cyclic_path([25.0, 50.0, 100.0, 150.0], 2)
    mono = [float(i) for i in range(1, 151)]
    out = []
    for cls in ELEMENTS[spec.preset]:
        m = cls(spec)
        link = (Link2d if m.ndm == 2 else Link3d)(spec)
        link.si = m.si
        per_step, excess, own = [], [], []
        _, iters, failed, sd_count = natural_run(m, path)
        _, mono_iters, mono_failed, _ = natural_run(m, mono)
        done = path[:len(iters)]
        n_sd = len(iters) + sum(iters)
        ours = isinstance(m, (Ours2d, Ours3d))
        for _ in range(repeats):
            t, _, _, _ = natural_run(m, path)
            per_step.append(t / max(len(iters), 1))
            ta = matched_run(m, done, iters)
            tb = matched_run(link, done, iters)
            excess.append((ta - tb) / max(n_sd, 1))
            if ours:  # the time spent in liblrb itself, measured in the shim
                lro.set_timing(True)
                natural_run(m, path)
                own.append(lro.element_seconds() / n_sd)
                lro.set_timing(False)
        out.append(dict(
            name=m.name, ndm=m.ndm, steps=len(path), done=len(iters), failed=failed,
            per_step=statistics.median(per_step), iters=sum(iters) / max(len(iters), 1),
            mono_iters=sum(mono_iters) / max(len(mono_iters), 1), mono_failed=mono_failed,
            excess=statistics.median(excess), own=statistics.median(own) if own else None,
            sd=(sd_count, n_sd) if sd_count is not None else None))
    # twoNodeLink's own cost per state determination, per dimension: our measured own
    # cost minus our excess over it; then every element's own cost = excess + that.
    for ndm in (2, 3):
        ref = next((c for c in out if c["own"] is not None and c["ndm"] == ndm), None)
        link_own = ref["own"] - ref["excess"] if ref else None
        for c in out:
            if c["ndm"] == ndm:
                c["link_own"] = link_own
                c["abs"] = c["own"] if c["own"] is not None else (
                    c["excess"] + link_own if link_own is not None else None)
    return out


# ------------------------------------------------------------------- tension --
#
# The tension protocol: at a fixed lateral offset u (0 and 0.5 Do) the top plate
# is pulled up by displacement control to PULLS[0] times the elastic cavitation
# displacement uc0 = Fc/Kv0 (Fc = 3 G0 Ab), let back to the unloaded position, pulled again
# to PULLS[1] uc0, let back, and pushed down to -PULLS[2] uc0 (compression). Both plate
# displacements are prescribed (sp constraints, Penalty handler), so every element sees the
# same kinematics; w is measured from where the plate rests at u with no axial force.

PULLS = (5.0, 10.0, 3.0)
STEPS_PER_UC = 10
LRB900 = _HERE.parent.parent / "docs" / "examples" / "full-scale-lrb.toml"
THESIS_LRB_TOML = _HERE.parent.parent / "docs" / "examples" / "thesis-lrb.toml"


def load_toml(path: Path) -> dict:
    import tomllib
    return tomllib.loads(path.read_text())


def kumar_law(params: dict, tail: float = 0.0) -> dict:
    """`params` with the Kumar tension law written out (opt-in; the schema's default is
    the thesis plateau): Kumar envelope, kc 10/m (absent: converted by the library),
    damage 0.5, rate 1, tail `tail`."""
    out = json.loads(json.dumps(params))
    r = out["rubber"]
    r["tension_envelope"] = "kumar"
    r.pop("cavitation_hardening", None)
    r["tension_damage"] = 0.5
    r["tension_damage_rate"] = 1.0
    r["tension_post_yield_ratio"] = tail
    return out


def tension_specimens():
    """(label, Specimen, [(our variant's name, element kwargs)]) of the two bearings."""
    thesis = load_toml(THESIS_LRB_TOML)
    thesis.pop("name", None)
    lrb900 = load_toml(LRB900)
    lrb900.pop("name", None)
    return [
        ("thesis-lrb", Specimen("thesis-lrb"), [
            ("ours, Kumar + damage", dict(params=kumar_law(thesis))),
            ("ours, thesis plateau (preset)", dict(preset="thesis-lrb")),
        ]),
        ("LRB900", Specimen("LRB900", lrb900), [
            ("ours, Kumar + damage", dict(params=kumar_law(lrb900))),
            ("ours, file law (plateau, tail 0.02)", dict(params=lrb900)),
        ]),
    ]


class TensionOurs(Model):
    def __init__(self, spec, name, kwargs, ndm=2):
        super().__init__(spec)
        self.name, self.kwargs, self.ndm = name, kwargs, ndm

    def build(self):
        lro.lead_rubber_element(1, 1, 2, **self.kwargs)


class TensionKumar(Model):
    """LeadRubberX / ElastomericX with cavitation on (tag1 = 1) and the other tags as in
    the bearing comparison; kc = 10/m in mm, PhiM 0.5, ac 1 (ours' defaults)."""
    ndm = 3

    def __init__(self, spec, kind, kbulk=None):
        super().__init__(spec)
        self.kind, self.name = kind, f"{kind} (tag1 = 1)"
        self.kbulk = kbulk or (spec.bulk if spec.bulk > 0 else KumarModel.kbulk)

    def build(self):
        s = self.s
        fy, alpha = kumar_shear(s)
        common = [fy, alpha, s.G, self.kbulk, s.Di, s.Do, s.ts, s.tr, s.n, 0.0, 0.0, 1.0,
                  0.0, 1.0, 0.0, KC_PER_M / 1000.0, 0.5, 1.0, 0.5, 0.0, 0.0, 0.0]
        tags = (1, 1, 1, 1)
        if self.kind == "LeadRubberX":
            ops.element("LeadRubberX", 1, 1, 2, *common, 11200.0, 130.0, 50.0, 1.41e-5,
                        *tags, 0)
        else:
            ops.element("ElastomericX", 1, 1, 2, *common, *tags)


def tension_path(uc0):
    """The vertical path, uplift from the resting position (mm)."""
    out, last = [], 0.0
    a, b, c = PULLS
    for target in (a, 0.0, b, 0.0, -c):
        n = max(1, round(abs(target - last) * STEPS_PER_UC))
        out.extend(uc0 * (last + (target - last) * i / n) for i in range(1, n + 1))
        last = target
    return out


def tension_run(m: Model, u_lat: float, path):
    """[(dw, P)] along `path` at lateral offset `u_lat` (P tension positive), or the
    records so far and the step that failed."""
    m.nodes()
    m.build()
    vert = m.axial_dof()
    ops.constraints("Penalty", 1.0e14, 1.0e14)
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.test("NormDispIncr", TOL_MM, MAX_ITER, 0)
    ops.algorithm("Newton")
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    n_lat = max(1, round(u_lat))  # 1 mm steps to the offset
    ops.sp(2, 1, u_lat)
    ops.integrator("LoadControl", 1.0 / n_lat)
    ops.analysis("Static")
    if u_lat != 0.0 and ops.analyze(n_lat) != 0:
        return [], "lateral offset did not converge"
    ops.loadConst("-time", 0.0)
    w0 = ops.nodeDisp(2, vert)
    times = list(range(len(path) + 1))
    ops.timeSeries("Path", 2, "-time", *times, "-values", w0, *[w0 + d for d in path])
    ops.pattern("Plain", 2, 2)
    ops.sp(2, vert, 1.0)
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    out = []
    for k, d in enumerate(path):
        if ops.analyze(1) != 0:
            return out, f"stopped at step {k} (dw = {d:.3f} mm)"
        f = ops.eleForce(1)
        out.append((ops.nodeDisp(2, vert) - w0, f[4] if m.ndm == 2 else f[8]))
    return out, None


def tension_numbers(rec, uc0):
    """Key numbers of a run on `tension_path(uc0)` (records after each step; the run starts
    at (0, 0))."""
    a, b, c = PULLS
    n1 = round(a * STEPS_PER_UC)
    n2 = n1 + n1
    n3 = n2 + round(b * STEPS_PER_UC)
    n4 = n3 + round(b * STEPS_PER_UC)
    pts = [(0.0, 0.0)] + list(rec)  # pts[k]: after step k
    w = [q[0] for q in pts]
    p = [q[1] for q in pts]
    slope = [(p[k + 1] - p[k]) / (w[k + 1] - w[k]) for k in range(len(pts) - 1)]

    def kink(lo, hi):
        """The force at the first kink of the leg of steps lo+1..hi (the first segment
        whose slope is below half the leg's first one): the intersection of the lines
        of the segments on either side of it."""
        for i in range(lo + 1, hi - 1):
            if slope[i] < 0.5 * slope[lo]:
                sa, sb = slope[i - 1], slope[i + 1]
                if sa == sb:
                    return p[i]
                wk = (p[i + 1] - p[i] - sb * w[i + 1] + sa * w[i]) / (sa - sb)
                return p[i] + sa * (wk - w[i])
        return None

    out = dict(k0=slope[0], fcav=kink(0, n1), kpost=slope[n1 - 1], p1=p[n1])
    if len(rec) >= n3:
        j = n2 + n1  # the second pull back at the first pull's end
        out.update(fcav2=kink(n2, n3), p2_at_1=p[j], p2=p[n3], k2=slope[j - 1])
    if len(rec) >= n4:
        out.update(res=p[n4], pc=p[-1], kc=slope[-1])
    return out


def tension(specimens=None):
    """{(bearing, u label): [(element name, records, note, numbers)]} and uc0 per bearing."""
    results, uc = {}, {}
    for label, s, ours in specimens or tension_specimens():
        fc = 3.0 * s.G * s.Ab
        uc0 = fc / s.Kv
        uc[label] = (fc, uc0, s)
        path = tension_path(uc0)
        models = [TensionOurs(s, name, kw) for name, kw in ours]
        models.insert(1, TensionOurs(s, ours[0][0].replace("ours", "ours (3-D)"), ours[0][1],
                                     ndm=3))
        models += [TensionKumar(s, "LeadRubberX"), TensionKumar(s, "ElastomericX")]
        for u_lat, u_label in ((0.0, "u = 0"), (0.5 * s.Do, "u = 0.5 Do")):
            rows = []
            for m in models:
                rec, note = tension_run(m, u_lat, path)
                nums = tension_numbers(rec, uc0) if len(rec) > 2 else {}
                rows.append((m.name, rec, note, nums))
            results[(label, u_label)] = rows
    return results, uc


_COLOURS = ["#1f77b4", "#2ca02c", "#d62728", "#ff7f0e", "#9467bd"]
_DASHES = ["", "6,3", "", "2,2", "8,2,2,2"]
_PW, _PH, _ML, _MT, _MB = 420, 300, 62, 40, 48  # panel size, left/top/bottom margins


def svg_plot(panels, path: Path, title: str, ylabel="axial force P, tension + (kN)",
             xlabel="uplift w from the resting position (mm)", origin=True, columns=None):
    """Panels as SVG (no plotting library needed): panels = [(subtitle, [(name, [(x, y)])
    or (name, points, colour, dash)])], in rows of `columns` (default: one row); `ylabel`
    one label or one per row; `origin`: every curve starts at (0, 0)."""
    columns = columns or len(panels)
    rows = [panels[i:i + columns] for i in range(0, len(panels), columns)]
    ylabels = [ylabel] * len(rows) if isinstance(ylabel, str) else list(ylabel)
    row_h = _MT + _PH + _MB + 22 * max(len(c) for _, c in panels)
    width = _ML + columns * (_PW + 30)
    height = row_h * len(rows)
    el = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
          f'font-family="sans-serif" font-size="12">',
          f'<rect width="{width}" height="{height}" fill="white"/>',
          f'<text x="{width / 2}" y="18" text-anchor="middle" font-size="14">{title}</text>']
    for r, row in enumerate(rows):
        y0 = r * row_h
        el.append(f'<text transform="translate(14,{y0 + _MT + _PH / 2}) rotate(-90)" '
                  f'text-anchor="middle">{ylabels[r]}</text>')
        for i, (sub, curves) in enumerate(row):
            el.extend(_svg_panel(_ML + i * (_PW + 30), sub, curves, y0, xlabel, origin))
    el.append("</svg>")
    path.write_text("\n".join(el) + "\n")


def _svg_panel(x0, sub, curves, y0=0, xlabel="", origin=True):
    """One panel at (x0, y0): frame, ticks, zero line, the curves (from the origin if
    `origin`) and their legend below."""
    curves = [c if len(c) == 4 else (c[0], c[1], _COLOURS[j], _DASHES[j])
              for j, c in enumerate(curves)]
    start = [(0.0, 0.0)] if origin else []
    pts = [q for c in curves for q in start + list(c[1])]
    wmin, wmax = min(q[0] for q in pts), max(q[0] for q in pts)
    pmin, pmax = min(q[1] for q in pts), max(q[1] for q in pts)
    pad = 0.05 * (pmax - pmin)
    pmin, pmax = pmin - pad, pmax + pad
    top = y0 + _MT
    bottom = top + _PH

    def X(w):
        return x0 + (w - wmin) / (wmax - wmin) * _PW

    def Y(p):
        return bottom - (p - pmin) / (pmax - pmin) * _PH

    el = [f'<rect x="{x0}" y="{top}" width="{_PW}" height="{_PH}" fill="none" stroke="black"/>',
          f'<text x="{x0 + _PW / 2}" y="{top - 6}" text-anchor="middle">{sub}</text>',
          f'<text x="{x0 + _PW / 2}" y="{bottom + 34}" text-anchor="middle">{xlabel}</text>']
    for t in _ticks(wmin, wmax):
        el.append(f'<line x1="{X(t):.1f}" y1="{bottom}" x2="{X(t):.1f}" y2="{bottom + 4}" '
                  f'stroke="black"/><text x="{X(t):.1f}" y="{bottom + 16}" '
                  f'text-anchor="middle">{t:g}</text>')
    for t in _ticks(pmin, pmax):
        el.append(f'<line x1="{x0 - 4}" y1="{Y(t):.1f}" x2="{x0}" y2="{Y(t):.1f}" '
                  f'stroke="black"/><text x="{x0 - 6}" y="{Y(t) + 4:.1f}" '
                  f'text-anchor="end">{t:g}</text>')
    if pmin < 0 < pmax:
        el.append(f'<line x1="{x0}" y1="{Y(0):.1f}" x2="{x0 + _PW}" y2="{Y(0):.1f}" '
                  'stroke="#bbb"/>')
    for j, (name, c, colour, dash) in enumerate(curves):
        d = " ".join(f"{X(w):.1f},{Y(p):.1f}" for w, p in start + list(c))
        dash = f' stroke-dasharray="{dash}"' if dash else ""
        el.append(f'<polyline points="{d}" fill="none" stroke="{colour}" '
                  f'stroke-width="1.6"{dash}/>')
        ly = bottom + _MB + 22 * j
        el.append(f'<line x1="{x0}" y1="{ly}" x2="{x0 + 30}" y2="{ly}" '
                  f'stroke="{colour}" stroke-width="1.6"{dash}/>'
                  f'<text x="{x0 + 36}" y="{ly + 4}">{name}</text>')
    return el


def _ticks(lo, hi, n=6):
    step = 10 ** math.floor(math.log10((hi - lo) / n))
    for m in (1, 2, 5, 10):
        if (hi - lo) / (m * step) <= n:
            step *= m
            break
    t = math.ceil(lo / step) * step
    out = []
    while t <= hi + 1e-12 * step:
        out.append(round(t, 10))
        t += step
    return out


def _f(x, fmt=".2f"):
    return "–" if x is None else format(x, fmt)


def tension_markdown(results, uc):
    lines = []
    add = lines.append
    a, b, c = PULLS
    add("### Tension protocol: pull, unload, pull again, compression\n")
    add(f"Pull to {a:g}·uc0, back to the resting position, pull to {b:g}·uc0, back, push to "
        f"−{c:g}·uc0 ({STEPS_PER_UC} steps per uc0; uc0 = Fc/Kv0, Fc = 3·G0·Ab). Ours: 2-D, and "
        "3-D with the Kumar law; LeadRubberX/ElastomericX: 3-D, kc = 10/m = 0.01/mm, "
        "PhiM = 0.5, ac = 1, "
        "tags 1 1 1 1.\n")
    for label, (fc, uc0, s) in uc.items():
        add(f"**{label}**: Do = {s.Do:g} mm, Ab = {s.Ab:.0f} mm^2, Tr = {s.Tr:g} mm, "
            f"Ec = {s.Ec * 1e3:.1f} MPa, Kv0 = {s.Kv:.1f} kN/mm, Fc = 3 G0 Ab = {fc:.2f} kN, "
            f"uc0 = {uc0:.4f} mm, Fc/Tr = {fc / s.Tr:.4f} kN/mm\n")
        add("| u | element | K first pull (kN/mm) | cavitation force (kN) | "
            f"P at {a:g} uc0 | slope there (kN/mm) | cavitation force, 2nd pull (kN) | "
            f"strength loss 1 − F2/F1 | P at {a:g} uc0, 2nd pull | slope there | "
            f"P at {b:g} uc0 | P back at w = 0 | P at −{c:g} uc0 | K compression (kN/mm) "
            "| notes |")
        add("|---|---|" + "---|" * 13)
        for u_label in ("u = 0", "u = 0.5 Do"):
            for name, _, note, n in results[(label, u_label)]:
                loss = (1 - n["fcav2"] / n["fcav"]) if n.get("fcav2") and n.get("fcav") \
                    else None
                add(f"| {u_label} | {name} | {_f(n.get('k0'), '.1f')} | "
                    f"{_f(n.get('fcav'))} | {_f(n.get('p1'))} | {_f(n.get('kpost'), '.3f')} | "
                    f"{_f(n.get('fcav2'))} | {_f(loss, '.3f')} | {_f(n.get('p2_at_1'))} | "
                    f"{_f(n.get('k2'), '.3f')} | {_f(n.get('p2'))} | {_f(n.get('res'), '.3f')} | "
                    f"{_f(n.get('pc'))} | {_f(n.get('kc'), '.1f')} | {note or ''} |")
        add("")
    add("(cavitation force: P where the step slope first falls below half the pull's "
        "initial slope; slopes are secants over one step)\n")
    return "\n".join(lines)


def tension_main(args):
    t0 = time.perf_counter()
    results, uc = tension()
    md = tension_markdown(results, uc)
    if args.figures:
        args.figures.mkdir(parents=True, exist_ok=True)
        for label in uc:
            panels = [(u_label, [(name, rec) for name, rec, _, _ in results[(label, u_label)]])
                      for u_label in ("u = 0", "u = 0.5 Do")]
            out = args.figures / f"tension_{label.lower().replace('-', '_')}.svg"
            svg_plot(panels, out, f"{label}: tension protocol, P-w")
            link = os.path.relpath(out, args.write.parent if args.write else Path.cwd())
            md += f"\n![{label}: P-w]({link})\n"
    md += (f"\n_Generated by `ffi/opensees/compare.py tension` with openseespy "
           f"(openseespylinux) {lro.library().release} in {time.perf_counter() - t0:.0f} s._\n")
    print(md)
    if args.write:
        replace_section(args.write, md, "compare-tension")


def replace_section(path: Path, md: str, key: str):
    text = path.read_text()
    begin, end = f"<!-- {key}:begin -->", f"<!-- {key}:end -->"
    i, j = text.index(begin) + len(begin), text.index(end)
    path.write_text(text[:i] + "\n" + md + "\n" + text[j:])
    print(f"wrote {path}", file=sys.stderr)


# -------------------------------------------------------------------- output --

def fmt_cp(cp):
    return "–" if cp is None else f"{cp[0]:.1f} / {cp[1]:.0f}"


def markdown(specs, cps, past, costs, repeats):
    lines = []
    add = lines.append
    add("### Parameter mapping (derived by compare.py from the specimens' parameters)\n")
    for preset, s in specs.items():
        fy, alpha = kumar_shear(s)
        k_init, qd, a1, eta, beta, gamma = boucwen_shear(s)
        add(f"**{preset}**: Do = {s.Do:g}, Di = {s.Di:g}, {s.n} x {s.tr:g} mm rubber, "
            f"ts = {s.ts:g} mm, H = {s.H:g} mm, G0 = {s.G * 1e3:g} MPa; derived "
            f"Ab = {s.Ab:.0f} mm^2, ke = G0 Ab/Tr = {s.ks:.4f} kN/mm, Ec = {s.Ec * 1e3:.1f} MPa, "
            f"Kv = {s.Kv:.1f} kN/mm, k_theta = {s.k_theta:.4g} kN mm/rad"
            + (f"; lead k = {s.k_lead:g} kN/mm, alpha = {s.alpha:g}, uy = {s.uy:g} mm, "
               f"Qd = {s.Qd:.3f} kN" if s.lead else "") + "\n")
        add("| element | mapped parameters |")
        add("|---|---|")
        add(f"| ElastomericX / LeadRubberX | Fy = {fy:.4g} kN (qYield), alpha = {alpha:.4f}, "
            f"Gr = {s.G:g}, Kbulk = {KumarModel.kbulk:g} kN/mm^2 (incompressible), "
            f"D1 = {s.Di:g}, D2 = {s.Do:g}, ts = {s.ts:g}, tr = {s.tr:g}, n = {s.n}, "
            "kc 0.01 (10/m), PhiM 0.5, ac 1, sDratio 0.5, tc 0, tags: cavitation 0, buckling-load "
            "variation 1, horizontal-stiffness variation 1, vertical-stiffness variation 1, "
            "heating 0 |")
        add(f"| elastomericBearingBoucWen | kInit = {k_init:.4f} kN/mm, qd = {qd:.4g} kN, "
            f"alpha1 = {a1:.4f}, alpha2 = 0, eta = {eta:g}, beta = {beta:g}, "
            f"gamma = {gamma:g}; -P Elastic {s.Kv:.1f} kN/mm; -Mz Elastic {s.k_theta:.4g} "
            "kN mm/rad |")
        if s.lead:
            k = kikuchi_aiken_mapping(s)
            kik = (f"MSS 8 x KikuchiAikenLRB (type 1, ar = {s.Ab:.0f} mm^2, hr = {s.Tr:g} mm, "
                   f"gr = {s.G * 1e3:g} MPa, ap = {k['ap'] * 1e6:.1f} mm^2, "
                   f"tp = {k['tp'] * 1e-6:.2f} MPa, alph = {k['alph'] * 1e-6:.3f} MPa, "
                   f"beta = {k['beta']:.3f}, -coMSS 0.25 0.1989)")
        else:
            kik = f"MSS 8 x Elastic {0.25 * s.ks:.4f} kN/mm"
        add(f"| KikuchiBearing (SI) | round, D = {s.Do:g} mm, totalRubber {s.Tr:g} mm, "
            f"totalHeight {s.H:g} mm; {kik}; MNS 30 x 30 AxialSp (sce = {s.Ec * 1e3:.1f} MPa, "
            f"fty = {s.sigma_cav * 1e3:.2f} MPa, fcy = -1e6 MPa) |")
        add("")
    add("### Critical points (Fcr kN / ucr mm) at constant P, push to 150 mm in 1 mm steps\n")
    for preset in specs:
        names = [cls(specs[preset]).name for cls in ELEMENTS[preset] if cls is not Ours3d]
        add(f"**{preset}**\n")
        add("| P kN | experiment | thesis model | " + " | ".join(names) + " |")
        add("|---|---|---|" + "---|" * len(names))
        for p in LOADS:
            cells = []
            for name in names:
                row = next(r for r in cps if r[0] == preset and r[1] == name and r[2] == p)
                txt = fmt_cp(row[3])
                model = THESIS_MODEL[preset][p]
                if row[3] is not None:
                    txt += f" ({100 * (row[3][0] - model[0]) / model[0]:+.0f} %)"
                if row[4]:
                    txt += f" [{row[4]}]"
                cells.append(txt)
            exp = EXPERIMENT[preset].get(p)
            add(f"| {p:.0f} | {fmt_cp(exp)} | {fmt_cp(THESIS_MODEL[preset][p])} | "
                + " | ".join(cells) + " |")
        add("\n(percentages: Fcr against the thesis model; '–' = no maximum up to 150 mm)\n")
    add("### Past the critical point: thesis-lrb at P = 268 kN\n")
    add("| element | w at u = 0 | w at the end of the push to 150 mm | w range in 2 cycles +/-150 mm "
        "| (F, w) at u = 0 after cycle 1 | after cycle 2 | notes |")
    add("|---|---|---|---|---|---|---|")
    for name, r in past:
        if r is None:
            add(f"| {name} | axial load failed | | | | | |")
            continue
        end1 = r.get("end1")
        end2 = r.get("end2")
        e1 = f"({end1[1]:.2f}, {end1[2]:.3f})" if end1 else "–"
        e2 = f"({end2[1]:.2f}, {end2[2]:.3f})" if end2 else "–"
        rng = f"{r['wmin']:.3f} to {r['wmax']:.3f}" if "wmin" in r else "–"
        w0 = f"{r['w0']:.3f}" if "w0" in r else "–"
        w150 = f"{r['w150']:.3f}" if "w150" in r else "–"
        add(f"| {name} | {w0} | {w150} | {rng} "
            f"| {e1} | {e2} | {r.get('failed', '')} |")
    add("\n(w = vertical shortening in mm, positive down; F in kN)\n")
    add(f"### Cost: cyclic protocol P = 178 kN, 25/50/100/150 mm x 2 cycles, 1 mm steps "
        f"(medians of {repeats} paired runs)\n")
    for preset in specs:
        add(f"**{preset}**\n")
        add("| element | steps done | wall time per step (us) | Newton iterations per step "
            "| iterations per step, monotonic push at 178 kN | own cost per state "
            "determination over an elastic twoNodeLink (us) | own cost per state "
            "determination, absolute (us) |")
        add("|---|---|---|---|---|---|---|")
        for c in costs[preset]:
            note = "" if c["failed"] is None else f" (of {c['steps']}: no convergence)"
            mono = f"{c['mono_iters']:.2f}" + ("" if c["mono_failed"] is None
                                               else f" (stopped at {c['mono_failed']} mm)")
            absolute = "–" if c["abs"] is None else f"{c['abs'] * 1e6:.2f}"
            if c["own"] is not None:
                absolute += " (measured in the shim)"
            add(f"| {c['name']} | {c['done']}{note} | {c['per_step'] * 1e6:.1f} | "
                f"{c['iters']:.2f} | {mono} | {c['excess'] * 1e6:+.2f} | {absolute} |")
        for c in costs[preset]:
            if c["sd"]:
                add(f"\n({c['name']}: state determinations counted in the shim {c['sd'][0]}, "
                    f"steps + iterations {c['sd'][1]}; the elastic twoNodeLink's own cost, "
                    f"{c['ndm']}-D: {c['link_own'] * 1e6:.2f} us)")
        add("")
    return "\n".join(lines)


def main(argv=None):
    args = _parser().parse_args(argv)
    lro.set_warnings(False)
    if args.protocol == "tension":
        return tension_main(args)
    specs = {p: Specimen(p) for p in ("thesis-lrb", "thesis-elastomeric")}
    t0 = time.perf_counter()
    cps = critical_points(specs)
    past = past_critical(specs["thesis-lrb"])
    costs = {p: cost(specs[p], args.repeats) for p in specs}
    md = markdown(specs, cps, past, costs, args.repeats)
    md += (f"\n_Generated by `ffi/opensees/compare.py --repeats {args.repeats}` with openseespy "
           f"(openseespylinux) {lro.library().release} in {time.perf_counter() - t0:.0f} s._\n")
    print(md)
    if args.write:
        replace_section(args.write, md, "compare")


if __name__ == "__main__":
    main()
