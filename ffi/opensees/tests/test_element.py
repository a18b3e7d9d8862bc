"""What OpenSees users rely on: responses and recorders, reset/remove/wipe, trial/commit/
revert, failed trials and step cutting, clear errors for bad input, the bearing given as
flat parameter values, and what Print (printModel) shows."""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import Lrb, analysis_static, bearing_2d, cyclic_path, our_record_2d, push


def test_element_is_a_first_class_opensees_element(tmp_path):
    bearing_2d("thesis-lrb", 178.0)
    assert ops.eleType(1) == "LeadRubberMechanistic2d"
    assert ops.eleNodes(1) == [1, 2]
    assert ops.getEleTags() == [1]
    assert lro.is_lead_rubber_element(1)
    out = tmp_path / "basic.out"
    ops.recorder("Element", "-file", str(out), "-ele", 1, "basicForce")
    ops.record()  # the state after the axial load (recorders added later start here)
    rows = [ops.eleResponse(1, "basicForce")]
    rows += push([1.0 * i for i in range(1, 41)], record=lambda: ops.eleResponse(1, "basicForce"))
    ops.remove("recorders")  # flushes and closes the file
    recorded = [float(x) for line in out.read_text().splitlines() for x in line.split()]
    flat = [x for row in rows for x in row]
    assert len(recorded) == len(flat)
    assert recorded == pytest.approx(flat, rel=1e-5, abs=1e-9)  # the file has 6 digits
    # Every response name has the documented length; values are consistent. The record
    # is the bearing record of the parameters, then the 6 nodal displacements.
    record = Lrb().record_len("thesis-lrb", "element2d_state_len")
    assert record == Lrb().record_len("thesis-lrb", "state_len") + 6
    lengths = {"globalForce": 6, "force": 6, "basicForce": 3, "basicDeformation": 3,
               "localForce": 6, "tangent": 36, "state": record, "committedState": record,
               "z": 1, "theta": 1, "P": 1, "F": 1, "leadForce": 1, "shearDeformation": 1,
               "geometricShortening": 1, "lateralStiffness": 1, "localSolve": 3, "eps0": 1,
               "eps_max_peak": 1, "eps_max": 20, "limitStates": 1}
    for name in lro.RESPONSES:
        assert len(ops.eleResponse(1, name)) == lengths[name], name
    assert ops.eleResponse(1, "globalForce") == ops.eleForce(1)
    assert ops.eleResponse(1, "P")[0] == pytest.approx(178.0, rel=1e-12)
    assert ops.eleResponse(1, "basicForce")[0] == -ops.eleResponse(1, "P")[0]
    # Node 2 moved by -40 mm along local y... global x = -local y: the basic shear is -40.
    assert ops.eleResponse(1, "basicDeformation")[1] == pytest.approx(-40.0, abs=1e-12)
    assert ops.eleResponse(1, "limitStates") == [0.0]  # in compression, short of any limit
    assert ops.eleResponse(1, "eps0")[0] < 0.0  # compression shortens the springs
    assert ops.eleResponse(1, "nothingOfThatName") == []


def test_commit_revert_and_reset_map_onto_the_element():
    bearing_2d("thesis-lrb", 178.0)
    first = push(cyclic_path([30.0], 1, 2.0), record=our_record_2d)
    ops.reset()  # revertToStart on the domain and the element: the virgin state
    assert ops.eleResponse(1, "z") == [0.0]
    assert ops.eleResponse(1, "committedState")[0:2] == [0.0, 0.0]
    # The domain's displacements are zero again; the same analysis gives the same results
    # (re-equilibrate under the constant axial load first: a zero load increment).
    analysis_static()
    ops.integrator("LoadControl", 0.0)
    ops.analysis("Static")
    assert ops.analyze(1) == 0
    again = push(cyclic_path([30.0], 1, 2.0), record=our_record_2d)
    flat = lambda rs: [x for r in rs for x in r]  # noqa: E731
    assert flat(again) == pytest.approx(flat(first), rel=1e-12, abs=1e-12)


def uplift_model() -> None:
    """A vertical thesis-lrb bearing whose top plate (node 2) moves vertically only."""
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, 117.0)
    ops.fix(1, 1, 1, 1)
    ops.fix(2, 1, 0, 1)
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")


