"""`synseek serve --web` killed in the middle of a run, then restarted on the same --out.

    python3 tests/server/fault.py SYNSEEK_BINARY [--long-epsilon 0.04]

Starts the server on free loopback ports with a fresh temporary --out; submits 3 short circle runs
(t_end 2) and waits until they are done; submits a long one (t_end 200, with epsilon 0.04 so that
it takes a few seconds rather than a fraction of one) and, as soon as it is `running`, kills the
server with SIGKILL. Checks:
  1. the killed run's folder holds no partial file: nothing but request.json and temporary files
     (names that start with '.' and contain '.tmp'); no status.json;
  2. a server restarted on the same --out lists the 3 finished runs `done`, with their summaries,
     and serves their files (recording.rrd and the hybrid CSV, non-empty, the CSV with its header);
  3. it lists the killed run `failed`, with an error that names the stop, and serves none of its
     files (409: ended without files);
  4. no temporary file (or folder) remains anywhere under --out;
  5. a new run gets a new id and runs to done; SIGTERM then stops the idle server with exit 0;
  6. the same long run, killed at the moment its first file appears in its folder (while it writes
     its files): no status.json, and every file there under its final name is whole (an arc CSV
     has its sidecar's row count, JSON parses, Parquet has its footer, a recording passes
     `synseek inspect`); after a restart the run is failed and no temporary file remains.
Exits 1 with the reasons if a check fails.
"""
import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.dont_write_bytecode = True  # no __pycache__ beside the tests
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import Server, Tally, http, http_json, wait_for  # noqa: E402

NAME = "fault"
ENDED = ("done", "failed", "cancelled")


def is_temporary(name):
    return name.startswith(".") and ".tmp" in name


def submit(server, body):
    status, headers, value = http_json("POST", server.base + "/api/runs", body)
    if status != 202:
        raise RuntimeError(f"POST /api/runs {json.dumps(body)}: {status} {value}")
    return value["id"]


def run_of(server, rid):
    status, _, value = http_json("GET", f"{server.base}/api/runs/{rid}")
    return value if status == 200 else None


def wait_ended(server, rid, timeout=120):
    return wait_for(lambda: (lambda r: r if r and r["status"] in ENDED else None)(run_of(server, rid)), timeout, 0.1)


def listdir(folder):
    try:
        return sorted(os.listdir(folder))
    except OSError:
        return []


