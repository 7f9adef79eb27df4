"""A system typed in expressions from Python (``synseek.system``), run and studied end to end, and
the same refusals as a scenario file's."""

import json
from pathlib import Path

import pytest

import synseek

ROOT = Path(__file__).resolve().parents[2]

# The rotor on S3 with four inputs of assets/scenarios/s3-rotor.toml, as a dict.
ROTOR = synseek.system(
    manifold="S3",
    p0=[-1.0, 0.0, 0.0, 0.0],
    target=[1.0, 0.0, 0.0, 0.0],
    b="tangent",
    W="1 - p1",
    V=["1 - (cos(a) * p1 + sin(a) * p2)", "1 - (cos(a) * p1 - sin(a) * p2)"],
    define={"a": "(1 - p1) / 2"},
    name="s3-rotor",
    description="S3 with four inputs, typed in the file: hybrid vs non-hybrid from p# = -p*",
    controllers=["hybrid", "nonhybrid", "averaged"],
    epsilon=0.1,
    delta=0.25,
    periods=[1.0, 2.0, 3.0, 4.0],
    t_end=25.0,
    tolerance=0.15,
    perturbation={"amplitude": 5.0, "radius": 0.3},
)


def test_a_system_as_a_dict_runs_as_its_file_does(cli, tmp_path):
    r = synseek.run(config=ROTOR)
    by = {s["controller"]: s for s in r.summary["runs"]}
    assert by["hybrid"]["success"] and not by["nonhybrid"]["success"]
    # The same numbers as the command line's run of the scenario file.
    cli("run", "--config", str(ROOT / "assets/scenarios/s3-rotor.toml"), "--out", str(tmp_path), cwd=tmp_path)
    file_summary = json.loads((tmp_path / "s3-rotor.summary.json").read_text())
    for s in file_summary["runs"]:
        assert s["final_distance"] == by[s["controller"]]["final_distance"], s["controller"]
        assert s["q_jumps"] == by[s["controller"]]["q_jumps"]


def test_a_monte_carlo_of_a_typed_system():
    study = synseek.monte_carlo(None, 6, config=ROTOR, controllers="hybrid,nonhybrid", t_end=8.0, progress=False)
    rows = study.table.to_pandas()
    assert len(rows) == 12
    assert set(rows["controller"]) == {"hybrid", "nonhybrid"}


@pytest.mark.parametrize(
    "change, field, words",
    [
        ({"W": "1 - p5"}, "system.W", "`p5` is not a coordinate"),
        ({"W": "1 - (p1"}, "system.W", "where `)` was expected"),
        ({"manifold": "S9"}, "system.manifold", "at most 9 ambient coordinates"),
        ({"V": ["1 - p1", "1 - p1"]}, "delta", "Δ* = 0"),
    ],
)
def test_bad_systems_raise_the_scenario_files_refusals(change, field, words):
    bad = json.loads(json.dumps(ROTOR))
    bad["system"].update(change)
    with pytest.raises(synseek.ScenarioError) as e:
        synseek.run(config=bad)
    assert field in str(e.value) and words in str(e.value)


def test_the_dict_is_the_files_toml():
    text = synseek.scenario_toml(ROTOR)
    assert '"example" = "custom"' in text and text.count("\n") == len(ROTOR)
