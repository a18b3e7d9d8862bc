"""Transient analyses: a single-bearing system under a recorded ground motion against a
reference Newmark loop written here in Python on liblrb itself (no OpenSees), and a
base-isolated building that runs to the end of the record. Units kN, mm, s.
"""

from __future__ import annotations

import math

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import FULL_SCALE, TOL, Lrb, read_ground_motion, solve2

W = 2000.0  # kN on the bearing
H_FULL = 25 * 8.0 + 24 * 3.0  # full-scale-lrb.toml: 25 x 8 mm rubber, 24 x 3 mm shims
GAMMA, BETA = 0.5, 0.25  # Newmark, average acceleration
BETA_K0 = 0.002  # Rayleigh initial-stiffness factor (s): about 3 % at the isolated period


def opensees_sdof(dt, ag, mass, steps):
    """Node 2 (the isolated mass, x and y free, rotation fixed) on one bearing: gravity W
    as a static nodal load, then UniformExcitation in x with Newmark. The mass is the
    element's (lumped: half of `2 mass` on node 2's translations), damping the element's
    Rayleigh beta_K0 (do_rayleigh). Returns per step (x, y, F_x)."""
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, H_FULL)
    ops.fix(1, 1, 1, 1)
    ops.fix(2, 0, 0, 1)
    lro.lead_rubber_element(1, 1, 2, params=FULL_SCALE, mass=2.0 * mass, do_rayleigh=True)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, -W, 0.0)
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", TOL, 50, 0)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.1)
    ops.analysis("Static")
    assert ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()
    ops.rayleigh(0.0, 0.0, BETA_K0, 0.0)
    ops.timeSeries("Path", 2, "-dt", dt, "-values", *ag)
    ops.pattern("UniformExcitation", 2, 1, "-accel", 2)
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", TOL, 50, 0)
    ops.algorithm("Newton")
    ops.integrator("Newmark", GAMMA, BETA)
    ops.analysis("Transient")
    out = []
    for _ in range(steps):
        assert ops.analyze(1, dt) == 0
        out.append((ops.nodeDisp(2, 1), ops.nodeDisp(2, 2), ops.eleForce(1)[3]))
    return out


def reference_sdof(dt, ag, mass, steps):
    """The same discrete problem solved here: unknowns (x, y) of node 2, element force
    and consistent tangent from liblrb, M = m I, C = beta_K0 K0 (the element's initial
    stiffness block), external load (0, -W) and -m ag(t) in x; gravity first in 10 load
    steps, then Newmark average acceleration with Newton to the same tolerance."""
    lrb = Lrb()
    e = lrb.element_2d(FULL_SCALE, None, H_FULL)
    k0 = lrb.initial(e)
    c = [[BETA_K0 * k0[3 + i][3 + j] for j in range(2)] for i in range(2)]

    def state(d):
        f, k = lrb.trial(e, [0.0, 0.0, 0.0, d[0], d[1], 0.0])
        return f[3:5], [[k[3 + i][3 + j] for j in range(2)] for i in range(2)]

    d = [0.0, 0.0]
    for step in range(1, 11):  # gravity, load control
        target = [0.0, -W * step / 10.0]
        for _ in range(50):
            f, k = state(d)
            dd = solve2(k, [target[0] - f[0], target[1] - f[1]])
            d = [d[0] + dd[0], d[1] + dd[1]]
            if max(abs(dd[0]), abs(dd[1])) < TOL:
                break
        state(d)
        lrb.lib.lrb_element_commit(e)
    v, a = [0.0, 0.0], [0.0, 0.0]
    a1, a2 = 1.0 / (BETA * dt * dt), GAMMA / (BETA * dt)
    out = []
    for n in range(steps):
        agn = ag[n + 1] if n + 1 < len(ag) else 0.0
        p = [-mass * agn, -W]
        dn = list(d)
        x = list(d)
        for _ in range(50):
            acc = [a1 * (x[i] - dn[i]) - v[i] / (BETA * dt) - (0.5 / BETA - 1.0) * a[i]
                   for i in range(2)]
            vel = [v[i] + dt * ((1 - GAMMA) * a[i] + GAMMA * acc[i]) for i in range(2)]
            f, k = state(x)
            r = [p[i] - mass * acc[i] - (c[i][0] * vel[0] + c[i][1] * vel[1]) - f[i]
                 for i in range(2)]
            jac = [[mass * a1 * (i == j) + a2 * c[i][j] + k[i][j] for j in range(2)]
                   for i in range(2)]
            dx = solve2(jac, r)
            x = [x[0] + dx[0], x[1] + dx[1]]
            if max(abs(dx[0]), abs(dx[1])) < TOL:
                break
        f, _ = state(x)
        lrb.lib.lrb_element_commit(e)
        acc = [a1 * (x[i] - dn[i]) - v[i] / (BETA * dt) - (0.5 / BETA - 1.0) * a[i]
               for i in range(2)]
        v = [v[i] + dt * ((1 - GAMMA) * a[i] + GAMMA * acc[i]) for i in range(2)]
        a, d = acc, x
        out.append((x[0], x[1], f[0]))
    lrb.lib.lrb_element_free(e)
    return out


