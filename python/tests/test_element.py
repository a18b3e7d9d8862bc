"""The elements and the kernel agree with `lrb run` and with the C ABI (ctypes on
liblrb.so); the state machine keeps the committed state."""

import ctypes

import numpy as np
import pytest

import lead_rubber as lr
from conftest import REPO, lrb_run


@pytest.fixture(scope="module")
def history(lrb_bin, tmp_path_factory):
    u = 60.0 * np.sin(np.linspace(0.0, 4.0 * np.pi, 161))
    w = np.full_like(u, 1.0)
    return lrb_run(lrb_bin, tmp_path_factory.mktemp("h"), ["--preset", "thesis-lrb"], ["u", "w"], [u, w])


def test_element2d_trial_commit_reproduces_lrb_run_forces_exactly(history):
    hist, cli = history
    el = lr.Element2d("thesis-lrb")
    F, P, z = [], [], []
    for u, w in zip(hist["u"], hist["w"]):
        el.trial([u, w])
        el.commit()
        F.append(el.force[0])
        P.append(el.axial_force)
        z.append(el.response("z")[0])
    assert np.array_equal(F, cli["F"])
    assert np.array_equal(P, cli["P"])
    assert np.array_equal(z, cli["z"])


def test_kernel_chain_reproduces_lrb_run_forces_and_tangent_exactly(history):
    hist, cli = history
    p = lr.Params.preset("thesis-lrb")
    rec = lr.initial_record(p)
    for i, (u, w) in enumerate(zip(hist["u"], hist["w"])):
        out = lr.integrate(p, rec, [u, w])
        rec = out["record"]
        assert out["force"][0] == cli["F"][i]
        assert out["tangent"][0, 0] == cli["K_uu"][i]
        assert out["tangent"][1, 0] == cli["K_wu"][i]
    assert rec[lr.record_offset(p, "z")] == cli["z"][-1]


def test_kernel_agrees_with_the_c_abi_bit_for_bit(liblrb):
    lib = ctypes.CDLL(str(liblrb))
    handle = ctypes.c_void_p()
    assert lib.lrb_params_preset(b"thesis-lrb", ctypes.byref(handle)) == 0
    n = ctypes.c_size_t()
    assert lib.lrb_state_len(handle, ctypes.byref(n)) == 0
    p = lr.Params.preset("thesis-lrb")
    assert n.value == len(lr.record_names(p))
    s0 = (ctypes.c_double * n.value)()
    s1 = (ctypes.c_double * n.value)()
    assert lib.lrb_state_init(handle, s0, n) == 0
    assert np.array_equal(np.array(s0), lr.initial_record(p))

    class Report(ctypes.Structure):
        _fields_ = [("dt_scale", ctypes.c_double), ("residual", ctypes.c_double),
                    ("local_iterations", ctypes.c_uint32), ("substeps", ctypes.c_uint32),
                    ("flags", ctypes.c_uint32), ("limits", ctypes.c_uint32)]

    rec = lr.initial_record(p)
    for u, w in [(10.0, 0.5), (40.0, 0.8), (-25.0, 1.2), (80.0, 0.3)]:
        d = (ctypes.c_double * 2)(u, w)
        force = (ctypes.c_double * 3)()
        tangent = (ctypes.c_double * 6)()
        rep = Report(dt_scale=1.0)
        lib.lrb_integrate.restype = ctypes.c_int32
        st = lib.lrb_integrate(handle, s0, s1, n, d, ctypes.c_double(0.0), 4, force, tangent,
                               ctypes.byref(rep))
        assert st == 0
        out = lr.integrate(p, rec, [u, w])
        assert np.array_equal(out["record"], np.array(s1))
        assert list(out["force"]) == list(force)[:2]
        assert out["tangent"][0, 0] == tangent[0] and out["tangent"][1, 1] == tangent[4]
        assert out["iterations"] == rep.local_iterations
        ctypes.memmove(s0, s1, ctypes.sizeof(s0))
        rec = out["record"]
    lib.lrb_params_free(handle)


def test_revert_keeps_the_committed_record_and_revert_to_start_the_virgin_one():
    p = lr.Params.preset("thesis-lrb")
    el = lr.Element2d(p)
    el.trial([30.0, 0.8])
    el.commit()
    committed = el.committed_record.copy()
    el.trial([90.0, 0.8])
    assert not np.array_equal(el.trial_record, committed)
    el.revert()
    assert np.array_equal(el.trial_record, committed)
    el.revert_to_start()
    assert np.array_equal(el.committed_record, lr.initial_record(p))


def test_element3d_matches_the_3d_kernel_and_restarts_from_its_record():
    p = lr.Params.preset("thesis-lrb")
    el = lr.Element3d(p)
    rec = lr.initial_record(p, dim=3)
    assert len(el.input_names) == 3
    for x in ([20.0, 10.0, 0.6], [0.0, 40.0, 0.7], [-30.0, -5.0, 0.9]):
        el.trial(x)
        el.commit()
        out = lr.integrate(p, rec, x)
        rec = out["record"]
        assert np.array_equal(el.committed_record, rec)
        assert list(el.force[:3]) == list(out["force"])
    other = lr.Element3d(p)
    other.restart(el.committed_record)
    assert np.array_equal(other.committed_record, el.committed_record)


def test_axial_load_trial_carries_the_load_and_the_limit_states_are_names():
    el = lr.Element2d("thesis-lrb")
    w = el.trial_axial_load([50.0, 0.0], 178.0)
    assert w > 0.0 and abs(el.axial_force - 178.0) < 1e-6 * 178.0
    assert isinstance(el.limit_states, list)


def test_heated_element_reports_the_lead_temperature():
    heated = lr.load_params(REPO / "docs/examples/kalpakidis-2010-lrb.toml")
    assert heated.heating
    el = lr.Element2d(heated)
    t0 = el.lead_temperature
    el.set_time_increment(0.01)
    for u in np.linspace(0.0, 100.0, 21):
        el.trial([u, 2.0])
        el.commit()
    assert el.lead_temperature > t0
    assert lr.Element2d("thesis-lrb").lead_temperature is None


def test_check_tangent_worst_error_is_within_the_lrb_check_tangent_default():
    r = lr.check_tangent("thesis-lrb", samples=50, seed=3)
    assert r["checked"] > 0 and r["worst"] < 1e-6
    r3 = lr.check_tangent("thesis-lrb", samples=20, seed=3, spatial=True)
    assert r3["checked"] > 0 and r3["worst"] < 1e-6
