"""synctrack.run against `synctrack run`: the same trace to the last bit, the same summary."""

import csv
import json
import pathlib
import subprocess

import numpy as np
import pytest

import synctrack
from conftest import short_paper


def cli_run(cli: str, scenario: dict, tmp: pathlib.Path) -> pathlib.Path:
    file = tmp / "scenario.json"
    file.write_text(json.dumps(scenario))
    out = tmp / "out"
    subprocess.run([cli, "run", str(file), "--out", str(out), "--quiet"], check=True)
    return out


def read_trace_csv(path: pathlib.Path) -> dict:
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    # float(text) is exact: trace.csv holds the shortest text that reads back to the f64
    return {name: [float(r[i]) for r in body] for i, name in enumerate(header)}


def without_performance(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k != "performance"}


@pytest.fixture(scope="module")
def paper_pair(root, cli, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("paper")
    scenario = short_paper(root, horizon=3.0)
    out = cli_run(cli, scenario, tmp)
    return synctrack.run(scenario), out


def test_trace_equals_cli_to_the_last_bit(paper_pair):
    result, out = paper_pair
    expected = read_trace_csv(out / "trace.csv")
    assert list(result.trace) == list(expected), "same columns in the same order"
    for name, values in expected.items():
        got = result.trace[name]
        assert got.dtype == np.float64 and got.ndim == 1
        want = np.array(values, dtype=np.float64)
        # bit patterns, so that NaN == NaN and -0.0 != 0.0
        assert np.array_equal(got.view(np.uint64), want.view(np.uint64)), name
    assert len(result.trace["t"]) == 301


def test_summary_equals_summary_json(paper_pair):
    result, out = paper_pair
    expected = json.loads((out / "summary.json").read_text())
    assert set(result.summary) == set(expected)
    assert without_performance(result.summary) == without_performance(expected)
    assert result.summary["status"] == "ok"
    assert result.error is None


def test_path_string_and_dict_agree(root, tmp_path):
    scenario = short_paper(root, horizon=0.5)
    file = tmp_path / "s.json"
    file.write_text(json.dumps(scenario))
    a = synctrack.run(file)
    b = synctrack.run(str(file))
    c = synctrack.run(json.dumps(scenario))
    d = synctrack.run(scenario)
    for other in (b, c, d):
        assert without_performance(other.summary) == without_performance(a.summary)
        for name in a.trace:
            assert np.array_equal(a.trace[name], other.trace[name])


def test_arrays_are_writable_numpy(root):
    r = synctrack.run(short_paper(root, horizon=0.1))
    y = r.trace["y_1"]
    y[0] += 1.0  # a user may edit their copy
    assert "RunResult(" in repr(r)


def test_to_pandas(root):
    pd = pytest.importorskip("pandas")
    r = synctrack.run(short_paper(root, horizon=0.1))
    df = r.to_pandas()
    assert list(df.columns) == list(r.trace)
    assert isinstance(df, pd.DataFrame) and len(df) == len(r.trace["t"])


def test_diverged_run_returns_its_trace(root):
    scenario = short_paper(root, horizon=0.5)
    # a tight envelope: some rotor speed crosses it early (as the CLI's divergence test)
    scenario["plant"]["params"]["envelope"] = {"rotor_speed_max": 95.6}
    r = synctrack.run(scenario)
    assert r.summary["status"] == "diverged"
    assert r.error is not None and "diverged" in r.error and "rotor" in r.error
    assert 0 < len(r.trace["t"]) < 51
    assert r.trace["t"][-1] < r.summary["error"]["t"]
