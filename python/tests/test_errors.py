"""Every bad input raises a typed exception naming the field, never a crash."""

import json

import numpy as np
import pytest

import lead_rubber as lr
from conftest import REPO


@pytest.fixture(scope="module")
def p():
    return lr.Params.preset("thesis-lrb")


def test_unknown_field_in_a_dict_toml_or_json_raises_param_error_naming_it(p):
    spec = json.loads(p.to_json())
    spec["geometry"]["colour"] = 1
    for make in (
        lambda: lr.load_params(spec),
        lambda: lr.Params.from_json(json.dumps(spec)),
        lambda: lr.Params.from_toml(p.to_toml().replace("[geometry]", "[geometry]\ncolour = 1")),
    ):
        with pytest.raises(lr.ParamError) as e:
            make()
        assert e.value.field == "colour"


def test_invalid_values_name_every_violated_field_and_limit(p):
    spec = json.loads(p.to_json())
    spec["geometry"]["inner_diameter"] = 400.0
    with pytest.raises(lr.ParamError) as e:
        lr.load_params(spec)
    assert e.value.field == "geometry.inner_diameter"
    assert "geometry.outer_diameter" in e.value.limit
    assert e.value.violations[0][0] == "geometry.inner_diameter"
    assert isinstance(e.value, ValueError)


def test_unknown_preset_and_unknown_units_raise_param_error():
    with pytest.raises(lr.ParamError) as e:
        lr.Params.preset("nope")
    assert e.value.field == "preset" and e.value.value == "nope"
    with pytest.raises(lr.ParamError) as e:
        lr.Params.preset("thesis-lrb").to_units("furlong-s")
    assert e.value.field == "units"


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(u=[0.0, 1.0], w=[0.0]), "w"),
        (dict(u=[0.0, 1.0], P=[1.0, 1.0], t=[0.0]), "t"),
        (dict(u=np.zeros((2, 2)), w=[0.0, 0.0]), "u"),
        (dict(u=[0.0, np.inf], P=[1.0, 1.0]), "u"),
        (dict(u=[0.0, 1.0], P=[1.0, np.nan]), "P"),
        (dict(u=[0.0, 1.0], w=[0.0, 0.0], t=[1.0, 0.5]), "t"),
        (dict(u=[0.0, 1.0], w=[0.0, 0.0], t=[-1.0, 0.5]), "t"),
        (dict(u=[], w=[]), "u"),
        (dict(u=[0.0], w=[0.0], P=[0.0]), "P"),
        (dict(u=[0.0]), "w"),
        (dict(u=["a"], w=[0.0]), "u"),
    ],
)
def test_run_refuses_bad_arrays_with_input_error_naming_the_field(p, kwargs, field):
    with pytest.raises(lr.InputError) as e:
        lr.run(p, **kwargs)
    assert e.value.field == field


def test_run_names_the_row_that_does_not_converge(p):
    with pytest.raises(lr.StepError) as e:
        lr.run(p, [0.0, 10.0, 10.0], P=[100.0, 100.0, -1.0e6], frame=False)
    assert e.value.row == 2


def test_element_and_kernel_refuse_wrong_lengths_names_and_records(p):
    el = lr.Element2d(p)
    for bad, field in [([1.0, 2.0, 3.0], "input"), ([np.nan, 0.0], "input"), ([[1.0, 2.0]], "input")]:
        with pytest.raises(lr.InputError) as e:
            el.trial(bad)
        assert e.value.field == field
    with pytest.raises(lr.InputError) as e:
        el.response("nope")
    assert e.value.field == "response"
    rec = lr.initial_record(p)
    with pytest.raises(lr.InputError) as e:
        lr.integrate(p, rec[:-1], [1.0, 0.0])
    assert e.value.field == "record"
    with pytest.raises(lr.InputError) as e:
        lr.integrate(p, rec, [1.0, 0.0, 0.0, 0.0])
    assert e.value.field == "input"
    with pytest.raises(lr.InputError) as e:
        lr.Element(p, 4)
    assert e.value.field == "dim"
    with pytest.raises(lr.InputError) as e:
        lr.record_offset(p, "nope")
    assert e.value.field == "name"


def test_a_failed_trial_keeps_the_committed_state_and_refuses_commit(p):
    el = lr.Element2d(p)
    el.trial([10.0, 0.5])
    el.commit()
    before = el.committed_record.copy()
    with pytest.raises(lr.StepError):
        el.trial([1.0e6, 0.5])
    assert np.array_equal(el.committed_record, before)
    with pytest.raises(lr.StepError):
        el.commit()
    el.revert()
    el.trial([12.0, 0.5])
    el.commit()


def test_params_from_file_string_and_dict_agree_and_to_units_converts():
    toml_path = REPO / "docs/examples/thesis-lrb.toml"
    a = lr.load_params(toml_path)
    b = lr.load_params(toml_path.read_text())
    c = lr.load_params(json.loads(a.to_json()))
    assert a == b == c
    si = a.to_units("N-m-s")
    assert si.units == "N-m-s"
    k = a.derived()["shear_stiffness"]  # kN/mm
    assert si.derived()["shear_stiffness"] == pytest.approx(k * 1.0e6, rel=1e-12)
    js = lr.load_params(REPO / "docs/examples/thesis-elastomeric.json")
    assert js.to_json() == lr.Params.from_json(js.to_json()).to_json()
