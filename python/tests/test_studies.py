"""The studies' tables from Python are the command line's CSV files: the same rows in the same
order, every value written as the CSV writes it."""

import csv
import math

import synseek


def _rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _fixed(value, digits):
    return "" if value is None else f"{value:.{digits}f}"


def test_monte_carlo_table_equals_the_cli_csv(cli, tmp_path):
    cli("sweep", "monte-carlo", "circle", "--runs", "24", "--t-end", "8", "--seed", "5", "--controllers", "hybrid,nonhybrid", "--no-record", "--out", "mc", cwd=tmp_path)
    want = _rows(tmp_path / "mc" / "circle.monte-carlo.csv")
    study = synseek.monte_carlo("circle", 24, t_end=8, seed=5, controllers=["hybrid", "nonhybrid"])
    got = study.table.to_pylist()
    assert len(got) == len(want) == 48
    assert study.table.schema.names == list(want[0].keys())
    for g, w in zip(got, want):
        assert str(g["index"]) == w["index"] and str(g["seed"]) == w["seed"] and str(g["q0"]) == w["q0"]
        assert " ".join(f"{x:.9f}" for x in g["p0"]) == w["p0"]
        assert g["controller"] == w["controller"] and str(g["success"]).lower() == w["success"]
        assert _fixed(g["final_distance"], 6) == w["final_distance"]
        assert _fixed(g["time_to_target"], 4) == w["time_to_target"]
        assert _fixed(g["min_clearance"], 6) == w["min_clearance"]
        assert g["termination"] == w["termination"]
        assert str(g["steps"]) == w["steps"] and str(g["q_jumps"]) == w["q_jumps"]
    # The summary is the JSON's head: the per-controller statistics.
    rates = {c["controller"]: c["success_rate"] for c in study.summary["controllers"]}
    for c, rate in rates.items():
        mine = [g for g in got if g["controller"] == c]
        assert rate == sum(g["success"] for g in mine) / len(mine)


def test_noise_sweep_cells_equal_the_cli_csv(cli, tmp_path):
    args = ["--levels", "0,0.05", "--deltas", "0.25,0.05", "--runs", "3", "--t-end", "6"]
    cli("sweep", "noise", "circle", *args, "--no-record", "--out", "noise", cwd=tmp_path)
    want = _rows(tmp_path / "noise" / "circle.noise-sweep.csv")
    seen = []
    study = synseek.sweep_noise("circle", levels=[0, 0.05], deltas=[0.25, 0.05], runs=3, t_end=6, progress=lambda done, total: seen.append((done, total)))
    assert seen[-1] == (12, 12), seen
    got = study.table.to_pylist()
    assert study.table.schema.names == list(want[0].keys())
    assert len(got) == len(want) == 4
    for g, w in zip(got, want):
        for name in ("delta", "level", "jumps_median", "jumps_p90"):
            assert g[name] == float(w[name])
        for name in ("runs", "successes"):
            assert str(g[name]) == w[name]
        for name in ("success_rate", "wilson_low", "wilson_high", "jumps_per_second_median", "jumps_per_second_p90"):
            assert _fixed(g[name], 4) == w[name]
        assert g["abnormal"] == w["abnormal"]
    assert study.runs.num_rows == 4 * 3


def test_eps_sweep_rows_equal_the_cli_json(cli, tmp_path):
    import json

    cli("sweep", "eps", "circle", "--factors", "1,0.5", "--t-end", "5", "--no-record", "--out", "eps", cwd=tmp_path)
    with open(tmp_path / "eps" / "circle.eps-sweep.json") as f:
        want = json.load(f)
    study = synseek.sweep_eps("circle", [1, 0.5], t_end=5)
    for g, w in zip(study.table.to_pylist(), want["rows"]):
        for name in ("factor", "epsilon", "error", "interval", "hybrid_steps"):
            assert g[name] == w[name], name
    assert study.summary["slope"] == want["slope"]


