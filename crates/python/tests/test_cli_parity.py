"""graph_check, schema and sweep against the CLI."""

import json
import pathlib
import subprocess

import pytest

import synctrack


@pytest.mark.parametrize("name", ["paper.json", "no-spanning-tree.json"])
def test_graph_check_equals_cli_json(root, cli, name):
    path = root / "scenarios" / "graphs" / name
    out = subprocess.run([cli, "graph", "check", str(path), "--json"], capture_output=True,
                         text=True)
    assert out.returncode in (0, 1)
    assert synctrack.graph_check(path) == json.loads(out.stdout)
    assert synctrack.graph_check(json.loads(path.read_text())) == json.loads(out.stdout)


def test_schema_equals_cli(cli):
    out = subprocess.run([cli, "schema"], check=True, capture_output=True, text=True).stdout
    assert synctrack.schema() == json.loads(out)


def tiny_sweep(root: pathlib.Path) -> dict:
    base = json.loads((root / "scenarios" / "paper.json").read_text())
    base["horizon"] = 0.5
    return {
        "base": base,
        "axes": [{"path": "controller.k", "values": [2.0, 3.0]}],
        "replicates": {"count": 2},
    }


def records(folder: pathlib.Path) -> list:
    lines = (folder / "results.jsonl").read_text().splitlines()
    recs = [json.loads(line) for line in lines]
    for r in recs:
        r.pop("timing")
    return sorted(recs, key=lambda r: r["run"])


def test_sweep_equals_cli_sweep(root, cli, tmp_path):
    spec = tiny_sweep(root)
    file = tmp_path / "tiny.json"
    file.write_text(json.dumps(spec))
    subprocess.run([cli, "sweep", str(file), "--out", str(tmp_path / "cli"), "--jobs", "2",
                    "--quiet"], check=True)
    seen = []
    d = synctrack.sweep(file, tmp_path / "py", jobs=2,
                        progress=lambda done, todo, failed: seen.append((done, todo)))
    assert d["total"] == 4 and d["ran"] == 4 and d["failed"] == 0
    assert pathlib.Path(d["results"]) == tmp_path / "py" / "results.jsonl"
    assert records(tmp_path / "py") == records(tmp_path / "cli")
    assert len(records(tmp_path / "py")) == 4
    assert seen and seen[-1] == (4, 4)
    # the manifests agree too (same sweep, same fingerprint)
    m_cli = json.loads((tmp_path / "cli" / "sweep.json").read_text())
    m_py = json.loads((tmp_path / "py" / "sweep.json").read_text())
    assert m_py == m_cli
    # resuming a complete sweep runs nothing
    again = synctrack.sweep(file, tmp_path / "py", jobs=2, resume=True, progress=False)
    assert again["ran"] == 0 and again["already_done"] == 4


def test_sweep_from_dict(root, tmp_path):
    d = synctrack.sweep(tiny_sweep(root), tmp_path / "dict", jobs=1, progress=False)
    assert d["ran"] == 4


def test_bad_sweep_raises_sweep_error(root, tmp_path):
    spec = tiny_sweep(root)
    spec["axes"][0]["path"] = "controller.nope"
    with pytest.raises(synctrack.SweepError) as info:
        synctrack.sweep(spec, tmp_path / "bad", progress=False)
    assert isinstance(info.value, ValueError)
    assert "controller.nope" in str(info.value)
    assert not (tmp_path / "bad" / "results.jsonl").exists()