def test_an_uplifted_bearing_reports_tension_and_cavitation_in_limit_states():
    """Pulling the top plate up puts the bearing in tension and, past the cavitation
    strain, its springs cavitate: every step converges (tension is solved, not refused),
    `limitStates` has the tension (1) and cavitation (2) bits, the axial force levels off
    at the cavitation capacity Ab 3 G0 = 56.5 kN (thesis-lrb's springs stay flat past it),
    and the springs remember the largest strain they reached."""
    uplift_model()
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, 1.0, 0.0)
    analysis_static()
    limits = []
    for _ in range(10):
        ops.integrator("DisplacementControl", 2, 2, 0.1)
        ops.analysis("Static")
        assert ops.analyze(1) == 0
        limits.append(int(ops.eleResponse(1, "limitStates")[0]))
    assert ops.nodeDisp(2, 2) == pytest.approx(1.0, abs=1e-12)
    p = ops.eleResponse(1, "P")[0]
    capacity = math.pi * (152.0**2 - 30.0**2) / 4.0 * 3.0 * 1.08e-3
    print(f"uplift 1 mm: P = {p:.6f} kN (capacity {capacity:.6f} kN), limits {limits}")
    assert p == pytest.approx(-capacity, rel=1e-9)
    assert all(x & 1 for x in limits), "tension from the first step"
    assert limits[-1] & 3 == 3, "tension and cavitation at 1 mm"
    assert limits[-1] & ~(1 | 2 | 32) == 0, "no shear or displacement limit state"
    peak = ops.eleResponse(1, "eps_max_peak")[0]
    memory = ops.eleResponse(1, "eps_max")
    assert len(memory) == 20 and peak > 0.0
    assert max(memory) == peak and ops.eleResponse(1, "eps0")[0] == pytest.approx(peak)


def test_a_failed_state_determination_fails_the_step_and_step_cutting_recovers_up_to_the_range():
    """A trial the element refuses (the top plate imposed 30 m sideways and 300 mm down at
    once, far outside the model's range |u| <= 2 (Do + H) = 538 mm, -2 H <= w <= Tr + |u|;
    docs/reliability.md section 2): `update` fails (our message is kept), the step fails,
    the domain and the element stay at the committed state, and the usual OpenSees loop
    "analyze; on failure halve the step" advances in smaller steps up to the edge of the
    range, where every further step is refused naming it."""
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, 117.0)
    ops.fix(1, 1, 1, 1)
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.sp(2, 1, -30000.0)  # imposed displacements (the top rotation stays free)
    ops.sp(2, 2, -300.0)
    analysis_static()
    ops.constraints("Transformation")  # non-homogeneous single-point constraints
    done, step, cuts = 0.0, 1.0, 0
    while step > 1e-3 and done < 1.0:
        ops.integrator("LoadControl", step)
        ops.analysis("Static")
        if ops.analyze(1) == 0:
            done += step
            continue
        cuts += 1
        assert "state determination failed" in lro.last_error(1)
        assert "outside the model's range" in lro.last_error(1)
        assert ops.nodeDisp(2, 1) == pytest.approx(-30000.0 * done, rel=1e-12)  # reverted
        assert ops.eleResponse(1, "basicDeformation")[0] == pytest.approx(-300.0 * done)
        step /= 2.0
    print(f"{cuts} cuts, done {done}")
    assert cuts >= 1
    # Within the last step (1e-3 of 30 m) of the lateral range's edge, not past it.
    assert 538.0 - 2 * 30.0 <= 30000.0 * done <= 538.0


def test_remove_and_wipe_delete_the_element():
    before = lro.live_elements()
    bearing_2d("thesis-lrb", 50.0)
    assert lro.live_elements() == before + 1
    ops.remove("element", 1)
    assert lro.live_elements() == before
    assert not lro.is_lead_rubber_element(1)
    bearing_2d("thesis-elastomeric", 50.0)
    assert lro.live_elements() == before + 1
    ops.wipe()
    assert lro.live_elements() == before


def two_nodes(ndm=2, ndf=3, coincident=False):
    ops.model("basic", "-ndm", ndm, "-ndf", ndf)
    ops.node(1, *([0.0] * ndm))
    top = [0.0] * ndm
    if not coincident:
        top[1 if ndm == 2 else 2] = 117.0
    ops.node(2, *top)


