"""`lead_rubber.run` reproduces `lrb run` bit for bit (same loop, same columns)."""

import numpy as np
import pytest

import lead_rubber as lr
from conftest import REPO, lrb_run, read_csv, thesis_cyclic_u


def assert_columns_identical(py, cli):
    assert list(py.keys()) == list(cli.keys()) == list(lr.COLUMNS)
    for name in cli:
        a = np.asarray(py[name], dtype=np.float64)
        b = cli[name]
        same = (a == b) | (np.isnan(a) & np.isnan(b))
        assert same.all(), f"column {name}: first difference at row {np.argmin(same)}"


def test_run_reproduces_lrb_run_bit_for_bit_on_the_thesis_cyclic_protocol(lrb_bin, tmp_path):
    u = thesis_cyclic_u()
    P = np.full_like(u, 178.0)
    hist, cli = lrb_run(lrb_bin, tmp_path, ["--preset", "thesis-lrb"], ["u", "P"], [u, P])
    py = lr.run("thesis-lrb", hist["u"], P=hist["P"], frame=False)
    assert len(py["u"]) == 2601
    assert_columns_identical(py, cli)


def test_run_reproduces_lrb_run_bit_for_bit_on_the_kalpakidis_heated_test(lrb_bin, tmp_path):
    params = REPO / "docs/examples/kalpakidis-2010-lrb.toml"
    history = REPO / "docs/data/kalpakidis-2010/history.csv"
    out = tmp_path / "out.csv"
    import subprocess

    subprocess.run(
        [str(lrb_bin), "--quiet", "run", "--params", str(params), "--history", str(history),
         "--out", str(out)],
        check=True,
    )
    h = read_csv(history)
    py = lr.run(params, h["u"], P=h["P"], t=h["t"], frame=False)
    assert_columns_identical(py, read_csv(out))
    # The lead heats: T_L rises well above its initial temperature.
    assert py["T_L"][-1] > py["T_L"][0] + 100.0


def test_run_with_prescribed_shortening_matches_lrb_run(lrb_bin, tmp_path):
    u = np.linspace(0.0, 120.0, 241)
    w = 0.5 + 0.002 * u
    hist, cli = lrb_run(lrb_bin, tmp_path, ["--preset", "thesis-elastomeric"], ["u", "w"], [u, w])
    assert_columns_identical(lr.run("thesis-elastomeric", hist["u"], w=hist["w"], frame=False), cli)


def test_run_returns_a_dataframe_with_the_same_columns_when_pandas_is_installed():
    pd = pytest.importorskip("pandas")
    df = lr.run("thesis-lrb", [0.0, 5.0, 10.0], P=[178.0] * 3)
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(lr.COLUMNS)
    assert df["iterations"].dtype == np.int64