def test_sdof_under_a_recorded_motion_matches_a_reference_newmark_loop():
    """FF01a (Northridge, Beverly Hills - Mulhol, unscaled), the first 15 s, on a
    full-scale bearing carrying 2000 kN. Agreement bound 1e-8 of the peak: both sides
    solve the same discrete equations to 1e-12 mm per step."""
    dt, ag = read_ground_motion("FF01a_NORTHR_MUL009.csv")
    mass = W / 9806.65
    steps = 1500
    os_ = opensees_sdof(dt, ag, mass, steps)
    ref = reference_sdof(dt, ag, mass, steps)
    peak_x = max(abs(r[0]) for r in ref)
    peak_f = max(abs(r[2]) for r in ref)
    dx = max(abs(o[0] - r[0]) for o, r in zip(os_, ref)) / peak_x
    dy = max(abs(o[1] - r[1]) for o, r in zip(os_, ref)) / max(abs(r[1]) for r in ref)
    df = max(abs(o[2] - r[2]) for o, r in zip(os_, ref)) / peak_f
    print(f"peak x {peak_x:.2f} mm, peak F {peak_f:.1f} kN; differences {dx:.2e} {dy:.2e} "
          f"{df:.2e}")
    assert peak_x > 20.0  # the lead core yields: a real nonlinear history
    assert max(dx, dy, df) < 1e-8


def test_eigen_of_the_isolated_mass_is_the_initial_stiffness_over_the_mass():
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, H_FULL)
    ops.fix(1, 1, 1, 1)
    ops.fix(2, 0, 1, 1)
    m = 0.2
    lro.lead_rubber_element(1, 1, 2, params=FULL_SCALE, mass=2.0 * m)
    lam = ops.eigen("-fullGenLapack", 1)[0]
    k0 = Lrb()
    e = k0.element_2d(FULL_SCALE, None, H_FULL)
    kxx = k0.initial(e)[3][3]
    k0.lib.lrb_element_free(e)
    assert lam == pytest.approx(kxx / m, rel=1e-12)


def building(mass_floor, storeys=3, k_storey=400.0):
    """A 2-D base-isolated shear building: node 2 is the base slab on the bearing (element
    1), nodes 3.. the floors, linked by elastic twoNodeLink storeys (shear k_storey kN/mm,
    axial and rotation stiff); lumped floor masses and gravity loads. Returns the number
    of nodes."""
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.fix(1, 1, 1, 1)
    z = H_FULL
    for n in range(2, storeys + 3):
        ops.node(n, 0.0, z)
        ops.mass(n, mass_floor, mass_floor, 0.0)
        ops.fix(n, 0, 0, 1)
        z += 3000.0
    lro.lead_rubber_element(1, 1, 2, params=FULL_SCALE)
    ops.uniaxialMaterial("Elastic", 1, 1.0e6)
    ops.uniaxialMaterial("Elastic", 2, k_storey)
    for n in range(2, storeys + 2):
        ops.element("twoNodeLink", 100 + n, n, n + 1, "-mat", 1, 2, "-dir", 1, 2,
                    "-orient", 0.0, 1.0, 0.0, -1.0, 0.0, 0.0)
    return storeys + 2


def test_base_isolated_building_under_a_recorded_motion_runs_to_the_end():
    """FF01a scaled by its FEMA P695 normalisation factor 0.65 x 2 (a strong motion), the
    whole record (30 s at 0.01 s): the analysis must converge at every step; the bearing
    stays in compression and its peak displacement is that of an isolation system."""
    dt, ag = read_ground_motion("FF01a_NORTHR_MUL009.csv")
    scale = 1.3
    floors = 4
    mass_floor = W / 9806.65 / floors
    top = building(mass_floor)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    for n in range(2, top + 1):
        ops.load(n, 0.0, -W / floors, 0.0)
    ops.system("UmfPack")
    ops.numberer("RCM")
    ops.constraints("Plain")
    ops.test("NormDispIncr", 1e-9, 30, 0)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.1)
    ops.analysis("Static")
    assert ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)
    ops.wipeAnalysis()
    lam = ops.eigen("-fullGenLapack", 2)
    w1, w2 = math.sqrt(lam[0]), math.sqrt(lam[1])
    zeta = 0.02  # 2 % Rayleigh damping at the first two modes (superstructure only)
    a0, a1 = 2 * zeta * w1 * w2 / (w1 + w2), 2 * zeta / (w1 + w2)
    ops.rayleigh(a0, 0.0, a1, 0.0)
    ops.timeSeries("Path", 2, "-dt", dt, "-values", *ag, "-factor", scale)
    ops.pattern("UniformExcitation", 2, 1, "-accel", 2)
    ops.system("UmfPack")
    ops.numberer("RCM")
    ops.constraints("Plain")
    ops.test("NormDispIncr", 1e-9, 30, 0)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")
    peak, p_min, done = 0.0, math.inf, 0
    for _ in range(len(ag) - 1):
        if ops.analyze(1, dt) != 0:
            break
        done += 1
        peak = max(peak, abs(ops.nodeDisp(2, 1)))
        p_min = min(p_min, ops.eleResponse(1, "P")[0])
    print(f"isolated periods {2 * math.pi / w1:.2f} s, {2 * math.pi / w2:.2f} s; "
          f"{done} steps; peak bearing displacement {peak:.1f} mm; min P {p_min:.0f} kN")
    assert done == len(ag) - 1
    assert 20.0 < peak < 600.0
    assert p_min > 0.0
