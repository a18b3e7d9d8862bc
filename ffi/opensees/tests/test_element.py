"""What OpenSees users rely on: responses and recorders, reset/remove/wipe, trial/commit/
revert, failed trials and step cutting, and clear errors for bad input."""

from __future__ import annotations

import openseespy.opensees as ops
import pytest

import lead_rubber_opensees as lro
from helpers import analysis_static, bearing_2d, cyclic_path, our_record_2d, push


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
    # Every response name has the documented length; values are consistent.
    lengths = {"globalForce": 6, "force": 6, "basicForce": 3, "basicDeformation": 3,
               "localForce": 6, "tangent": 36, "state": 23, "committedState": 23, "z": 1,
               "theta": 1, "P": 1, "F": 1, "leadForce": 1, "shearDeformation": 1,
               "geometricShortening": 1, "lateralStiffness": 1, "localSolve": 3}
    for name in lro.RESPONSES:
        assert len(ops.eleResponse(1, name)) == lengths[name], name
    assert ops.eleResponse(1, "globalForce") == ops.eleForce(1)
    assert ops.eleResponse(1, "P")[0] == pytest.approx(178.0, rel=1e-12)
    assert ops.eleResponse(1, "basicForce")[0] == -ops.eleResponse(1, "P")[0]
    # Node 2 moved by -40 mm along local y... global x = -local y: the basic shear is -40.
    assert ops.eleResponse(1, "basicDeformation")[1] == pytest.approx(-40.0, abs=1e-12)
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


def test_a_failed_state_determination_fails_the_step_and_step_cutting_recovers():
    """An uplift past the cavitation capacity cannot be followed (thesis-lrb has no
    post-cavitation stiffness, so the tension is capped at Ab 3 G0 = 56.5 kN): the usual
    OpenSees loop "analyze; on failure halve the step" pushes the top plate up as far as
    the bearing can follow. Each failure is a negative update() (our message is kept),
    the step fails, the domain and the element stay at the committed state, and the loop
    continues from there."""
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    ops.node(1, 0.0, 0.0)
    ops.node(2, 0.0, 117.0)
    ops.fix(1, 1, 1, 1)
    ops.fix(2, 1, 0, 1)
    lro.lead_rubber_element(1, 1, 2, preset="thesis-lrb")
    ops.timeSeries("Linear", 1)
    ops.pattern("Plain", 1, 1)
    ops.load(2, 0.0, 1.0, 0.0)
    analysis_static()
    ops.test("NormDispIncr", 1e-12, 20, 0)
    done, step, cuts = 0.0, 0.1, 0
    while step > 1e-3 and done < 1.0:
        ops.integrator("DisplacementControl", 2, 2, step)
        ops.analysis("Static")
        if ops.analyze(1) == 0:
            done += step
            continue
        cuts += 1
        assert "state determination failed" in lro.last_error(1)
        assert ops.nodeDisp(2, 2) == pytest.approx(done, abs=1e-12)  # reverted
        assert ops.eleResponse(1, "basicDeformation")[0] == pytest.approx(done, abs=1e-12)
        step /= 2.0
    assert cuts >= 3
    p = ops.eleResponse(1, "P")[0]
    print(f"uplift {done:.4f} mm after {cuts} cuts, P = {p:.2f} kN")
    assert 0.2 < done < 0.35  # stopped at the capacity, not at the first failure
    assert -56.6 < p < -50.0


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


def test_print_model_shows_the_element(capfd):
    bearing_2d("thesis-lrb", 100.0)
    ops.printModel("-ele", 1)
    out = capfd.readouterr()
    assert "LeadRubberMechanistic2d" in out.out + out.err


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


def test_a_toml_parameter_file_and_flat_values_work(tmp_path):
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