@pytest.mark.parametrize("kwargs,error,needle", [
    (dict(preset="no-such-bearing"), lro.ParameterError, "no-such-bearing"),
    (dict(params={"geometry": {}}), lro.ParameterError, "outer_diameter"),
    (dict(params="[lead]\nalpha = 2.0\n"), lro.ParameterError, "missing"),
    (dict(params=[1.0, 2.0]), lro.ParameterError, "values"),
    (dict(preset="thesis-lrb", params={}), lro.ParameterError, "exactly one"),
    (dict(preset="thesis-lrb", shear_dist=1.5), lro.GeometryError, "shear_distance"),
    (dict(preset="thesis-lrb", orient=(1.0,)), lro.GeometryError, "orient"),
    (dict(preset="thesis-lrb", orient=(1.0, 0.0)), lro.GeometryError, "orientation"),
    (dict(preset="thesis-lrb", mass=-1.0), lro.GeometryError, "mass"),
    (dict(preset="thesis-lrb", rot_stiffness=-5.0), lro.GeometryError, "rot_stiffness"),
])
def test_bad_parameters_raise_clear_errors(kwargs, error, needle):
    two_nodes()
    with pytest.raises(error, match=needle):
        lro.lead_rubber_element(1, 1, 2, **kwargs)
    assert ops.getEleTags() == []


def test_a_toml_parameter_file_and_toml_text_both_make_an_element():
    from helpers import FULL_SCALE
    two_nodes()
    lro.lead_rubber_element(1, 1, 2, params=FULL_SCALE)
    lro.lead_rubber_element(2, 1, 2, params=FULL_SCALE.read_text())
    assert ops.getEleTags() == [1, 2]


def test_model_errors_name_the_problem():
    two_nodes()
    with pytest.raises(lro.ModelError, match="node 7 does not exist"):
        lro.lead_rubber_element(1, 1, 7, preset="thesis-lrb")
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    with pytest.raises(lro.ModelError, match="element 1 already exists"):
        lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    ops.wipe()
    two_nodes(ndm=2, ndf=2)
    with pytest.raises(lro.ModelError, match="DOFs"):
        lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    ops.wipe()
    two_nodes(coincident=True)  # zero length: needs an orientation
    with pytest.raises(lro.GeometryError, match="orientation"):
        lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb", orient=(0.0, 1.0))
    assert ops.getEleTags() == [1]


def test_rayleigh_damping_only_with_do_rayleigh():
    """-doRayleigh semantics: the domain's Rayleigh factors reach the element's damping
    matrix only when asked for (through OpenSees's own Element::getDamp)."""
    from helpers import Lrb
    for do, expect in ((False, 0.0), (True, 1.0)):
        ops.wipe()
        two_nodes()
        lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb", mass=0.01, do_rayleigh=do)
        ops.fix(1, 1, 1, 1)
        ops.fix(2, 0, 0, 1)
        ops.rayleigh(0.0, 0.0, 0.01, 0.0)
        ops.system("FullGeneral")
        ops.numberer("Plain")
        ops.constraints("Plain")
        ops.test("NormDispIncr", 1e-12, 20, 0)
        ops.algorithm("Newton")
        ops.integrator("Newmark", 0.5, 0.25)
        ops.analysis("Transient")
        ops.setNodeVel(2, 1, 100.0)  # a velocity: damping forces appear in the residual
        assert ops.analyze(1, 0.001) == 0
        lrb = Lrb()
        e = lrb.element_2d(None, "thesis-lrb", 117.0)
        kxx = lrb.initial(e)[3][3]
        lrb.lib.lrb_element_free(e)
        # eleResponse 'globalForce' excludes damping; the reaction-free check: the
        # element's damping matrix is beta_K0 K0 (or zero) -- read it through the
        # resisting force including inertia, via the nodal reaction of node 1.
        ops.reactions("-dynamic", "-rayleigh")
        r_dyn = ops.nodeReaction(1, 1)
        ops.reactions()
        r_static = ops.nodeReaction(1, 1)
        v = ops.nodeVel(2, 1)
        damping = -(r_dyn - r_static)  # the element's damping force at node 1 is -c v_J
        assert damping == pytest.approx(-expect * 0.01 * kxx * v * -1.0, rel=1e-6, abs=1e-12)


# ------------------------------------------------------- flat parameter values --

# The thesis specimens as flat values (the order of lro.FLAT_PARAMS), typed from the thesis
# tables (docs/examples/thesis-lrb.toml): shape factor -2 / -1 = the lead-filled /
# hole-free rule, bulk modulus and cavitation stress 0 = their defaults.
FLAT = {
    "thesis-lrb": [152.0, 30.0, 3.0, 20, 3.0, 1.08e-3, -2, 0, 0.25, 0, 0.0, 20,
                   0.4, 0.01, 12.5, 2.0, 0.1, 0.9],
    "thesis-elastomeric": [152.0, 30.0, 3.0, 20, 3.0, 1.08e-3, -1, 0, 0.25, 0, 0.0, 20],
}


