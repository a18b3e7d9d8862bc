#!/usr/bin/env python3
"""OpenSees LeadRubberX (openseespy) on the Kalpakidis et al. (2010) 20-in LRB heating test.

    /work/venv-lrx/bin/python scripts/kalpakidis/leadrubberx.py [--test CSV] [--out CSV]
        [--tags 1,1,1,1,1] [--tc 0.0127] [--velocity central|backward|forward|none]

Units: N, m, s inside the model; the output CSV has time_s, u_mm, F_kN.

Model (3-D, 6 DOF per node):
  * node 1 at (0, 0, 0), fully fixed; node 2 at (0, 0, h), h = n tr + (n-1) ts; the element
    axis (local x) is global Z and local y is global X, so the basic shear deformation and
    force ub(1), qb(1) are the bearing's shear displacement and force in X;
  * node 2: Y translation and the three rotations fixed (the test rig keeps the plates
    parallel), Z (vertical) free and loaded by the axial compression, X imposed;
  * LeadRubberX with heating on (tag5 = 1) and, by default, every other option on too
    (tag1 cavitation, tag2 buckling-load reduction with the overlap area, tag3 shear
    stiffness ke(P), tag4 vertical stiffness Kv(u)) and the rubber cover tc = 12.7 mm;
    the heating constants (defaults of the element) are written out explicitly; kc, PhiM,
    ac, sDratio, the element mass and cd are the element's defaults (cd = 0). With the
    heating alone (--tags 0,0,0,0,1 --tc 0) the first-cycle peak is 323.7 kN instead of
    about 315 kN: the README figure needs the axial-load reduction of the shear stiffness
    (tag3; with the cover included also tag2);
  * step 1, static: the axial load 1441 kN in 10 load-control steps (X is free and unloaded
    and stays at zero), then loadConst -time 0 so that the heating clock (the element uses
    the absolute domain time in tau = alpha_s t / a^2) starts with the cycling;
  * step 2, dynamic: the measured displacement u(t) is imposed on node 2, X, through a
    MultipleSupport pattern: groundMotion Plain with a -disp and a -vel Path series
    (v = du/dt of the measured samples, central differences), imposedMotion(2, 1, gm);
    Newmark (gamma = 1/2, beta = 1/4), dt = 0.01 s, Transformation constraint handler.
    LeadRubberX heats with the node velocities (v in the heat source), so the velocity must
    be imposed with the displacement: with --velocity none (no -vel series) the imposed DOF
    has zero velocity and the lead does not heat at all;
  * mass: the imposed DOF needs none (the Transformation handler removes it); node 2 carries
    a small mass (1 kg in X, Y, Z) so that the only free DOF, the vertical one, has a proper
    dynamic equation. The axial force stays at the static value (nothing excites the
    vertical DOF), and the recorded force is the element's basic shear force qb(1), not a
    reaction, so no inertia enters it; 1e-6 kg or the 146 890 kg supported mass give the
    same peaks to 0.1 kN.
"""
import argparse
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
DATA = os.path.join(ROOT, "docs", "data", "kalpakidis-2010")

# Bearing (SI: N, m, s) - see docs/data/kalpakidis-2010/README.md.
FY = 207155.0        # lead yield force Fy (LeadRubberX uses it as qYield0 as is), N
ALPHA = 0.0381       # ratio of post-yield to initial stiffness
G = 0.87e6           # rubber shear modulus, Pa
KBULK = 2000e6       # rubber bulk modulus, Pa
D1 = 0.1397          # lead core diameter, m
D2 = 0.508           # outer diameter, m
TS = 0.00476         # shim thickness, m
TR = 0.009525        # rubber layer thickness, m
N_LAYERS = 16        # number of rubber layers
TC = 0.0127          # rubber cover thickness, m (element default 0)
P_AXIAL = 1441e3     # axial compression, N (146 890 kg x 9.81 m/s^2)
# LeadRubberX optional arguments, element defaults
KC = 10.0            # cavitation parameter
PHI_M = 0.5          # damage index
AC = 1.0             # strength degradation parameter
SD_RATIO = 0.5       # shear distance ratio
ELE_MASS = 0.0       # bearing mass, kg
CD = 0.0             # viscous damping coefficient, N s/m
QL = 11200.0         # lead density, kg/m^3
CL = 130.0           # lead specific heat, J/(kg C)
KS = 50.0            # steel thermal conductivity, W/(m C)
AS = 1.41e-5         # steel thermal diffusivity, m^2/s
TAGS = (1, 1, 1, 1, 1)  # tag1 cavitation, tag2 buckling, tag3 ke(P), tag4 Kv(u), tag5 heating
NODE_MASS = 1.0      # kg, translational mass of node 2
DT = 0.01            # s


