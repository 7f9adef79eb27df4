#!/usr/bin/env bash
# The web viewer in a real browser: starts `synseek serve circle --web` on free loopback ports,
# opens the printed URL in headless Chromium (Debian's package, WebGL on the CPU through
# SwiftShader, driven by Playwright for Python), waits 20 s of real time, and checks that the
# canvas is not blank and that the viewer shows the circle's recording and names its series
# (tests/web/viewer_check.py). Installs what it needs on first use: Debian's chromium and
# tesseract-ocr, and Playwright in a virtual environment under ~/.cache (Playwright drives
# /usr/bin/chromium; no browser is downloaded).
#
# Usage: tests/web/browser.sh [SYNSEEK_BINARY] [SCREENSHOT.png]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
bin="${1:-$here/../../target/release/synseek}"
shot="${2:-$(mktemp -d)/web-viewer.png}"
venv="${SYNSEEK_BROWSER_VENV:-$HOME/.cache/synseek-browser-venv}"

if ! command -v chromium >/dev/null || ! command -v tesseract >/dev/null; then
  echo "== installing chromium and tesseract-ocr (Debian)"
  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium tesseract-ocr) >/dev/null
fi
if ! "$venv/bin/python" -c "import playwright" 2>/dev/null; then
  echo "== installing Playwright for Python into $venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q playwright
fi

port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
grpc=$(port); web=$(port)
while [[ "$web" == "$grpc" ]]; do web=$(port); done
t_end=20
log=$(mktemp)
out=$(mktemp -d)
"$bin" serve circle --web --port "$grpc" --web-port "$web" --t-end "$t_end" --out "$out" >"$log" 2>&1 &
server=$!
trap 'kill -INT $server 2>/dev/null || true; rm -rf "$log" "$out"' EXIT
for _ in $(seq 1 300); do
  grep -q "all runs done" "$log" && break
  kill -0 $server 2>/dev/null || { cat "$log"; echo "serve stopped"; exit 1; }
  sleep 0.1
done
url=$(sed -n 's/^web viewer: open \(http[^ ]*\) in a browser$/\1/p' "$log")
[[ -n "$url" ]] || { cat "$log"; echo "serve printed no web viewer URL"; exit 1; }
echo "== $url"
expected="rerun%2Bhttp%3A%2F%2F127.0.0.1%3A$grpc%2Fproxy"
# The viewer's examples list is the server's own (an empty one), not the internet's.
[[ "$url" == "http://127.0.0.1:$web/viewer/?url=$expected&manifest_url=%2Fviewer%2Fexamples_manifest.json" ]] || { echo "unexpected URL $url"; exit 1; }

status=0
"$venv/bin/python" "$here/viewer_check.py" "$url" "$shot" circle-seed-1- "$t_end" \
  "hybrid V,nonhybrid V,averaged V,hybrid distance,averaged distance" 20 || status=$?
echo "== screenshot: $shot"

kill -INT $server
code=0
wait $server || code=$?
trap 'rm -rf "$log" "$out"' EXIT
[[ $code -eq 0 ]] || { cat "$log"; echo "serve exited with $code after Ctrl-C"; exit 1; }
[[ $status -eq 0 ]] || exit 1
echo "browser test: 1 passed, 0 failed"
