#!/usr/bin/env bash
# The Python front as a user gets it: a fresh virtual environment, `pip install ./python` (maturin
# builds the extension from source, into the shared cargo build directory), then the pytest suite
# (which compares with the command line's files, runs stubtest and mypy --strict), the example, and
# the speed comparison.
# Usage: python/ci.sh SYNSEEK_BINARY OUTPUT_FOLDER
set -euo pipefail
bin=$(realpath "$1")
out=$(realpath "$2")
cd "$(dirname "$0")"
venv="$out/venv"
python3 -m venv "$venv"
"$venv/bin/pip" install --quiet --upgrade pip
start=$(date +%s)
# The extension and the test tools; rerun-sdk of the crate's version reads the recordings back.
"$venv/bin/pip" install --quiet ".[test]" "rerun-sdk==0.36.3"
echo "pip install ./python[test] took $(( $(date +%s) - start )) s"
# A user's system from Python: the arm's own extension, built with the same bindings.
start=$(date +%s)
"$venv/bin/pip" install --quiet ./examples/arm_extension
echo "pip install ./python/examples/arm_extension took $(( $(date +%s) - start )) s"
(cd tests && SYNSEEK_BIN="$bin" SYNSEEK_REQUIRE_ARM=1 "$venv/bin/python" -m pytest -q)
"$venv/bin/python" examples/circle_comparison.py "$out/circle_comparison.png" --runs 100
"$venv/bin/python" examples/sharded_study.py --workers 2 --seeds 3 --runs 200
"$venv/bin/python" bench/bench.py "$bin"