def read_test(path):
    """time (s) and displacement (m) of the measured file."""
    with open(path, encoding="utf-8") as fh:
        lines = [ln for ln in fh if ln.strip() and not ln.startswith("#")]
    header = [h.strip() for h in lines[0].split(",")]
    data = np.array([[float(x) for x in ln.split(",")] for ln in lines[1:]])
    t = data[:, header.index("time_s")]
    u = data[:, header.index("u_mm")] * 1e-3
    if not np.allclose(np.diff(t), DT, atol=1e-6) or abs(t[0]) > 1e-9:
        sys.exit(f"{path}: the time axis is not 0, {DT}, {2 * DT}, ... s")
    return t, u


def velocity(u, method="central"):
    """du/dt of the sampled displacement: central differences (one-sided at the two ends),
    backward or forward differences."""
    if method == "central":
        return np.gradient(u, DT)
    d = np.diff(u) / DT
    if method == "backward":
        return np.concatenate(([0.0], d))
    if method == "forward":
        return np.concatenate((d, [0.0]))
    raise ValueError(method)


def element_args(tags=TAGS, tc=TC):
    """LeadRubberX arguments after the node tags (34 in all with eleTag, iNode, jNode)."""
    return [FY, ALPHA, G, KBULK, D1, D2, TS, TR, N_LAYERS,
            0.0, 0.0, 1.0,          # x: element axis = global Z
            1.0, 0.0, 0.0,          # y: local y = global X
            KC, PHI_M, AC, SD_RATIO, ELE_MASS, CD, tc, QL, CL, KS, AS, *tags]


