"""Errors: ScenarioError and GraphError are ValueErrors naming the JSON path and the reason;
no Rust panic reaches Python."""

import json

import pytest

import synctrack
from conftest import short_paper


def test_bad_controller_k_names_its_path(root):
    scenario = short_paper(root)
    scenario["controller"]["k"] = "three"
    with pytest.raises(synctrack.ScenarioError) as info:
        synctrack.run(scenario)
    e = info.value
    assert isinstance(e, ValueError)
    assert e.path == "controller.k"
    assert "controller.k" in str(e)
    assert e.reason and e.reason in str(e)


def test_invalid_value_names_its_path(root):
    scenario = short_paper(root)
    scenario["controller"]["k"] = -1.0
    with pytest.raises(ValueError, match=r"controller\.k"):
        synctrack.run(scenario)


def test_unknown_field_and_bad_json():
    with pytest.raises(synctrack.ScenarioError, match="sampel_period"):
        synctrack.run('{"name": "x", "horizon": 1, "sampel_period": 0.001}')
    with pytest.raises(synctrack.ScenarioError):
        synctrack.run("{not json")


def test_missing_file(tmp_path):
    with pytest.raises(synctrack.ScenarioError, match="cannot read"):
        synctrack.run(tmp_path / "nope.json")


def test_bad_graph_raises_graph_error():
    bad = {"followers": 2, "edges": [{"from": 0, "to": 7}]}
    with pytest.raises(synctrack.GraphError) as info:
        synctrack.graph_check(bad)
    assert isinstance(info.value, ValueError)
    assert info.value.path == "edges[0].to"
    assert "edges[0].to" in str(info.value)
    with pytest.raises(synctrack.GraphError):
        synctrack.graph_check("{}")


def test_not_json_serialisable():
    with pytest.raises(TypeError):
        synctrack.run({"horizon": float("nan")})
    with pytest.raises(TypeError):
        synctrack.run(42)


def test_a_panic_becomes_runtime_error():
    with pytest.raises(RuntimeError, match="deliberate test panic") as info:
        synctrack._native._panic_for_test()
    # pyo3's PanicException derives from BaseException, not RuntimeError
    assert type(info.value) is RuntimeError


def test_scenario_error_is_not_raised_for_valid(root):
    synctrack.run(json.dumps(short_paper(root, horizon=0.01)))
