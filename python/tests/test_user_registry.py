"""A user's system registered in Rust is reachable from Python: the two-link arm's extension
(`python/examples/arm_extension`, built with the same bindings) runs every call by name. CI
installs it (SYNSEEK_REQUIRE_ARM=1, so that a missing build fails rather than skips)."""

import os

import pytest

import synseek

if os.environ.get("SYNSEEK_REQUIRE_ARM"):
    import synseek_arm
else:
    synseek_arm = pytest.importorskip("synseek_arm", reason="pip install python/examples/arm_extension")


@pytest.fixture
def arm():
    synseek.use_extension(synseek_arm)
    yield
    synseek.use_extension(synseek._synseek)


def test_the_arm_is_listed_beside_the_paper_and_runs(arm, cli, tmp_path):
    names = [s.name for s in synseek.scenarios()]
    assert "arm" in names and "arm-escape" in names and "circle" in names
    result = synseek.run("arm", t_end=10)
    verdicts = {r["controller"]: r["success"] for r in result.summary["runs"]}
    assert verdicts["hybrid"], verdicts
    # The arm's arc has the torus's four coordinates and both joints' θ.
    assert {"x1", "x2", "x3", "x4", "theta_1", "theta_2"} <= set(result.arcs["hybrid"].schema.names)
    study = synseek.monte_carlo("arm", 8, t_end=5, controllers=["hybrid"], progress=False)
    assert study.table.num_rows == 8 and set(study.table.column("q0").to_pylist()) <= {1, 2, 3, 4}


def test_bad_input_on_the_arm_is_this_packages_scenario_error(arm):
    with pytest.raises(synseek.ScenarioError, match="unknown field `radius`"):
        synseek.run("arm", set={"system.radius": 1})


def test_back_to_the_paper_the_arm_is_unknown():
    synseek.use_extension(synseek._synseek)
    with pytest.raises(synseek.ScenarioError, match="arm"):
        synseek.run("arm")


def test_a_module_that_is_not_an_extension_is_refused():
    with pytest.raises(ImportError, match="not a synseek extension"):
        synseek.use_extension(os)
