"""Models in N-m-s and kip-in-s (`units=` / `-units`): the bearing's parameters, in their
own units (presets kN-mm-s, files their `units` field), are converted into the model's,
and the model gives the kN-mm-s results converted (to 1e-10 relative)."""

from __future__ import annotations

import json

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import REPO, cyclic_path

# One model unit in kN and in mm, per system (the library's own factors are tested in the
# core; these are the definitions: 1 kip = 4.4482216152605 kN, 1 in = 25.4 mm).
FORCE_KN = {"kN-mm-s": 1.0, "N-m-s": 1e-3, "kip-in-s": 4.4482216152605}
LENGTH_MM = {"kN-mm-s": 1.0, "N-m-s": 1e3, "kip-in-s": 25.4}
H_MM = 117.0
P_KN = 178.0
TOL_MM = 1e-12
# The runs converge the same equations in different units, so they differ by round-off:
# measured over the 1200 steps of the cycle (2-D and 3-D, N-m-s and kip-in-s) 6e-14 in
# the forces and moments, 2e-11 in all (u where it crosses zero, 2e-14 mm against the
# 1e-3 mm floor); the requirement is 1e-10. Floors keep quantities that cross zero from
# dividing by nothing: 1e-3 kN for forces, 1e-3 kN mm for moments, 1e-3 mm for
# displacements (displacement control in metres or inches lands on u = 0 within 2e-14 mm).
BOUND = 1e-10


def thesis_cyclic(units: str | None, ndm: int = 2, params=None, **kwargs):
    """The thesis cyclic test (P = 178 kN held as a nodal load, two cycles of +/-150 mm in
    1 mm steps, past the critical point; top rotation fixed) in a model in `units` (None: kN-mm-s without the
    argument); returns per step, in kN and mm: (u, w, the element's end forces)."""
    f, l_ = FORCE_KN[units or "kN-mm-s"], LENGTH_MM[units or "kN-mm-s"]
    ndf = 3 if ndm == 2 else 6
    ops.wipe()
    ops.model("basic", "-ndm", ndm, "-ndf", ndf)
    vert = 2 if ndm == 2 else 3
    top = [0.0] * ndm
    top[vert - 1] = H_MM / l_
    ops.node(1, *([0.0] * ndm))
    ops.node(2, *top)
    ops.fix(1, *([1] * ndf))
    ops.fix(2, *((0, 0, 1) if ndm == 2 else (0, 1, 0, 1, 1, 1)))
    source = dict(params=params) if params is not None else dict(preset="thesis-lrb")
    lro.lead_rubber_element(1, 1, 2, units=units, **source, **kwargs)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    load = [0.0] * ndf
    load[vert - 1] = -P_KN / f
    ops.load(2, *load)
    ops.system("FullGeneral")
    ops.numberer("Plain")
    ops.constraints("Plain")
    ops.test("NormDispIncr", TOL_MM / l_, 50, 0)
    ops.algorithm("Newton")
    ops.integrator("LoadControl", 0.1)
    ops.analysis("Static")
    assert ops.analyze(10) == 0
    ops.loadConst("-time", 0.0)
    ops.timeSeries("Linear", 2)
    ops.pattern("Plain", 2, 2)
    ops.load(2, *([1.0] + [0.0] * (ndf - 1)))
    out, current, du_prev = [], 0.0, None
    for target in cyclic_path([150.0], 2, 1.0):
        du = (target - current) / l_
        if du != du_prev:
            ops.integrator("DisplacementControl", 2, 1, du)
            ops.analysis("Static")
            du_prev = du
        assert ops.analyze(1) == 0, f"{units}: step to {target} mm failed"
        current = target
        forces = ops.eleForce(1)
        # end forces: translations in kN, moments in kN mm
        rotational = [i % ndf >= ndm for i in range(2 * ndf)]
        forces = [x * f * (l_ if rot else 1.0) for x, rot in zip(forces, rotational)]
        out.append((ops.nodeDisp(2, 1) * l_, ops.nodeDisp(2, vert) * l_, forces))
    return out


def worst_difference(a, b) -> float:
    worst = 0.0
    ndf = len(a[0][2]) // 2
    for (ua, wa, fa), (ub, wb, fb) in zip(a, b, strict=True):
        worst = max(worst, abs(ua - ub) / max(abs(ub), 1e-3), abs(wa - wb) / max(abs(wb), 1e-3))
        for i, (x, y) in enumerate(zip(fa, fb)):
            floor = 1e-3  # kN, or kN mm for the moments
            worst = max(worst, abs(x - y) / max(abs(y), floor))
    return worst


@pytest.fixture(scope="module")
def reference_2d():
    return thesis_cyclic(None)


@pytest.mark.parametrize("units", ["N-m-s", "kip-in-s"])
def test_the_thesis_cyclic_test_in_other_units_gives_the_kn_mm_results_converted(
        units, reference_2d):
    ours = thesis_cyclic(units)
    worst = worst_difference(ours, reference_2d)
    print(f"{units}: worst relative difference {worst:.1e} over {len(ours)} steps")
    assert len(ours) == len(reference_2d) == 1200
    assert max(abs(r[2][3]) for r in ours) > 20.0  # a real cycle: the lead yields, 20+ kN
    assert worst < BOUND


