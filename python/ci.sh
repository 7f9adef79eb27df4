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
(cd tests && SYNSEEK_BIN="$bin" "$venv/bin/python" -m pytest -q)
"$venv/bin/python" examples/circle_comparison.py "$out/circle_comparison.png" --runs 100
"$venv/bin/python" bench/bench.py "$bin"