def partial_files(binary, folder, names):
    """The files under a final name in `folder` that are not whole: an arc CSV whose rows are not its
    sidecar's count, a sidecar or summary that is not JSON, a Parquet file without its footer, a
    recording that `synseek inspect` does not find complete."""
    bad = []
    for n in names:
        path = os.path.join(folder, n)
        if is_temporary(n) or n == "request.json" or not os.path.isfile(path):
            continue
        data = open(path, "rb").read()
        try:
            if n.endswith(".json"):
                json.loads(data)
            if n.endswith(".arc.csv"):
                sidecar = os.path.join(folder, n[: -len(".csv")] + ".json")
                rows = data.count(b"\n") - 1
                if not data.endswith(b"\n"):
                    bad.append(f"{n}: does not end with a newline")
                elif os.path.exists(sidecar):
                    want = json.load(open(sidecar)).get("rows")
                    if want != rows:
                        bad.append(f"{n}: {rows} rows, its sidecar says {want}")
                else:
                    print(f"note: {n} has no sidecar yet; its last line is whole")
            if n.endswith(".parquet") and not (data[:4] == b"PAR1" and data[-4:] == b"PAR1"):
                bad.append(f"{n}: no Parquet footer ({len(data)} bytes)")
            if n.endswith(".rrd"):
                p = subprocess.run([binary, "inspect", path], capture_output=True, text=True)
                if p.returncode != 0:
                    bad.append(f"{n}: `inspect` exits {p.returncode}: {(p.stdout + p.stderr).strip()[-200:]}")
        except ValueError as e:
            bad.append(f"{n}: not JSON ({e})")
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("binary")
    ap.add_argument("--long-t-end", type=float, default=200.0)
    ap.add_argument("--long-epsilon", type=float, default=0.04,
                    help="epsilon of the long run (the steps grow as 1/epsilon^2); 0: the scenario's")
    a = ap.parse_args()
    t = Tally(NAME)
    out = tempfile.mkdtemp(prefix="synseek-fault-")
    first = Server(a.binary, out=out, extra=["--jobs", "2"])
    second = None
    servers = [first]
    try:
        first.page_url()
        print(f"== --out {out}")
        short = [submit(first, {"scenario": "circle", "t_end": 2, "seed": k + 1}) for k in range(3)]
        ended = [wait_ended(first, rid) for rid in short]
        t.check(all(r and r["status"] == "done" for r in ended), "the 3 short runs are done",
                str([(r or {}).get("status") for r in ended]))
        body = {"scenario": "circle", "t_end": a.long_t_end}
        if a.long_epsilon:
            body["set"] = {"epsilon": a.long_epsilon}
        long_id = submit(first, body)
        running = wait_for(lambda: (lambda r: r if r and r["status"] != "queued" else None)(run_of(first, long_id)), 60, 0.01)
        state = running["status"] if running else None
        t.check(state == "running", "the long run is running", f"{state}")
        time.sleep(0.3)  # into the run, not at its first step
        r = run_of(first, long_id)
        print(f"long run {long_id} at t = {r and r['t']} s of {a.long_t_end} when killed")
        first.proc.send_signal(signal.SIGKILL)
        first.proc.wait(10)
        t.check(first.proc.returncode == -signal.SIGKILL, "the server is killed", str(first.proc.returncode))

        # 1. the killed run's folder
        folder = os.path.join(out, long_id)
        names = sorted(os.listdir(folder)) if os.path.isdir(folder) else []
        print(f"{long_id}/ after SIGKILL: {names}")
        partial = [n for n in names if n != "request.json" and not is_temporary(n)]
        t.check(os.path.isdir(folder), "the killed run has its folder")
        t.check("request.json" in names, "the killed run's folder has its request.json", str(names))
        t.check(not partial, "the killed run's folder holds no partial file (only request.json and temporary files)",
                str(partial))

        # 2. the restart
        second = Server(a.binary, out=out, extra=["--jobs", "2"])
        servers.append(second)
        second.page_url()
        status, _, listing = http_json("GET", second.base + "/api/runs")
        runs = {r["id"]: r for r in (listing or {}).get("runs", [])}
        t.check(status == 200 and set(short + [long_id]) <= set(runs), "the restarted server lists every run",
                f"{status} {sorted(runs)}")
        ids = [r["id"] for r in (listing or {}).get("runs", [])]
        t.check(ids == sorted(ids, reverse=True), "newest first", str(ids))
        for rid in short:
            r = runs.get(rid) or {}
            summary = r.get("summary") or {}
            t.check(r.get("status") == "done" and bool(summary.get("runs")), f"{rid} is listed done with its summary",
                    f"{r.get('status')} summary={'yes' if summary else 'no'}")
            urls = r.get("urls") or {}
            code, _, rrd = http("GET", second.base + urls.get("recording", f"/api/runs/{rid}/recording.rrd"))
            t.check(code == 200 and len(rrd) > 0, f"{rid}'s recording downloads", f"{code}, {len(rrd)} bytes")
            csv_url = ((urls.get("arcs") or {}).get("hybrid") or {}).get("csv", f"/api/runs/{rid}/arcs/hybrid.csv")
            code, _, csv = http("GET", second.base + csv_url)
            t.check(code == 200 and csv.startswith(b"t,j,") and csv.count(b"\n") > 2, f"{rid}'s hybrid CSV downloads",
                    f"{code}, {len(csv)} bytes, starts {csv[:20]!r}")

        # 3. the killed run
        k = runs.get(long_id) or {}
        error = k.get("error") or ""
        print(f"{long_id}: status {k.get('status')!r}, error {error!r}")
        t.check(k.get("status") == "failed", "the killed run is listed failed", str(k.get("status")))
        t.check(bool(re.search(r"stop|kill|interrupt|restart|shut|crash|did not end|never ended", error, re.I)),
                "its error names the stop", repr(error))
        code, _, body_ = http("GET", f"{second.base}/api/runs/{long_id}/recording.rrd")
        t.check(code == 409, "its recording is not served (409)", f"{code} {body_[:120]!r}")

        # 4. no temporary file anywhere
        leftovers = []
        for root, dirs, files in os.walk(out):
            leftovers += [os.path.relpath(os.path.join(root, n), out) for n in dirs + files if is_temporary(n)]
        t.check(not leftovers, "no temporary file remains under --out", str(leftovers[:10]))
        names = sorted(os.listdir(folder)) if os.path.isdir(folder) else []
        print(f"{long_id}/ after the restart: {names}")

        # 5. life goes on
        new_id = submit(second, {"scenario": "circle", "t_end": 2})
        t.check(new_id not in runs, "a new run gets a new id", f"{new_id} among {sorted(runs)}")
        r = wait_ended(second, new_id)
        t.check(r is not None and r["status"] == "done", "the new run is done", str(r and r["status"]))
        code = second.stop()
        t.check(code == 0, "SIGTERM stops the idle restarted server with exit 0", f"exit {code}\n{second.log()}")

        # 6. killed while it writes its files: the first file that appears in the folder (other
        # than request.json) is the moment of the kill
        third = Server(a.binary, out=out, extra=["--jobs", "2"])
        servers.append(third)
        third.page_url()
        write_id = submit(third, body)
        wfolder = os.path.join(out, write_id)
        seen = wait_for(lambda: [n for n in listdir(wfolder) if n != "request.json"], 300, 0.002)
        third.proc.send_signal(signal.SIGKILL)
        third.proc.wait(10)
        names = listdir(wfolder)
        print(f"{write_id}/ killed as its files appeared ({seen}): {names}")
        t.check(bool(seen), "the run started writing its files (within 300 s)")
        t.check("status.json" not in names, "no status.json in the folder of a run killed before its end", str(names))
        partial = partial_files(a.binary, wfolder, names)
        t.check(not partial, "every file there under its final name is whole (a killed write leaves only temporaries)",
                "; ".join(partial))
        fourth = Server(a.binary, out=out, extra=["--jobs", "2"])
        servers.append(fourth)
        fourth.page_url()
        r = run_of(fourth, write_id) or {}
        print(f"{write_id}: status {r.get('status')!r}, error {r.get('error')!r}; folder now {listdir(wfolder)}")
        t.check(r.get("status") == "failed", "after a restart that run is failed", str(r.get("status")))
        leftovers = []
        for root, dirs, files in os.walk(out):
            leftovers += [os.path.relpath(os.path.join(root, n), out) for n in dirs + files if is_temporary(n)]
        t.check(not leftovers, "no temporary file remains under --out after the second restart", str(leftovers[:10]))
        code = fourth.stop()
        t.check(code == 0, "SIGTERM stops the idle server with exit 0", f"exit {code}\n{fourth.log()}")
    except Exception as e:
        t.check(False, f"the test ran to its end ({type(e).__name__}: {e})", servers[-1].log())
    finally:
        for server in servers:
            server.kill()
        if not os.environ.get("SYNSEEK_KEEP_OUT"):
            shutil.rmtree(out, ignore_errors=True)
    return t.finish()


if __name__ == "__main__":
    sys.exit(main())