@pytest.mark.parametrize("units", ["N-m-s", "kip-in-s"])
def test_the_same_in_3d(units):
    reference = thesis_cyclic(None, ndm=3)
    ours = thesis_cyclic(units, ndm=3)
    worst = worst_difference(ours, reference)
    print(f"3-D {units}: worst relative difference {worst:.1e}")
    assert worst < BOUND


def test_kn_mm_s_named_is_the_default_to_the_bit(reference_2d):
    assert thesis_cyclic("kN-mm-s") == reference_2d


def test_a_parameter_file_in_n_m_s_in_a_kn_mm_model_is_the_kn_mm_bearing(reference_2d):
    """The thesis LRB written in N-m-s (its `units` field) and converted into a kN-mm-s
    model gives the preset's results (the converted values differ from the preset's by
    round-off only)."""
    si = {
        "units": "N-m-s",
        "geometry": {"outer_diameter": 0.152, "inner_diameter": 0.030,
                     "rubber_layer_thickness": 0.003, "rubber_layers": 20,
                     "shim_thickness": 0.003},
        "rubber": {"shear_modulus": 1.08e6, "shape_factor": "lead-filled",
                   "shear_softening": 0.25, "tension_envelope": "plateau",
                   "tension_damage": 0.0},
        "lead": {"stiffness": 4.0e5, "alpha": 0.01, "yield_displacement": 0.0125},
    }
    ours = thesis_cyclic("kN-mm-s", params=si)
    worst = worst_difference(ours, reference_2d)
    print(f"N-m-s file in a kN-mm-s model: worst relative difference {worst:.1e}")
    assert worst < BOUND


def test_a_parameter_object_with_to_json_is_the_bearing_it_describes(reference_2d):
    """`params=` takes a parameter object (anything with `to_json()`, as `lead_rubber.Params`
    of the Python package has): the thesis LRB's file as such an object gives the preset's
    results to the bit."""
    import json
    import tomllib

    text = (REPO / "docs" / "examples" / "thesis-lrb.toml").read_text()

    class Params:
        def to_json(self) -> str:
            return json.dumps(tomllib.loads(text))

    assert thesis_cyclic("kN-mm-s", params=Params()) == reference_2d


def test_print_and_json_report_the_models_units(tmp_path):
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, 0.117)
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb", units="N-m-s")
    path = tmp_path / "model.json"
    ops.printModel("-JSON", "-file", str(path))
    element = json.loads(path.read_text())["StructuralAnalysisModel"]["geometry"]["elements"][0]
    assert element["params"]["units"] == "N-m-s"
    assert element["params"]["geometry"]["outer_diameter"] == pytest.approx(0.152, rel=1e-15)
    assert element["params"]["lead"]["stiffness"] == pytest.approx(4.0e5, rel=1e-15)
    # the printed mapping rebuilds the same bearing in the same model (no conversion)
    lro.lead_rubber_element(2, 1, 2, params=element["params"])
    ops.printModel("-JSON", "-file", str(path))
    elements = json.loads(path.read_text())["StructuralAnalysisModel"]["geometry"]["elements"]
    assert elements[1]["flatValues"] == elements[0]["flatValues"]


def test_the_tcl_syntax_takes_units(tmp_path):
    def state():
        ops.timeSeries("Linear", 1)
        ops.pattern("Plain", 1, 1)
        ops.load(2, 1.0, 0.0, 0.0)
        ops.test("NormDispIncr", 1e-15, 50, 0)
        ops.algorithm("Newton")
        ops.system("FullGeneral")
        ops.integrator("DisplacementControl", 2, 1, 0.01)
        ops.analysis("Static")
        assert ops.analyze(1) == 0
        return [ops.eleResponse(1, r) for r in ("globalForce", "tangent", "state")]

    def model():
        ops.wipe()
        ops.model("basic", "-ndm", 2, "-ndf", 3)
        ops.node(1, 0.0, 0.0)
        ops.node(2, 0.0, 0.117)
        ops.fix(1, 1, 1, 1)
        ops.fix(2, 0, 0, 1)

    model()
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb", units="N-m-s")
    python = state()
    model()
    lro.library().add_element_args(["1", "1", "2", "-preset", "thesis-lrb", "-units", "N-m-s"])
    assert state() == python
    assert abs(python[0][3]) > 1e3  # newtons: 10 mm of shear is kN in kN-mm


@pytest.mark.parametrize("call", [
    lambda: lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb", units="lbf-yd-s"),
    lambda: lro.library().add_element_args(["1", "1", "2", "-preset", "thesis-lrb", "-units",
                                            "lbf-yd-s"]),
])
def test_an_unknown_unit_system_is_a_parameter_error_naming_the_field(call):
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, 117.0)
    with pytest.raises(lro.ParameterError, match=r"units = lbf-yd-s: must be FORCE-LENGTH-s "
                                                 r"with FORCE one of N, kN, MN, lbf, kip"):
        call()
    assert ops.getEleTags() == []


def test_units_must_be_a_name_and_minus_units_needs_one():
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, 117.0)
    with pytest.raises(lro.ParameterError, match="units must be a unit system"):
        lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb", units=1000)
    with pytest.raises(lro.ParameterError, match="-units needs a unit system"):
        lro.library().add_element_args(["1", "1", "2", "-preset", "thesis-lrb", "-units"])
