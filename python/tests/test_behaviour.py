"""What a Python user expects of the front: errors as exceptions with the command line's words,
abnormal runs as terminations, Ctrl-C within a second, the GIL released, progress, recordings."""

import _thread
import re
import subprocess
import threading
import time
from pathlib import Path

import pytest

import synseek


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda: synseek.run("circle", set={"epsilon": -1}), "epsilon: must be > 0, got -1"),
        (lambda: synseek.run("no-such-scenario"), "no-such-scenario"),
        (lambda: synseek.run("circle", controllers=["hybrid", "magic"]), "unknown controller `magic`"),
        (lambda: synseek.run("circle", seed=-1), "seed: must be an integer in 0..=9223372036854775807"),
        (lambda: synseek.run("circle", set={"no_such_key": 1}), "no_such_key"),
        (lambda: synseek.run(config="name = 'x'\nexample = [broken"), "the scenario text: not a valid TOML document"),
        (lambda: synseek.run("circle", set={"system.weights": [1, 2]}), "unknown field `weights`"),
        (lambda: synseek.monte_carlo("circle", 0), "--runs"),
        (lambda: synseek.monte_carlo("circle", 10, threads=10**6), "--threads: must be in 1..="),
        (lambda: synseek.sweep_noise("circle", runs=2, kind="loud"), "kind: must be `uniform` or `adversarial`"),
        (lambda: synseek.run(), "name a scenario"),
    ],
)
def test_bad_input_raises_scenario_error_with_the_cli_message(call, words):
    with pytest.raises(synseek.ScenarioError) as caught:
        call()
    assert isinstance(caught.value, ValueError)
    assert words in str(caught.value)


def test_a_scenario_file_and_text_run_as_the_built_in_one(tmp_path):
    circle = Path(__file__).resolve().parents[2] / "assets" / "scenarios" / "circle.toml"
    text = circle.read_text().replace('name = "circle"', 'name = "mine"', 1)
    assert 'name = "mine"' in text
    path = tmp_path / "mine.toml"
    path.write_text(text)
    from_text = synseek.run(config=text, t_end=3)
    from_file = synseek.run(config=path, t_end=3)
    builtin = synseek.run("circle", t_end=3)
    assert from_text.summary["scenario"] == "mine"
    for controller, arc in builtin.arcs.items():
        assert from_text.arcs[controller].equals(from_file.arcs[controller])
        assert from_text.arcs[controller].drop_columns([]).to_pydict() == arc.to_pydict()


def test_an_abnormal_run_is_a_termination_not_an_exception():
    result = synseek.run("circle", t_end=1, set={"gamma": 1e9})
    terminations = {r["controller"]: r["termination"] for r in result.summary["runs"]}
    assert any(t != "time reached" for t in terminations.values()), terminations


def test_ctrl_c_stops_a_long_study_within_a_second():
    timer = threading.Timer(0.5, _thread.interrupt_main)
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        synseek.monte_carlo("circle", 100_000, controllers=["hybrid"], progress=False)
    stopped = time.monotonic() - start
    assert stopped < 0.5 + 1.0, f"stopped {stopped - 0.5:.2f} s after the interrupt"
    # The interrupt is over: the next call runs to its end.
    assert synseek.monte_carlo("circle", 4, t_end=2, progress=False).table.num_rows > 0


def test_the_gil_is_released_while_rust_runs():
    ticks = 0
    running = True

    def count():
        nonlocal ticks
        while running:
            ticks += 1

    thread = threading.Thread(target=count)
    thread.start()
    try:
        time.sleep(0.05)
        before = ticks
        synseek.monte_carlo("circle", 200, controllers=["hybrid", "nonhybrid"], progress=False)
        during = ticks - before
    finally:
        running = False
        thread.join()
    # A thread that holds the GIL for the whole call leaves the counter where it was (the
    # interpreter would switch only between Python bytecodes of this thread).
    assert during > 100_000, during


def test_progress_is_reported_to_a_callback():
    seen = []
    synseek.monte_carlo("circle", 30, t_end=3, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (30, 30)
    assert all(a[0] <= b[0] for a, b in zip(seen, seen[1:]))


def test_a_progress_callback_that_raises_stops_the_study():
    def refuse(done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        synseek.monte_carlo("circle", 50_000, controllers=["hybrid"], progress=refuse)
    assert synseek.run("circle", t_end=1).summary["runs"]


def test_a_recording_is_written_whole_and_opens_in_the_rerun_sdk(cli, tmp_path):
    result = synseek.run("circle", t_end=4, record=tmp_path / "rec" / "circle.rrd")
    assert result.record == tmp_path / "rec" / "circle.rrd"
    assert [p.name for p in (tmp_path / "rec").iterdir()] == ["circle.rrd"]
    cli("inspect", str(result.record), cwd=tmp_path)
    rerun = pytest.importorskip("rerun", reason="rerun-sdk==0.36.3 is installed by the CI script")
    from rerun.experimental import RrdReader

    assert rerun.__version__ == "0.36.3"
    reader = RrdReader(result.record)
    # The run's name and seed, then a digest of its whole scenario: another horizon is another
    # recording, not a second set of curves in this one.
    (rid,) = [r.recording_id for r in reader.recordings()]
    assert re.fullmatch(r"circle-seed-1-[0-9a-f]{16}", rid), rid
    other = synseek.run("circle", t_end=5, record=tmp_path / "rec" / "circle-5.rrd")
    (other_id,) = [r.recording_id for r in RrdReader(other.record).recordings()]
    assert other_id.startswith("circle-seed-1-") and other_id != rid
    assert len(reader.blueprints()) == 1
    summary = reader.store().summary()
    for controller in result.arcs:
        assert f"/{controller}/V " in summary


def test_scenarios_lists_the_built_in_ones(cli, tmp_path):
    names = [s.name for s in synseek.scenarios()]
    listed = [line.split()[0] for line in cli("list", cwd=tmp_path).stdout.splitlines()]
    assert names == listed
    circle = next(s for s in synseek.scenarios() if s.name == "circle")
    assert circle.example == "circle" and "hybrid" in circle.controllers
