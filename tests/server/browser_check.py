"""The control page of `synseek serve --web` in a real browser.

    python3 tests/server/browser_check.py SYNSEEK_BINARY SCREENSHOT_DIR

Starts `BINARY serve --web` on free loopback ports with a fresh temporary --out, opens the page URL
it prints in headless Chromium (Debian's /usr/bin/chromium, WebGL on the CPU through SwiftShader,
driven by Playwright for Python: the flags are tests/web/viewer_check.py's), and checks, as a user
would do it:
  1. the page lists the scenarios, shows the chosen one's description, and builds its form
     (an input per parameter, a checkbox per law);
  2. a value out of its range is refused: the 400's message is shown in the alert element;
  3. circle with epsilon = 0.1 and t_end = 5 is queued ("queued rNNNNNN"), and its row reaches
     `done` within 120 s, with a verdict per controller and download links;
  4. the viewer iframe points at the stream (/api/server's `viewer`) and draws (its canvas is not
     blank after 15 s of real time); screenshots of the page and of the viewer are saved;
  5. the hybrid CSV downloaded through the page's link follows the hybrid-arc convention: j never
     decreases and steps by one, every jump is two rows at the same t (pre-jump row with j,
     post-jump row with j + 1), q changes only at such a jump, and the jumps counted are the
     summary's q_jumps + theta_switches (at least one; with these settings, and with the default
     epsilon, circle's hybrid run jumps in theta only, q_jumps = 0, so the q part holds vacuously);
     the Cancel button of a running run
     (t_end 200, epsilon 0.04) ends it `cancelled`, with links to its files; a grid study from the
     study form (2 x 2 cells of 2 seeds) gets done with links to its table and figures, and the
     cancel button of a running Monte Carlo study ends it `cancelled`;
  6. SIGTERM stops the idle server with exit 0;
  7. a server with --token: the API refuses a call without it (401) and takes the bearer token; the
     page opened at the printed URL (?token=...) loads on the cookie that sets, drops the token from
     the address bar, its viewer iframe loads too, and a run submitted from it gets done.
Exits 1 with the reasons if a check fails. Needs Playwright for Python: when it cannot be imported
here, the script runs itself again with ~/.cache/synseek-browser-venv/bin/python (tests/web/browser.sh
installs it there).
"""
import csv
import json
import os
import urllib.parse
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
try:
    from playwright.sync_api import sync_playwright
except ImportError:
    venv = os.environ.get("SYNSEEK_BROWSER_VENV", os.path.expanduser("~/.cache/synseek-browser-venv"))
    python = os.path.join(venv, "bin", "python")
    if os.path.exists(python) and os.path.realpath(sys.prefix) != os.path.realpath(venv):
        os.execv(python, [python, *sys.argv])
    sys.exit("Playwright for Python is missing (tests/web/browser.sh installs it)")

sys.dont_write_bytecode = True  # no __pycache__ beside the tests
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "web"))
from common import Server, Tally, http_json  # noqa: E402
from viewer_check import FLAGS, png_colours  # noqa: E402

NAME = "browser_check"


