"""What the Python front costs against the library and the command line, measured in one process
and one run (ratios are only meaningful within a run):

1. `synseek.run("circle")` against the library's own run of the same scenario (everything the
   Python call does but the Python boundary: `_synseek.library_run_seconds`), median of 20, the two
   interleaved;
2. `synseek.monte_carlo("circle", 1000, controllers=["hybrid", "nonhybrid"])` against
   `synseek sweep monte-carlo circle --runs 1000 --controllers hybrid,nonhybrid --no-record`,
   fastest of 5, interleaved (as `synseek bench` takes the fastest: the machine's own noise here
   is ±15% from call to call, more than the 5% asked for, and only slows calls down);
3. the Arrow hand-over of a 100,000-row arc (`pyarrow.table` of the extension's stream), median of 20.

    python bench/bench.py SYNSEEK_BINARY [--readme README.md]

With `--readme`, the table replaces the README's block between the python-bench markers.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pyarrow as pa  # type: ignore[import-untyped]

import synseek
from synseek import _synseek

BEGIN = "<!-- python-bench:begin (output of python/bench/bench.py) -->"
END = "<!-- python-bench:end -->"
GOALS = {"run": 1.1, "monte_carlo": 1.05, "handover_ms": 1.0}


def timed(call: object) -> float:
    start = time.perf_counter()
    call()  # type: ignore[operator]
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("binary", type=Path)
    parser.add_argument("--readme", type=Path)
    args = parser.parse_args()

    synseek.run("circle")  # the first call checks the built-in scenarios once
    rust, python = [], []
    for _ in range(20):
        rust += _synseek.library_run_seconds("circle", 1)
        python.append(timed(lambda: synseek.run("circle")))
    run_ratio = statistics.median(python) / statistics.median(rust)

    mc_args = ["sweep", "monte-carlo", "circle", "--runs", "1000", "--controllers", "hybrid,nonhybrid", "--no-record"]
    cli, py = [], []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(5):
            cli.append(timed(lambda: subprocess.run([str(args.binary), *mc_args, "--out", out], check=True, capture_output=True)))
            py.append(timed(lambda: synseek.monte_carlo("circle", 1000, controllers=["hybrid", "nonhybrid"], progress=False)))
    mc_ratio = min(py) / min(cli)

    _, arcs = _synseek.run("circle", controllers=["hybrid"], t_end=25.0, set=["solver.samples_per_second=4000"])
    stream = arcs[0][1]
    rows = len(stream)
    handover = statistics.median(timed(lambda: pa.table(stream)) for _ in range(20)) * 1e3

    table = "\n".join(
        [
            "| measured (one run, this machine) | Python | reference | ratio | goal |",
            "|---|---|---|---|---|",
            f"| `run(\"circle\")`, median of 20 (fastest) | {statistics.median(python) * 1e3:.1f} ms ({min(python) * 1e3:.1f}) | library {statistics.median(rust) * 1e3:.1f} ms ({min(rust) * 1e3:.1f}) | {run_ratio:.3f} ({min(python) / min(rust):.3f}) | ≤ {GOALS['run']} (medians) |",
            f"| `monte_carlo(\"circle\", 1000, hybrid + nonhybrid)`, fastest of 5 (median) | {min(py):.2f} s ({statistics.median(py):.2f}) | CLI {min(cli):.2f} s ({statistics.median(cli):.2f}) | {mc_ratio:.3f} ({statistics.median(py) / statistics.median(cli):.3f}) | ≤ {GOALS['monte_carlo']} (fastest) |",
            f"| Arrow hand-over of a {rows:,}-row arc, median of 20 | {handover:.3f} ms | | | < {GOALS['handover_ms']} ms |",
        ]
    )
    print(table)
    if args.readme is not None:
        text = args.readme.read_text()
        if BEGIN not in text or END not in text:
            print(f"{args.readme}: no python-bench block ({BEGIN} ... {END})", file=sys.stderr)
            return 2
        head, rest = text.split(BEGIN, 1)
        _, tail = rest.split(END, 1)
        args.readme.write_text(f"{head}{BEGIN}\n{table}\n{END}{tail}")
    missed = [name for name, got in (("run", run_ratio), ("monte_carlo", mc_ratio), ("handover_ms", handover)) if got > GOALS[name]]
    if missed:
        print(f"goals missed: {', '.join(missed)}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
