"""What a new user tried in a notebook (the second hostile test's Python items): numpy values
anywhere a number goes, a nested ``set=`` that merges, clear refusals, a path holding ``=``, the
version, studies in threads that neither truncate each other nor ignore Ctrl-C, and
``multiprocessing`` with ``fork`` after a call."""

import multiprocessing
import os
import signal
import threading
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import synseek

ROOT = Path(__file__).resolve().parents[2]


def test_numpy_values_are_taken_wherever_a_number_goes():
    for a in np.linspace(0.0, 2.0, 3):
        r = synseek.run("circle", t_end=1, controllers=["hybrid"], set={"perturbation.amplitude": a, "epsilon": np.float32(0.25)})
        assert r.summary["runs"][0]["termination"] == "time reached"
    r = synseek.run("circle", t_end=1, controllers=["hybrid"], seed=np.int64(3), set={"system.p0": np.array([1.0, 0.0]), "solver.j_max": np.int64(1000)})
    assert r.summary["seed"] == 3
    study = synseek.monte_carlo("circle", np.int64(4), t_end=1, controllers=["hybrid"], progress=False)
    assert study.table.num_rows == 4
    eps = synseek.sweep_eps("circle", np.array([1.0, 0.5]), t_end=2, progress=False)
    assert eps.table.num_rows == 2


def test_a_nested_set_merges_into_the_scenarios_table():
    both = synseek.run("circle", t_end=1, controllers=["hybrid"], set={"perturbation": {"amplitude": 0}})
    dotted = synseek.run("circle", t_end=1, controllers=["hybrid"], set={"perturbation.amplitude": 0})
    assert both.arcs["hybrid"].equals(dotted.arcs["hybrid"]), "the radius is kept, as with the dotted key"


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda: synseek.sweep_eps("circle", 0.5), "factors: give a list of numbers"),
        (lambda: synseek.sweep_eps("circle", []), "--factors"),
        (lambda: synseek.sweep_eps("circle", [1.0, 1.0]), "twice"),
        (lambda: synseek.sweep_noise("circle", deltas=[0.25, 0.25], runs=1), "twice"),
        (lambda: synseek.run("circle", set={"a." * 5000 + "b": 1}), "dotted parts"),
    ],
)
def test_lists_and_keys_that_cannot_be_run_are_refused_with_the_field_named(call, words):
    with pytest.raises(synseek.ScenarioError) as caught:
        call()
    assert words in str(caught.value)


def test_a_config_path_holding_an_equals_sign_is_a_path(tmp_path):
    folder = tmp_path / "runs=1"
    folder.mkdir()
    path = folder / "circle.toml"
    path.write_text((ROOT / "assets" / "scenarios" / "circle.toml").read_text())
    r = synseek.run(config=str(path), t_end=1, controllers=["hybrid"])
    assert r.summary["scenario"] == "circle"


def test_the_version_is_the_librarys_and_the_readme_exists():
    cargo = tomllib.loads((ROOT / "Cargo.toml").read_text())
    assert synseek.__version__ == cargo["package"]["version"]
    assert (ROOT / "python" / "README.md").is_file()
    project = tomllib.loads((ROOT / "python" / "pyproject.toml").read_text())
    assert project["project"]["version"] == cargo["package"]["version"]
    assert project["project"]["readme"] == "README.md"


def test_a_call_stopped_in_one_thread_leaves_another_threads_study_whole():
    results = {}

    def whole():
        results["study"] = synseek.monte_carlo("circle", 64, t_end=2, controllers=["hybrid", "nonhybrid"], progress=False)

    def stopped():
        def refuse(done, total):
            if done > 2:
                raise RuntimeError("the user's callback gives up")

        try:
            synseek.monte_carlo("circle", 400, t_end=2, controllers=["hybrid"], progress=refuse)
        except RuntimeError as e:
            results["stopped"] = str(e)

    threads = [threading.Thread(target=whole), threading.Thread(target=stopped)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert "gives up" in results["stopped"]
    table = results["study"].table
    assert table.num_rows == 128, "every run of the other study is there"
    assert set(table.column("termination").to_pylist()) == {"time reached"}


def test_ctrl_c_stops_a_study_running_in_another_thread():
    outcome = {}

    def study():
        try:
            synseek.monte_carlo("circle", 100000, controllers=["hybrid"], progress=False)
            outcome["ended"] = "finished"
        except KeyboardInterrupt:
            outcome["ended"] = "interrupted"

    worker = threading.Thread(target=study)
    worker.start()
    time.sleep(1.0)
    try:
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.5)  # the main thread's KeyboardInterrupt arrives here
    except KeyboardInterrupt:
        pass
    worker.join(timeout=10)
    assert not worker.is_alive(), "the study in the other thread goes on after Ctrl-C"
    assert outcome["ended"] == "interrupted"


def _child_run(queue):
    r = synseek.run("circle", t_end=1, controllers=["hybrid"])
    queue.put(r.summary["runs"][0]["termination"])


def test_multiprocessing_with_fork_works_after_a_call():
    synseek.run("circle", t_end=1, controllers=["hybrid"])
    context = multiprocessing.get_context("fork")
    queue = context.Queue()
    child = context.Process(target=_child_run, args=(queue,))
    child.start()
    child.join(timeout=60)
    alive = child.is_alive()
    if alive:
        child.kill()
    assert not alive, "the forked child hangs in its first call"
    assert queue.get(timeout=5) == "time reached"


def test_a_grid_stopped_in_one_thread_leaves_another_threads_grid_whole():
    results = {}

    def whole():
        results["grid"] = synseek.sweep_grid("circle", {"kappa": [4, 8]}, seeds=range(1, 9), t_end=2, controllers=["hybrid", "nonhybrid"], progress=False)

    def stopped():
        def refuse(done, total):
            if done > 2:
                raise RuntimeError("the user's callback gives up")

        try:
            synseek.sweep_grid("circle", {"kappa": [2, 4, 8, 16]}, runs=200, t_end=2, controllers=["hybrid"], progress=refuse)
        except RuntimeError as e:
            results["stopped"] = str(e)

    threads = [threading.Thread(target=whole), threading.Thread(target=stopped)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert "gives up" in results["stopped"]
    table = results["grid"].table
    assert table.num_rows == 4 and table.column("runs").to_pylist() == [8] * 4