class FlatValues:
    """bearing_2d's `element`: our element from flat parameter values."""

    height = 117.0

    def __init__(self, values):
        self.values = values

    def __call__(self, tag, i, j):
        lro.lead_rubber_element(tag, i, j, params=self.values)


def schema_reading(values) -> dict:
    """The parameter mapping with the same fields as flat `values` (the order of
    lro.FLAT_PARAMS), every other field left to the schema's default: what the flat
    array means (its 0 = default entries and shape-factor rules written as the schema
    writes them)."""
    spec: dict = {}
    for name, v in zip(lro.FLAT_PARAMS, values):
        section, key = name.split(".")
        if key in ("bulk_modulus", "cavitation_stress") and v == 0:
            continue
        if key == "shape_factor" and v in (-1, -2):
            v = "hole-free" if v == -1 else "lead-filled"
        elif key in ("rubber_layers", "springs"):
            v = int(v)
        spec.setdefault(section, {})[key] = v
    if spec.get("lead", {}).get("stiffness", 0) == 0:
        spec.pop("lead", None)
    return spec


def run_cycle(preset: str, element=None) -> list[list[float]]:
    """The thesis test: P = 178 kN, then one cycle to +/-60 mm (100 % shear strain, past
    the lead's 12.5 mm yield) at 2 mm steps. Per step: the element's global force (6), its
    tangent (36), its record (the bearing record, then the 6 nodal displacements;
    lrb_element2d_state_len) and node 2's displacements (3)."""
    bearing_2d(preset, 178.0, element=element)
    path = cyclic_path([60.0], 1, 2.0)
    rows = push(path, record=lambda: (ops.eleForce(1) + ops.eleResponse(1, "tangent")
                                      + ops.eleResponse(1, "state") + ops.nodeDisp(2)))
    assert len(rows) == len(path) == 120
    return rows


def bits(rows) -> list[str]:
    """Every number as its bit pattern (float.hex: signed zeros and the last ulp count)."""
    return [float(x).hex() for row in rows for x in row]


def test_the_thesis_flat_values_are_the_presets_own_values_to_the_bit():
    lrb = Lrb()
    for preset, values in FLAT.items():
        padded = [float(x) for x in values] + [0.0] * (18 - len(values))
        assert [x.hex() for x in lrb.preset_values(preset)] == [x.hex() for x in padded]


@pytest.mark.parametrize("preset", ["thesis-lrb", "thesis-elastomeric"])
def test_an_element_from_flat_values_is_bit_identical_to_the_schema_reading_of_them(preset):
    """No conversion is involved: the Python floats reach lrb_params_from_values as the
    same doubles, which build the parameter set the schema builds from the same fields.
    So forces, tangents, state records and the equilibrium displacements are equal to the
    bit at every step (120 steps x (6 + 36 + record + 3) numbers), and Print says the same. (That set is
    not the preset itself: the flat array has no entry for the tension law, which takes
    the schema's default, while the presets keep the thesis's plateau without damage;
    this cycle cavitates springs on the tension side, so it tells them apart, see the
    next test.)"""
    reference = run_cycle(preset, element=FlatValues(schema_reading(FLAT[preset])))
    ref_print = element_block(print_text(), 1)
    flat = run_cycle(preset, element=FlatValues(FLAT[preset]))
    a, b = bits(reference), bits(flat)
    differing = sum(x != y for x, y in zip(a, b))
    print(f"{preset}: {len(a)} numbers compared, {differing} differ")
    record = Lrb().record_len(preset, "element2d_state_len")
    assert len(a) == len(b) == 120 * (6 + 36 + record + 3)
    assert a == b
    assert element_block(print_text(), 1) == ref_print


