"""Opens synseek's web viewer in headless Chromium and checks what it shows.

    python viewer_check.py URL SCREENSHOT.png RECORDING_ID_PREFIX T_END LABEL[,LABEL...] [WAIT_SECONDS]

The page is Rerun's web viewer (served by `synseek serve --web`), which draws with WebGL; here
WebGL runs on the CPU (SwiftShader), so the wait is real time, not virtual time. After the wait the
script saves a screenshot (again every 5 s, for at most three more waits, until the labels below
are on it: a busy machine's viewer draws its plots later) and checks:
  1. the viewer's canvas is not blank (its pixels take many colours, not one);
  2. the viewer reports the recording: its active recording id (a live stream's id starts with its
     file's), and a range of timeline `t` that
     reaches the runs' horizon (so every row has arrived);
  3. the viewer names the recording's entities: each given label (the name the recording gives a
     series, e.g. `hybrid V` for `/hybrid/V`) appears in what the viewer shows. The viewer draws
     everything on its canvas and names no entity in its page or its console (checked: the console
     is searched too), so the screenshot is read with OCR (tesseract);
and exits 1 with the reasons if any check fails. The console is saved beside the screenshot.
"""
import subprocess
import struct
import sys
import time
import zlib

from playwright.sync_api import sync_playwright

FLAGS = [
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--no-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def png_colours(data: bytes) -> int:
    """Number of distinct RGB colours of an 8-bit RGB or RGBA PNG (what Chromium writes)."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width, height, channels = 8, b"", 0, 0, 0
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos : pos + 4])
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour in (2, 6), f"unexpected PNG format {depth} {colour}"
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
    raw, stride = zlib.decompress(idat), width * channels
    prev, colours = bytearray(stride), set()
    for y in range(height):
        f, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b, c = prev[x], prev[x - channels] if x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        colours.update(bytes(line[i : i + 3]) for i in range(0, stride, channels * 4))  # every 4th pixel
        prev = line
    return len(colours)


def ocr(png: str) -> str:
    """The text tesseract reads in a screenshot, on one line."""
    seen = subprocess.run(["tesseract", png, "-"], capture_output=True, text=True, check=True).stdout
    return " ".join(seen.split())


def main() -> int:
    url, shot, recording_id, t_end, labels = sys.argv[1:6]
    wait = float(sys.argv[6]) if len(sys.argv) > 6 else 20.0
    labels = [e for e in labels.split(",") if e]
    failures, console = [], []
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path="/usr/bin/chromium", args=FLAGS)
        page = browser.new_page(viewport={"width": 1600, "height": 1000})
        page.on("console", lambda m: console.append(m.text))
        # The page keeps the viewer's handle to itself; keep a reference when it starts it, so
        # that the checks can ask the viewer what it holds (its WebHandle API).
        page.add_init_script(
            """const hook = setInterval(() => {
                 try {
                   const cls = wasm_bindgen.WebHandle;
                   const start = cls.prototype.start;
                   cls.prototype.start = function (canvas) { window.__viewer = this; return start.call(this, canvas); };
                   clearInterval(hook);
                 } catch (e) {}
               }, 2);"""
        )
        page.goto(url)
        # Real time: the viewer renders on the CPU. On a busy machine it draws its plots later
        # (its "Latency" grows), so the screen is read again every 5 s until it names every label,
        # for at most three more waits.
        time.sleep(wait)
        deadline = time.monotonic() + 3 * wait
        while True:
            page.screenshot(path=shot)
            seen = ocr(shot)
            if all(e in seen for e in labels) or time.monotonic() > deadline:
                break
            time.sleep(5)
        canvas = page.locator("#the_canvas_id")
        colours = png_colours(canvas.screenshot()) if canvas.count() else 0
        if colours < 16:
            failures.append(f"the canvas is blank or missing ({colours} colours)")
        report = page.evaluate(
            """() => {
                const h = window.__viewer;
                if (!h) return null;
                const rec = h.get_active_recording_id();
                const range = rec ? h.get_timeline_time_range(rec, "t") : null;
                return {recording: rec, timeline: rec ? h.get_active_timeline(rec) : null,
                        range: range ? JSON.parse(JSON.stringify(range)) : null,
                        panicked: h.has_panicked()};
            }"""
        )
        text = page.inner_text("body")
        browser.close()
    print(f"viewer reports: {report}")
    print(f"canvas colours: {colours}")
    if report is None:
        failures.append("the viewer did not start (no handle)")
    else:
        if report.get("panicked"):
            failures.append("the viewer panicked")
        if not str(report.get("recording")).startswith(recording_id):
            failures.append(f"active recording {report.get('recording')!r}, expected {recording_id!r}...")
        rng = report.get("range") or {}
        # The range is in the timeline's unit (nanoseconds for the duration timeline t).
        top = max((float(v) for v in rng.values() if isinstance(v, (int, float))), default=0.0) if isinstance(rng, dict) else 0.0
        if isinstance(rng, list) and rng:
            top = float(rng[-1])
        if top < float(t_end) * 1e9 * (1 - 1e-9):
            failures.append(f"timeline t reaches {top} ns, not the horizon {t_end} s: rows are missing")
    with open(shot + ".console.txt", "w") as f:
        f.write("\n".join(console))
    print(f"on screen (OCR): {seen[:600]}")
    said = "\n".join(console) + "\n" + text + "\n" + seen
    for e in labels:
        if e not in said:
            failures.append(f"the viewer never names {e!r}")
    print("console (last lines):\n  " + "\n  ".join(console[-12:]))
    for f in failures:
        print(f"FAIL: {f}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