def run(u, tags=TAGS, tc=TC, vel_method="central", node_mass=NODE_MASS, quiet=False):
    """Imposes u (m, samples at DT) and returns an array (time, ub, qb) in s, m, N."""
    import openseespy.opensees as ops

    nstep = len(u) - 1
    h = N_LAYERS * TR + (N_LAYERS - 1) * TS

    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    ops.node(1, 0.0, 0.0, 0.0)
    ops.node(2, 0.0, 0.0, h)
    ops.fix(1, 1, 1, 1, 1, 1, 1)
    ops.fix(2, 0, 1, 0, 1, 1, 1)
    ops.mass(2, node_mass, node_mass, node_mass, 0.0, 0.0, 0.0)
    ops.element("LeadRubberX", 1, 1, 2, *element_args(tags, tc))

    # 1) axial load, static
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, 0.0, -P_AXIAL, 0.0, 0.0, 0.0)
    ops.constraints("Transformation")
    ops.numberer("Plain")
    ops.system("BandGeneral")
    ops.test("NormDispIncr", 1e-12, 50)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.1)
    ops.analysis("Static")
    if ops.analyze(10) != 0:
        sys.exit("LeadRubberX: the axial-load (static) analysis failed")
    ops.loadConst("-time", 0.0)
    uz0 = ops.nodeDisp(2, 3)
    ops.wipeAnalysis()

    # 2) imposed lateral displacement with its velocity, dynamic
    ops.timeSeries("Path", 2, "-dt", DT, "-values", *u.tolist(), "-useLast")
    gm = ["-disp", 2]
    vel = np.zeros_like(u)
    if vel_method != "none":
        vel = velocity(u, vel_method)
        ops.timeSeries("Path", 3, "-dt", DT, "-values", *vel.tolist(), "-useLast")
        gm += ["-vel", 3]
    ops.pattern("MultipleSupport", 2)
    ops.groundMotion(1, "Plain", *gm)
    ops.imposedMotion(2, 1, 1)
    ops.constraints("Transformation")
    ops.numberer("Plain")
    ops.system("BandGeneral")
    ops.test("NormDispIncr", 1e-12, 50)
    ops.algorithm("Newton")
    ops.integrator("Newmark", 0.5, 0.25)
    ops.analysis("Transient")

    out = np.zeros((nstep + 1, 3))
    temp = np.zeros(nstep + 1)
    vmax_node = 0.0
    par = ops.eleResponse(1, "parameters")
    for k in range(1, nstep + 1):
        if ops.analyze(1, DT) != 0:
            sys.exit(f"LeadRubberX: the dynamic analysis failed at step {k} (t = {k * DT:.2f} s)")
        ub = ops.eleResponse(1, "basicDeformation")
        qb = ops.eleResponse(1, "basicForce")
        par = ops.eleResponse(1, "parameters")  # Fcn, Fcrn, Kv, ke, DeltaT, qYield
        out[k] = (k * DT, ub[1], qb[1])
        temp[k] = par[4]
        vmax_node = max(vmax_node, abs(ops.nodeVel(2, 1)))
    if not quiet:
        print(f"LeadRubberX: tags {','.join(map(str, tags))}, tc = {tc * 1e3:g} mm, h = {h:.4f} m, "
              f"vertical displacement under P {uz0 * 1e3:.3f} mm; peak X velocity of node 2 "
              f"{vmax_node:.3f} m/s (imposed {np.abs(vel).max():.3f} m/s); lead temperature "
              f"rise {temp[-1]:.1f} C at the end (max {temp.max():.1f} C), qYield "
              f"{FY / 1e3:.1f} -> {par[5] / 1e3:.1f} kN, ke at the end {par[3] / 1e3:.0f} kN/m")
    ops.wipe()
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--test", default=os.path.join(DATA, "test.csv"), help="measured history")
    ap.add_argument("--out", default=os.path.join(DATA, "leadrubberx.csv"), help="output CSV")
    ap.add_argument("--tags", default=",".join(map(str, TAGS)),
                    help="tag1..tag5 of LeadRubberX (default %(default)s)")
    ap.add_argument("--tc", type=float, default=TC, help="cover thickness, m (default %(default)s)")
    ap.add_argument("--velocity", default="central",
                    choices=("central", "backward", "forward", "none"),
                    help="velocity series imposed with the displacement (default central "
                         "differences; none = displacement only)")
    args = ap.parse_args(argv)
    tags = tuple(int(x) for x in args.tags.split(","))
    if len(tags) != 5:
        ap.error("--tags needs five integers")

    t, u = read_test(args.test)
    res = run(u, tags=tags, tc=args.tc, vel_method=args.velocity)
    res[:, 0] = t
    eargs = " ".join(f"{a:g}" for a in element_args(tags, args.tc))
    with open(args.out, "w", encoding="utf-8") as fh:
        fh.write("# OpenSees LeadRubberX (openseespy 3.7.1.2) driven by the measured displacement "
                 "of test.csv with its velocity (MultipleSupport), axial load 1441 kN, dt = 0.01 s; "
                 "F_kN = element basic shear force\n")
        fh.write(f"# produced by scripts/kalpakidis/leadrubberx.py (velocity: {args.velocity}); "
                 f"element LeadRubberX 1 1 2 {eargs}\n")
        fh.write("time_s,u_mm,F_kN\n")
        for ti, ui, fi in res:
            fh.write(f"{ti:.2f},{ui * 1e3:.4f},{fi * 1e-3:.4f}\n")
    print(f"wrote {os.path.relpath(args.out)} ({len(res)} rows)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