def test_flat_values_of_a_preset_give_that_preset_bit_for_bit_through_cavitation():
    """The flat values take the schema's default tension law, the thesis plateau without
    damage, which is the presets' law (theory.md §4): a cycle that cavitates springs gives
    the preset's forces and limit states bit for bit before and after the first
    cavitation."""
    def cycle(element=None):
        bearing_2d("thesis-lrb", 178.0, element=element)
        path = cyclic_path([60.0], 1, 2.0)
        return push(path, record=lambda: (ops.eleForce(1)
                                          + ops.eleResponse(1, "limitStates")))
    preset = cycle()
    flat = cycle(FlatValues(FLAT["thesis-lrb"]))
    cavitated = [i for i, row in enumerate(preset) if int(row[-1]) & 2]
    assert cavitated, "the cycle cavitates springs"
    print(f"first cavitation at step {cavitated[0]} of {len(preset)}")
    assert bits(preset) == bits(flat)


def test_flat_values_with_the_shape_factor_as_a_number_match_the_rule_to_1e_12():
    """A conversion: the lead-filled rule S = (Do^2 - Di^2)/(4 Do tr) replaced by the
    number Python computes for it (12.173245614035087). Bound 1e-12 relative (1 kN / 1 mm
    floor); measured: 0 (the same double, the inputs are exact integers), printed."""
    values = list(FLAT["thesis-lrb"])
    do, di, tr = values[0], values[1], values[2]
    values[6] = (do * do - di * di) / (4.0 * do * tr)
    reference = run_cycle("thesis-lrb", element=FlatValues(FLAT["thesis-lrb"]))
    converted = run_cycle("thesis-lrb", element=FlatValues(values))
    worst = 0.0
    for ra, rb in zip(reference, converted):
        for x, y in zip(ra, rb):
            worst = max(worst, abs(x - y) / max(abs(x), 1.0))
    print(f"S = {values[6]!r}: largest relative difference {worst:.3g}")
    assert worst <= 1e-12


@pytest.mark.parametrize("index,value,needle", [
    (5, "soft", "values[5] (rubber.shear_modulus) = 'soft' is not a number"),
    (0, None, "values[0] (geometry.outer_diameter) = None is not a number"),
    (2, math.nan, "values[2] (geometry.rubber_layer_thickness)` is not finite (NaN)"),
    (12, math.inf, "values[12] (lead.stiffness)` is not finite (inf)"),
    (0, -152.0, "values[0] (geometry.outer_diameter) = -152: must be > 0"),
    (3, 20.5, "values[3] (geometry.rubber_layers) = 20.5: must be an integer"),
    (6, -3.0, "values[6] (rubber.shape_factor) = -3: must be > 0"),
    (11, 21, "values[11] (section.springs) = 21: must be an even integer"),
    (13, 1.5, "values[13] (lead.alpha) = 1.5: must satisfy 0 <= alpha < 1"),
    (None, 17, "argument `values` has length 17, expected 18 (with lead core) or 12"),
])
def test_a_bad_flat_value_raises_a_parameter_error_naming_its_entry(index, value, needle):
    values = list(FLAT["thesis-lrb"])
    if index is None:
        values = values[:value]
    else:
        values[index] = value
    two_nodes()
    with pytest.raises(lro.ParameterError) as e:
        lro.lead_rubber_element(1, 1, 2, params=values)
    assert needle in str(e.value)
    assert ops.getEleTags() == []


def test_flat_params_names_each_entry_as_the_library_does():
    """lro.FLAT_PARAMS (the order Python users read) is the library's own: a NaN at entry
    i is reported as values[i] (FLAT_PARAMS[i])."""
    two_nodes()
    assert len(lro.FLAT_PARAMS) == 18
    for i, field in enumerate(lro.FLAT_PARAMS):
        values = list(FLAT["thesis-lrb"])
        values[i] = math.nan
        with pytest.raises(lro.ParameterError, match=r"values\[\d+\] \([a-z_.]+\)") as e:
            lro.lead_rubber_element(1, 1, 2, params=values)
        assert f"values[{i}] ({field})` is not finite" in str(e.value)


# ----------------------------------------------------------------------- Print --

def print_text() -> str:
    """printModel of the whole model through a file (a host DataFileStream; the host's
    parser does not take "-file" together with "-ele")."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "print.txt"
        ops.printModel("-file", str(path))
        return path.read_text()


def element_block(text: str, tag: int) -> list[str]:
    """The lines Print wrote for element `tag` (its "Element:" line and the indented ones)."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"Element: {tag} "))
    block = [lines[start]]
    for line in lines[start + 1:]:
        if not line.startswith("  "):
            break
        block.append(line)
    return block