def check_arc(rows, summary_run, t):
    """The hybrid-arc convention on the rows of a CSV; returns (jumps, q jumps)."""
    t.check(bool(rows), "the CSV has rows")
    if not rows:
        return 0, 0
    t.check({"t", "j", "q"} <= set(rows[0]), "the CSV has columns t, j and q", str(list(rows[0])[:12]))
    bad_step, bad_t, q_off_jump, backwards, not_numbers = [], [], [], [], []
    jumps = q_jumps = 0
    for i, (a, b) in enumerate(zip(rows, rows[1:]), start=2):
        ja, jb = int(a["j"]), int(b["j"])
        if jb not in (ja, ja + 1):
            bad_step.append((i, ja, jb))
        if float(b["t"]) < float(a["t"]):
            backwards.append((i, a["t"], b["t"]))
        if jb == ja + 1:
            jumps += 1
            if a["t"] != b["t"]:
                bad_t.append((i, a["t"], b["t"]))
        if a["q"] != b["q"]:
            if jb == ja + 1 and a["t"] == b["t"]:
                q_jumps += 1
            else:
                q_off_jump.append((i, a["t"], b["t"], a["q"], b["q"]))
    for r in rows:
        for k, v in r.items():
            try:
                float(v)
            except (TypeError, ValueError):
                not_numbers.append((k, v))
    t.check(not not_numbers, "every cell of the CSV is a number", str(not_numbers[:3]))
    t.check(not bad_step, "j never decreases and steps by at most one", str(bad_step[:3]))
    t.check(not backwards, "t never decreases", str(backwards[:3]))
    t.check(not bad_t, "every jump is two rows at the same t (pre-jump j, post-jump j + 1)", str(bad_t[:3]))
    t.check(not q_off_jump, "q changes only at a jump (between the two rows of one t)", str(q_off_jump[:3]))
    expected = summary_run["q_jumps"] + summary_run["theta_switches"]
    t.check(jumps == expected and jumps >= 1,
            "the CSV's jumps are the summary's q_jumps + theta_switches, at least one",
            f"{jumps} jumps in the CSV, summary: q_jumps {summary_run['q_jumps']} theta_switches {summary_run['theta_switches']}")
    print(f"hybrid arc: {len(rows)} rows, {jumps} jumps ({q_jumps} of q, {jumps - q_jumps} of theta); "
          f"summary: q_jumps {summary_run['q_jumps']}, theta_switches {summary_run['theta_switches']}")
    return jumps, q_jumps


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    binary, shots = sys.argv[1], sys.argv[2]
    os.makedirs(shots, exist_ok=True)
    t = Tally(NAME)
    server = Server(binary)
    console, page_errors = [], []
    try:
        url = server.page_url()
        print(f"== control page {url}, --out {server.out}")
        t.check(url.startswith(f"http://127.0.0.1:{server.web}/"), "the control page is on the web port", url)
        _, _, info = http_json("GET", server.base + "/api/server")
        _, _, scen = http_json("GET", server.base + "/api/scenarios")
        circle = next(s for s in scen["scenarios"] if s["name"] == "circle")
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=FLAGS)
            context = browser.new_context(viewport={"width": 1400, "height": 900}, accept_downloads=True)
            page = context.new_page()
            # the viewer logs its shader compiler's debug output: keep the rest
            page.on("console", lambda m: console.append(f"{m.type}: {m.text}") if m.type != "debug" else None)
            page.on("pageerror", lambda e: page_errors.append(str(e)))
            posted = []  # the bodies the page sends to POST /api/runs
            page.on("request", lambda r: posted.append(r.post_data) if r.method == "POST" and r.url.endswith("/api/runs") else None)
            page.goto(url)
            page.wait_for_selector("#scenario option", state="attached", timeout=20000)
            # The viewer takes the keyboard focus when it starts (the page gives it back, but keys
            # typed in between are lost, and Playwright types fast): let it start first.
            page.frame_locator("#viewer").locator("canvas").first.wait_for(state="attached", timeout=60000)
            time.sleep(2)

            # 1. the scenarios and the form
            names = page.eval_on_selector_all("#scenario option", "os => os.map(o => o.value)")
            t.check(names == [s["name"] for s in scen["scenarios"]], "the page lists every scenario", str(names))
            page.select_option("#scenario", "circle")
            described = page.inner_text("#scenario-description")
            t.check(circle["description"] in described, "the page shows circle's description", described)
            keys = page.eval_on_selector_all("#parameters [name]", "es => es.map(e => e.name)")
            t.check(keys == [q["key"] for q in circle["parameters"]], "an input per parameter", str(keys))
            laws = page.eval_on_selector_all("input[name=controllers]", "es => es.map(e => [e.value, e.checked])")
            t.check([v for v, _ in laws] == circle["laws"] and [v for v, c in laws if c] == circle["controllers"],
                    "a checkbox per law, the default controllers checked", str(laws))
            # The page embeds the viewer from the host's other loopback name (localhost for
            # 127.0.0.1): another origin, so that its work never blocks the page's scripts.
            src = page.get_attribute("#viewer", "src") or ""
            page_host = urllib.parse.urlsplit(page.url).hostname
            t.check(src.endswith(info["viewer"]) and urllib.parse.urlsplit(src).hostname not in (None, page_host),
                    "the viewer iframe shows /api/server's viewer, from another origin", f"{src} vs {info['viewer']} on {page_host}")

            # 2. a value out of range: the 400's message in the alert
            delta = next(q for q in circle["parameters"] if q["key"] == "delta")
            high = delta.get("exclusive_maximum", delta.get("maximum"))
            low = delta.get("exclusive_minimum", delta.get("minimum"))
            bad = str(high + 1) if high is not None else str(low - 1) if low is not None else None
            if bad is not None:
                page.fill("input[name=delta]", bad)
                page.click("#run")
                page.wait_for_function("() => { const m = document.getElementById('message').textContent;"
                                       " return m && m !== 'submitting…'; }", timeout=10000)
                said = page.inner_text("#message")
                t.check("delta" in said and not said.startswith("queued"),
                        f"delta = {bad} is refused and the page shows why", f"{said!r}; the page sent {posted}")
                print(f"the page sent {posted[-1] if posted else None}; it shows: {said}")
                t.check(page.get_attribute("#message", "role") == "alert", "the message element is an alert")
                page.click("#reset")
            else:
                print("note: delta has no range; the refusal is not checked")

            # 3. the run
            page.fill("input[name=epsilon]", "0.1")
            page.fill("input[name=t_end]", "5")
            page.click("#run")
            page.wait_for_function("() => document.getElementById('message').textContent.startsWith('queued ')",
                                   timeout=10000)
            said = page.inner_text("#message")
            print(f"the page sent {posted[-1] if posted else None}; it shows: {said}")
            run_id = said.split()[1]
            t.check(said == f"queued {run_id}" and len(run_id) == 7 and run_id[0] == "r", "the page says 'queued rNNNNNN'", said)
            _, _, run = http_json("GET", f"{server.base}/api/runs/{run_id}")
            t.check(run["t_end"] == 5 and run["controllers"] == circle["controllers"],
                    "the run has t_end 5 and the default controllers", json.dumps({k: run[k] for k in ("t_end", "controllers", "seed")}))
            req_path = os.path.join(server.out, run_id, "request.json")
            if os.path.exists(req_path):
                sent = json.load(open(req_path))
                print(f"request.json: {json.dumps(sent)[:300]}")
            row = f"tr[data-run-id={run_id}]"
            status = page.locator(f"{row} td.status")
            start = time.time()
            last = None
            while time.time() - start < 120:
                if status.count():
                    last = status.inner_text()
                    if last in ("done", "failed", "cancelled"):
                        break
                time.sleep(0.25)
            print(f"row status {last!r} after {time.time() - start:.1f} s")
            t.check(last == "done", "the run's row shows done within 120 s", str(last))
            verdicts = page.inner_text(f"{row} .verdicts") if page.locator(f"{row} .verdicts").count() else ""
            t.check(all(c in verdicts for c in run["controllers"]) and ("✓" in verdicts or "✗" in verdicts),
                    "the row shows a verdict per controller", verdicts.replace("\n", " | "))
            links = page.eval_on_selector_all(f"{row} a[download]", "as => as.map(a => [a.textContent, a.getAttribute('href')])")
            names_linked = [n for n, _ in links]
            want = ["recording.rrd", "summary.json"] + [f"{c}.{x}" for c in run["controllers"] for x in ("csv", "parquet")]
            t.check(all(w in names_linked for w in want), "the row links the recording, the summary and every arc", str(names_linked))

            # 4. the viewer draws; screenshots
            time.sleep(15)  # real time: SwiftShader draws on the CPU
            page.screenshot(path=os.path.join(shots, "control-page.png"))
            page.locator("#viewer").screenshot(path=os.path.join(shots, "viewer-iframe.png"))
            frame = page.frame_locator("#viewer")
            canvas = frame.locator("canvas")
            colours = png_colours(canvas.first.screenshot()) if canvas.count() else 0
            t.check(colours >= 16, "the viewer in the iframe draws (canvas not blank)", f"{colours} colours")
            page.locator("#runs-panel").screenshot(path=os.path.join(shots, "runs-table.png"))
            print(f"screenshots: {shots}/control-page.png, viewer-iframe.png, runs-table.png "
                  "(and runs-table-running.png, runs-table-cancelled.png, control-page-token.png below)")

            # 5. the hybrid CSV through the page's link
            link = page.locator(row).get_by_role("link", name="hybrid.csv", exact=True)
            path = os.path.join(shots, f"{run_id}-hybrid.csv")
            with page.expect_download(timeout=30000) as d:
                link.click()
            d.value.save_as(path)
            t.check(d.value.failure() is None, "the hybrid CSV downloads", str(d.value.failure()))
            with open(path, newline="") as f:
                rows = list(csv.DictReader(f))
            hybrid = next(r for r in run_summary(server, run_id)["runs"] if r["controller"] == "hybrid")
            check_arc(rows, hybrid, t)

            # 5b. the Cancel button of a running run
            page.fill("input[name=epsilon]", "0.04")
            page.fill("input[name=t_end]", "200")
            page.click("#run")
            page.wait_for_function("() => /^queued r\\d{6}$/.test(document.getElementById('message').textContent)"
                                   f" && document.getElementById('message').textContent !== 'queued {run_id}'", timeout=10000)
            long_id = page.inner_text("#message").split()[1]
            long_row = f"tr[data-run-id={long_id}]"
            page.wait_for_function(f"() => {{ const c = document.querySelector('{long_row} td.status');"
                                   " return c && c.textContent === 'running'; }", timeout=30000)
            page.locator("#runs-panel").screenshot(path=os.path.join(shots, "runs-table-running.png"))
            page.locator(f"{long_row} button.cancel").click()
            page.wait_for_function(f"() => {{ const c = document.querySelector('{long_row} td.status');"
                                   " return c && ['cancelled', 'done', 'failed'].includes(c.textContent); }", timeout=60000)
            ended = page.inner_text(f"{long_row} td.status")
            t.check(ended == "cancelled", f"the Cancel button stops the running run {long_id}", ended)
            time.sleep(1.5)
            cancelled_links = page.eval_on_selector_all(f"{long_row} a[download]", "as => as.map(a => a.textContent)")
            t.check("recording.rrd" in cancelled_links and "hybrid.csv" in cancelled_links,
                    "the cancelled run's row links its files", str(cancelled_links))
            t.check(page.locator(f"{long_row} button.cancel").count() == 0, "the cancelled run has no Cancel button")
            page.locator("#runs-panel").screenshot(path=os.path.join(shots, "runs-table-cancelled.png"))
            _, _, long_run = http_json("GET", f"{server.base}/api/runs/{long_id}")
            print(f"cancelled run {long_id}: t = {long_run['t']} of {long_run['t_end']} s")

            # 5c. a grid study from the study form, to its end, with links to its table and
            # figures; a Monte Carlo study cancelled from its row
            page.click("#reset")
            page.fill("input[name=t_end]", "10")
            page.select_option("#study-kind", "grid")
            page.fill("#study-vary", "perturbation.amplitude=2,4\nperturbation.radius=0.2,0.4")
            page.fill("#study-seeds", "1..2")
            page.click("#study")
            page.wait_for_function("() => /^queued s\\d{6} \\(8 runs\\)$/.test(document.getElementById('study-message').textContent)", timeout=10000)
            grid_id = page.inner_text("#study-message").split()[1]
            page.wait_for_function(f"() => {{ const r = document.getElementById('study-{grid_id}');"
                                   " return r && ['done', 'failed', 'cancelled'].includes(r.children[3].textContent); }", timeout=120000)
            ended = page.inner_text(f"#study-{grid_id} td:nth-child(4)")
            t.check(ended == "done", f"the grid study {grid_id} from the form gets done", ended)
            links = page.eval_on_selector_all(f"#study-{grid_id} a", "as => as.map(a => a.textContent)")
            t.check("grid.csv" in links and "grid.hybrid.svg" in links, "the study's row links its table and figures", str(links))
            page.select_option("#study-kind", "monte-carlo")
            page.fill("#study-runs", "50000")  # long enough to be running when its cancel is clicked
            page.click("#study")
            page.wait_for_function(f"() => /^queued s\\d{{6}}/.test(document.getElementById('study-message').textContent)"
                                   f" && !document.getElementById('study-message').textContent.startsWith('queued {grid_id}')", timeout=10000)
            mc_id = page.inner_text("#study-message").split()[1]
            page.wait_for_function(f"() => {{ const r = document.getElementById('study-{mc_id}'); return r && r.children[3].textContent === 'running'; }}", timeout=30000)
            page.locator("#studies-panel").screenshot(path=os.path.join(shots, "studies-table-running.png"))
            page.locator(f"#study-{mc_id} button").click()
            page.wait_for_function(f"() => {{ const r = document.getElementById('study-{mc_id}');"
                                   " return r && ['done', 'failed', 'cancelled'].includes(r.children[3].textContent); }", timeout=60000)
            ended = page.inner_text(f"#study-{mc_id} td:nth-child(4)")
            t.check(ended == "cancelled", f"the cancel button stops the running study {mc_id}", ended)
            page.locator("#studies-panel").screenshot(path=os.path.join(shots, "studies-table.png"))
            t.check(not page_errors, "no script error on the page", "; ".join(page_errors[:3]))
            browser.close()
        with open(os.path.join(shots, "console.txt"), "w") as f:
            f.write("\n".join(console))
        # 6. SIGTERM of the idle server
        code = server.stop()
        t.check(code == 0, "SIGTERM stops the idle server with exit 0", f"exit {code}\n{server.log()}")
        # 7. with a token: the page opened with ?token= works on its cookie alone
        check_token(binary, shots, t)
    except Exception as e:  # a step that could not go on: report it, with what the server said
        t.check(False, f"the test ran to its end ({type(e).__name__}: {e})", server.log())
    finally:
        server.cleanup()
    return t.finish()


