#!/usr/bin/env bash
# Fuzzes the HTTP API of `synseek serve --web` with schemathesis, from the OpenAPI description the
# server itself serves (/api/openapi.json, assets/server/openapi.json). Starts the server on free
# loopback ports with a fresh temporary --out (one job, a short queue, so that the valid runs the
# fuzzer submits stay few), runs schemathesis bounded in examples per operation and in time, and
# checks two things of every answer: no 5xx (not_a_server_error) and that the answer conforms to the
# schema of its documented status code (response_schema_conformance). Loopback only: nothing leaves
# this machine. Installs schemathesis (pinned below) into a virtual environment under ~/.cache on
# first use.
#
# Usage: tests/server/fuzz.sh SYNSEEK_BINARY [MAX_EXAMPLES (50)] [MAX_SECONDS (180)]
# Environment: SYNSEEK_FUZZ_SCHEMA=FILE fuzzes against that description instead of the served one
# (e.g. assets/server/openapi.json before the binary is rebuilt with it); SYNSEEK_FUZZ_CHECKS=LIST
# replaces the two checks (e.g. `all`, to explore).
set -euo pipefail
bin="${1:?usage: fuzz.sh SYNSEEK_BINARY [MAX_EXAMPLES] [MAX_SECONDS]}"
examples="${2:-50}"
seconds="${3:-180}"
version=4.32.5
venv="${SYNSEEK_FUZZ_VENV:-$HOME/.cache/synseek-fuzz-venv}"

if ! "$venv/bin/st" --version 2>/dev/null | grep -q "$version"; then
  echo "== installing schemathesis $version into $venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q "schemathesis==$version"
fi

port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
grpc=$(port); web=$(port)
while [[ "$web" == "$grpc" ]]; do web=$(port); done
work=$(mktemp -d)
log="$work/server.log"
"$bin" serve --web --port "$grpc" --web-port "$web" --out "$work/out" --jobs 1 --queue 4 --max-study-steps 100000000 >"$log" 2>&1 &
server=$!
cleanup() { kill -TERM $server 2>/dev/null || true; wait $server 2>/dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
for _ in $(seq 1 300); do
  grep -q "^control page: open " "$log" && break
  kill -0 $server 2>/dev/null || { cat "$log"; echo "FAIL: serve stopped before printing its control page"; exit 1; }
  sleep 0.1
done
grep -q "^control page: open " "$log" || { cat "$log"; echo "FAIL: serve printed no control page line in 30 s"; exit 1; }
base="http://127.0.0.1:$web"
schema="$base/api/openapi.json"
curl -fsS "$schema" -o "$work/openapi.json" || { echo "FAIL: GET $schema"; exit 1; }
if [[ -n "${SYNSEEK_FUZZ_SCHEMA:-}" ]]; then schema="$(cd "$(dirname "$SYNSEEK_FUZZ_SCHEMA")" && pwd)/$(basename "$SYNSEEK_FUZZ_SCHEMA")"; fi
checks="${SYNSEEK_FUZZ_CHECKS:-not_a_server_error,response_schema_conformance}"
echo "== schemathesis $version against $schema, checks $checks ($examples examples per operation, at most $seconds s)"

status=0
(cd "$work" && timeout $((seconds + 300)) "$venv/bin/st" run "$schema" --url "$base" \
   --checks "$checks" \
   --max-examples "$examples" --max-time "$seconds" --request-timeout 10 \
   --workers 1 --seed 1 --generation-database none --no-color \
   --report junit --report-junit-path "$work/junit.xml") 2>&1 | tee "$work/st.txt" || status=$?

# The counts, from schemathesis's summary and its JUnit report.
python3 - "$work/junit.xml" "$work/st.txt" <<'PY' || true
import re, sys, xml.etree.ElementTree as ET
text = re.sub(r"\x1b\[[0-9;]*m", "", open(sys.argv[2]).read())
m = re.search(r"Test cases:\s*\n\s*(.+)", text)
print("test cases: " + (m.group(1).strip() if m else "(no summary)"))
try:
    root = ET.parse(sys.argv[1]).getroot()
    suites = [root] if root.tag == "testsuite" else list(root)
    count = lambda k: sum(int(s.get(k, 0)) for s in suites)
    print(f"operations: {count('tests')}, failed {count('failures')}, errors {count('errors')}")
except Exception as e:
    print(f"JUnit report unreadable: {e}")
PY
if ! kill -0 $server 2>/dev/null; then
  cat "$log"; echo "FAIL: the server died during fuzzing"; exit 1
fi
kill -TERM $server
code=0
wait $server || code=$?
trap 'rm -rf "$work"' EXIT
echo "== server exited with $code after SIGTERM"
if [[ $status -ne 0 ]]; then
  echo "fuzz: 0 passed, 1 failed (schemathesis exit $status)"
  exit 1
fi
echo "fuzz: 1 passed, 0 failed"