def test_print_shows_the_tag_nodes_geometry_parameters_and_current_force():
    """Element 7 between nodes 3 and 4 (not 1 and 2, so tags cannot be confused), a mass,
    shear distance 0.25, after a 30 mm push: every key parameter of thesis-lrb by its
    schema name, the derived values, the flat values (equal to the bit) and the force."""
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(3, 0.0, 0.0)
    ops.node(4, 0.0, 117.0)
    ops.fix(3, 1, 1, 1)
    ops.fix(4, 0, 1, 1)
    lro.lead_rubber_element(7, 3, 4, preset="thesis-lrb", mass=0.002, shear_dist=0.25)
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(4, 1.0, 0.0, 0.0)
    analysis_static()
    push([2.0 * i for i in range(1, 16)], node=4)
    block = element_block(print_text(), 7)
    text = "\n".join(block)
    assert block[0] == ("Element: 7 type: LeadRubberMechanistic2d iNode: 3 jNode: 4 "
                        "mass: 0.002 doRayleigh: 0")
    for needle in (
        "shearDist: 0.25 rotStiffness: 955169 (the parameters' k_theta)",
        "geometry: outer_diameter 152 mm, inner_diameter 30 mm, rubber_layer_thickness 3 mm, "
        "rubber_layers 20, shim_thickness 3 mm",
        "rubber: shear_modulus 0.00108 kN/mm^2, shape_factor lead-filled, bulk_modulus "
        "incompressible, shear_softening 0.25, cavitation_stress 3 G0, "
        "tension_post_yield_ratio 0",
        "section: springs 20",
        "lead: stiffness 0.4 kN/mm, alpha 0.01, yield_displacement 12.5 mm, exponent 2, "
        "beta 0.1, gamma 0.9",
        "height 117 mm", "rubber_thickness 60 mm", "characteristic_strength 4.95 kN",
    ):
        assert needle in text, needle
    flat = next(line for line in block if line.startswith("  flat values:"))
    printed = [float(x) for x in flat.split(":")[1].split()]
    assert [x.hex() for x in printed] == [float(x).hex() for x in FLAT["thesis-lrb"]]
    force = next(line for line in block if line.startswith("  resisting force:"))
    printed = [float(x) for x in force.split(":")[1].split()]
    assert printed == pytest.approx(ops.eleForce(7), rel=1e-5, abs=1e-9)  # 6 digits
    assert abs(printed[0]) > 5.0  # the lead has yielded: a real force, not zeros


def test_print_of_a_bearing_without_lead_says_so_and_shows_its_springs():
    two_nodes()
    lro.lead_rubber_element(1, 1, 2, preset="thesis-elastomeric", rot_stiffness=1.0e5)
    block = element_block(print_text(), 1)
    assert "  shearDist: 0.5 rotStiffness: 100000" in block
    assert "  lead: none" in block
    assert any("shape_factor hole-free" in line for line in block)
    assert any("characteristic_strength 0 kN" in line for line in block)


def test_print_model_json_is_valid_json_whose_params_rebuild_the_bearing(tmp_path):
    """printModel('-JSON') asks each element for one JSON object (flag 25000); ours gives
    its tag, nodes, geometry, the parameters as a `params` mapping and the flat values,
    next to a built-in element, and the whole file parses."""
    two_nodes()
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb", mass=0.002, shear_dist=0.25)
    ops.uniaxialMaterial("Elastic", 1, 1.0)
    ops.element("twoNodeLink", 2, 1, 2, "-mat", 1, "-dir", 1)
    path = tmp_path / "model.json"
    ops.printModel("-JSON", "-file", str(path))
    model = json.loads(path.read_text())  # valid JSON, with our element in it
    elements = {e["name"]: e for e in model["StructuralAnalysisModel"]["geometry"]["elements"]}
    assert elements[2]["type"] == "TwoNodeLink"
    ours = elements[1]
    assert (ours["type"], ours["nodes"], ours["mass"], ours["doRayleigh"], ours["shearDist"]) \
        == ("LeadRubberMechanistic2d", [1, 2], 0.002, 0, 0.25)
    assert ours["params"]["lead"]["yield_displacement"] == 12.5
    assert ours["params"]["rubber"]["shape_factor"] == "lead-filled"
    assert [x.hex() for x in map(float, ours["flatValues"])] \
        == [float(x).hex() for x in FLAT["thesis-lrb"]]
    lro.lead_rubber_element(3, 1, 2, params=ours["params"])  # the schema mapping builds it
    text = print_text()
    assert element_block(text, 3)[2:] == element_block(text, 1)[2:]