def check_token(binary, shots, t):
    token = "browser-check-token-0123456789"
    server = Server(binary, extra=["--token", token])
    try:
        url = server.page_url()
        t.check(url.endswith(f"/?token={token}"), "with --token the printed page URL carries it", url)
        status, _, _ = http_json("GET", server.base + "/api/server")
        t.check(status == 401, "without the token the API answers 401", str(status))
        status, _, _ = http_json("GET", server.base + "/api/server", headers={"Authorization": f"Bearer {token}"})
        t.check(status == 200, "with the bearer token the API answers 200", str(status))
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=FLAGS)
            page = browser.new_page(viewport={"width": 1400, "height": 900})
            errors = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(url)
            page.wait_for_selector("#scenario option", state="attached", timeout=20000)
            t.check(page.locator("#scenario option").count() > 0, "with a token the page loads the scenarios on its cookie")
            t.check("token" not in page.evaluate("location.href"), "the page drops the token from the address bar",
                    page.evaluate("location.href"))
            # The iframe is of another origin (see above): Playwright reaches into it.
            page.frame_locator("#viewer").locator("canvas").first.wait_for(timeout=30000)
            t.check(True, "with a token the viewer iframe loads (its canvas is there; the viewer's files are public)")
            page.fill("input[name=t_end]", "2")
            page.click("#run")
            page.wait_for_function("() => document.getElementById('message').textContent.startsWith('queued ')",
                                   timeout=10000)
            run_id = page.inner_text("#message").split()[1]
            page.wait_for_function(f"() => {{ const c = document.querySelector('tr[data-run-id={run_id}] td.status');"
                                   f" return c && c.textContent === 'done'; }}", timeout=120000)
            t.check(True, f"with a token a run submitted from the page ({run_id}) is done")
            time.sleep(12)  # real time, for the viewer to draw
            page.screenshot(path=os.path.join(shots, "control-page-token.png"))
            t.check(not errors, "no script error on the page with a token", "; ".join(errors[:3]))
            browser.close()
        code = server.stop()
        t.check(code == 0, "SIGTERM stops the idle server (with a token) with exit 0", f"exit {code}")
    finally:
        server.cleanup()


def run_summary(server, run_id):
    _, _, run = http_json("GET", f"{server.base}/api/runs/{run_id}")
    return run["summary"]


if __name__ == "__main__":
    sys.exit(main())