def test_grid_rows_equal_the_cli_json_and_its_shards_put_together_are_the_whole(cli, tmp_path):
    import json
    from concurrent.futures import ThreadPoolExecutor

    vary = ["--vary", "perturbation.amplitude=2,5", "--vary", "perturbation.radius=0.2:0.4:0.2"]
    cli("sweep", "grid", "circle", *vary, "--seeds", "1..3", "--t-end", "8", "--controllers", "nonhybrid,hybrid", "--out", "grid", cwd=tmp_path)
    with open(tmp_path / "grid" / "circle.grid.json") as f:
        want = json.load(f)
    axes = {"perturbation.amplitude": [2, 5], "perturbation.radius": "0.2:0.4:0.2"}
    study = synseek.sweep_grid("circle", axes, seeds=range(1, 4), t_end=8, controllers=["nonhybrid", "hybrid"])
    assert study.summary["rows"] == want["rows"]
    got = study.table.to_pylist()
    assert len(got) == 8
    assert [(g["perturbation.amplitude"], g["perturbation.radius"], g["controller"]) for g in got[:2]] == [(2.0, 0.2, "nonhybrid"), (2.0, 0.2, "hybrid")]
    for g, w in zip(got, want["rows"]):
        assert g["success_rate"] == w["success_rate"] and g["wilson_low"] == w["wilson_95"][0]
    # Shards on a pool of workers: their rows, put together in cell order, are the whole grid's.
    with ThreadPoolExecutor(max_workers=3) as pool:
        parts = list(pool.map(lambda k: synseek.sweep_grid("circle", axes, seeds=range(1, 4), t_end=8, controllers=["nonhybrid", "hybrid"], shard=(k, 3)), [1, 2, 3]))
    rows = sorted((r for p in parts for r in p.summary["rows"]), key=lambda r: r["cell"])
    assert rows == want["rows"]
    assert all(p.summary["study"] == want["study"] for p in parts)
    # merge gives the whole grid: the summary and the table, as the single call's.
    merged = synseek.merge(parts)
    assert merged.summary == study.summary and merged.table.equals(study.table)


def test_monte_carlo_shards_merge_to_the_whole_study_byte_for_byte(cli, tmp_path):
    import json
    import pytest

    kwargs = dict(t_end=6, seed=3, controllers=["hybrid", "nonhybrid"], start="ball:bad:0.3")
    whole = synseek.monte_carlo("circle", 30, **kwargs)
    parts = [synseek.monte_carlo("circle", 30, shard=(k, 4), **kwargs) for k in (3, 1, 4, 2)]
    assert sum(p.table.num_rows for p in parts) == whole.table.num_rows == 60
    merged = synseek.merge(parts)
    assert merged.summary == whole.summary
    assert merged.table.equals(whole.table)
    # The command line's merge of the same shards writes the same study.
    for k in (1, 2, 3, 4):
        cli("sweep", "monte-carlo", "circle", "--runs", "30", "--t-end", "6", "--seed", "3", "--controllers", "hybrid,nonhybrid", "--start", "ball:bad:0.3",
            "--shard", f"{k}/4", "--no-record", "--out", "mc", cwd=tmp_path)
    cli("sweep", "merge", *[f"mc/circle.monte-carlo.shard-{k}-of-4.json" for k in (1, 2, 3, 4)], "--out", "merged", cwd=tmp_path)
    with open(tmp_path / "merged" / "circle.monte-carlo.json") as f:
        assert json.loads(merged._whole) == json.load(f)
    # A part missing, twice, or of another study is refused.
    for bad, words in [(parts[:3], "missing|complete"), (parts + parts[:1], "twice|again|duplicate"), (parts[:3] + [synseek.monte_carlo("circle", 30, shard=(2, 4), **{**kwargs, "t_end": 7})], "t_end")]:
        with pytest.raises(synseek.ScenarioError, match=words):
            synseek.merge(bad)
    with pytest.raises(synseek.ScenarioError, match="not a shard"):
        synseek.merge([whole])


def test_a_ball_of_starts_and_bad_axes_from_python():
    study = synseek.monte_carlo("circle", 20, t_end=4, controllers=["nonhybrid"], set={"start": {"kind": "ball", "center": "bad", "radius": 0.2}})
    assert study.table.num_rows == 20
    grid = synseek.sweep_grid("circle", {"kappa": [4, 8]}, runs=8, start="ball:bad:0.2", t_end=4, controllers=["nonhybrid"])
    assert grid.table.num_rows == 2
    import pytest

    for vary, words in [({"kappa": "1:4:0"}, "--vary kappa"), ({"perturbation.amplitud": [1]}, "perturbation.amplitud")]:
        with pytest.raises(synseek.ScenarioError, match=words):
            synseek.sweep_grid("circle", vary, seeds=[1])
