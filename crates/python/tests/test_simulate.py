import json
import math
import pickle

import numpy as np
import pytest

import spacearm

from conftest import parse_number, read_csv

EXAMPLES = ["fuzzy-space.toml", "pid-ground.toml", "ground-to-orbit-adaptive.toml", "figure-eight.toml"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_simulate_equals_cli_csv(cli, root, tmp_path, name):
    out = tmp_path / "out"
    cli("simulate", "examples/" + name, "--out", out, "--no-plots")
    r = spacearm.simulate(str(root / "examples" / name))
    header, rows = read_csv((out / (r.name + ".csv")).read_text())
    assert r.columns == header
    expected = np.array([[parse_number(c) for c in row] for row in rows])
    assert np.array_equal(r.data, expected)  # bit for bit
    assert r.scenario_toml.strip() in (out / "scenario.toml").read_text()
    df = r.to_pandas()
    assert list(df.columns) == header and len(df) == len(rows)
    assert np.array_equal(r["t"], expected[:, 0])


def test_path_text_dict_and_resolved_scenario_agree(root):
    path = root / "examples" / "fuzzy-space.toml"
    a = spacearm.simulate(path)
    b = spacearm.simulate(path.read_text())
    c = spacearm.simulate(a.scenario)  # the resolved scenario as a dict runs the same
    for r in (b, c):
        assert np.array_equal(a.data, r.data)
        assert a.metrics == r.metrics
    assert a.metrics["rms_joint_error"][0] < 0.01
    d = dict(a.scenario)
    d["simulation"] = dict(d["simulation"], duration=2.0)
    assert spacearm.simulate(d).data.shape[0] == 201


def test_scenario_pickles_with_its_files(root, tmp_path):
    scenario = tmp_path / "s.toml"
    text = (root / "examples" / "figure-eight.toml").read_text()
    scenario.write_text(text)
    (tmp_path / "figure-eight.csv").write_text((root / "examples" / "figure-eight.csv").read_text())
    s = spacearm.load_scenario(scenario)
    blob = pickle.dumps(s)
    (tmp_path / "figure-eight.csv").unlink()  # the pickle carries the file's content
    again = pickle.loads(blob)
    assert np.array_equal(again.simulate()["data"], s.simulate()["data"])


BAD = [
    ('[plant]\nbase = "fixed"\n[controller]\nkind = "pid"\nkp = "high"\n', "key controller.kp"),
    ('[plant]\nbase = "fixed"\n[controller]\nkind = "pid"\n[simulation]\ndt = -0.01\n', "key simulation.dt"),
    ('[plant]\nbase = "orbit"\n[controller]\nkind = "pid"\n', "plant.base"),
    ('[plant]\nbase = "fixed"\n[controller]\nkind = "pid"\nbogus = 1\n', "bogus"),
]


@pytest.mark.parametrize("text,key", BAD)
def test_errors_carry_the_cli_message(cli, text, key, tmp_path):
    bad = tmp_path / "bad-scenario.toml"
    bad.write_text(text)
    msg = cli("simulate", bad, "--no-plots", "--out", tmp_path / "bad-out", check=False).stderr
    with pytest.raises(spacearm.SpacearmError) as e:
        spacearm.simulate(str(bad))
    assert isinstance(e.value, ValueError)
    assert key in str(e.value)
    assert msg.strip() == "error: " + str(e.value)


def test_other_bad_inputs():
    with pytest.raises(spacearm.SpacearmError, match="cannot read"):
        spacearm.simulate("no/such/file.toml")
    with pytest.raises(spacearm.SpacearmError, match="scenario: expected"):
        spacearm.simulate(42)
    with pytest.raises(spacearm.SpacearmError, match="cannot be a scenario value"):
        spacearm.simulate({"plant": {"base": "fixed"}, "controller": {"kind": "pid", "kp": object()}})
    with pytest.raises(spacearm.SpacearmError, match="key controller.kp"):
        spacearm.simulate({"plant": {"base": "fixed"}, "controller": {"kind": "pid", "kp": "high"}})


def test_reproduce_returns_claims_and_cases(tmp_path):
    rep = spacearm.reproduce(out=tmp_path / "rep", plots=False)
    verdicts = {c["id"]: c["holds"] for c in rep["claims"]}
    assert verdicts["C1"] and not verdicts["C3"]
    assert len(rep["cases"]) >= 6
    name, case = next(iter(rep["cases"].items()))
    assert case["data"].shape[1] == len(case["columns"])
    written, _ = read_csv((tmp_path / "rep" / name / (name + ".csv")).read_text())
    assert written == case["columns"]
    assert math.isfinite(case["metrics"]["rms_task_error"])
    # The returned claims are those of summary.json.
    summary = json.loads((tmp_path / "rep" / "summary.json").read_text())
    assert [c["id"] for c in summary["claims"]] == [c["id"] for c in rep["claims"]]


def test_reproduce_never_replaces_what_it_did_not_write(tmp_path):
    mine = tmp_path / "notes"
    mine.mkdir()
    (mine / "thesis.txt").write_text("keep me")
    with pytest.raises(spacearm.SpacearmError, match="not written by spacearm"):
        spacearm.reproduce(out=mine, plots=False)
    assert [p.name for p in mine.iterdir()] == ["thesis.txt"]
    # Inside another command's results.
    cli = tmp_path / "cli-out"
    cli.mkdir()
    (cli / ".spacearm-output").write_text("spacearm simulate\n")
    with pytest.raises(spacearm.SpacearmError, match="spacearm simulate"):
        spacearm.reproduce(out=cli / "inner", plots=False)
    assert not (cli / "inner").exists()
    # Its own folder is replaced whole, with nothing left beside it.
    out = tmp_path / "rep"
    spacearm.reproduce(out=out, plots=False)
    (out / "stale.txt").write_text("from before")
    spacearm.reproduce(out=out, plots=False)
    assert not (out / "stale.txt").exists()
    assert (out / "summary.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cli-out", "notes", "rep"]
    # A folder the Python package wrote before it shared the CLI's writers is its own.
    old = tmp_path / "old"
    old.mkdir()
    (old / ".spacearm-output").write_text("spacearm python-reproduce\n")
    (old / "claims.json").write_text("[]")
    spacearm.reproduce(out=old, plots=False)
    assert not (old / "claims.json").exists()
