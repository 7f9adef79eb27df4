"""The arcs from Python are the arcs `synseek run --export csv` writes: the same columns, the same
rows (HybridArc convention), the same values, parsed from the CSV's text."""

import csv
import json
import math

import pyarrow as pa
import pytest

import synseek


def _read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


@pytest.mark.parametrize("scenario", ["circle", "circle-escape", "holonomic"])
def test_arc_equals_the_exported_csv_value_for_value(cli, tmp_path, scenario):
    cli("run", scenario, "--t-end", "6", "--seed", "4", "--export", "csv", "--no-record", "--out", "out", cwd=tmp_path)
    result = synseek.run(scenario, t_end=6, seed=4)
    for run in result.summary["runs"]:
        controller = run["controller"]
        arc = result.arcs[controller]
        header, rows = _read_csv(tmp_path / "out" / f"{scenario}.{controller}.arc.csv")
        assert arc.schema.names == header
        assert arc.num_rows == len(rows)
        columns = arc.to_pydict()
        for k, name in enumerate(header):
            got = columns[name]
            for i, row in enumerate(rows):
                if name == "j":
                    assert got[i] == int(row[k])
                    continue
                want = float(row[k])  # NaN is written `NaN`
                assert (math.isnan(want) and math.isnan(got[i])) or got[i] == want, f"{controller} {name} row {i}: {got[i]!r} != {row[k]}"
        # The sidecar on the schema is the exported one.
        with open(tmp_path / "out" / f"{scenario}.{controller}.arc.json") as f:
            assert result.sidecar(controller) == json.load(f)


def test_a_jump_at_t_0_has_one_pre_jump_and_one_post_jump_row():
    arc = synseek.run("circle-escape", t_end=2).arcs["hybrid"].to_pydict()
    at_zero = [(t, j) for t, j in zip(arc["t"], arc["j"]) if t == 0.0]
    assert at_zero == [(0.0, 0), (0.0, 1)]


def test_to_pandas_holds_every_arc_with_its_controller():
    result = synseek.run("circle", t_end=3)
    frame = result.to_pandas()
    assert list(frame.columns[:3]) == ["controller", "t", "j"]
    assert sorted(frame["controller"].unique()) == sorted(result.arcs)
    assert len(frame) == sum(a.num_rows for a in result.arcs.values())


def test_the_arc_crosses_as_an_arrow_stream():
    summary, arcs = synseek._synseek.run("circle", t_end=2)
    controller, stream = arcs[0]
    assert hasattr(stream, "__arrow_c_stream__")
    first = pa.table(stream)
    again = pa.RecordBatchReader.from_stream(stream).read_all()
    assert first.equals(again) and len(stream) == first.num_rows
