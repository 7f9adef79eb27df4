"""What the tests of `synseek serve --web` share: free loopback ports, starting the server and
reading the lines it prints, JSON over HTTP with urllib, and a tally of checks."""
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request


def free_port(avoid=()):
    while True:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        if port not in avoid:
            return port


class Server:
    """`BINARY serve --web` on free loopback ports; its standard output is collected in `lines`."""

    def __init__(self, binary, out=None, extra=(), grpc=None, web=None):
        self.grpc = grpc or free_port()
        self.web = web or free_port({self.grpc})
        self.owns_out = out is None
        self.out = out or tempfile.mkdtemp(prefix="synseek-serve-")
        self.args = [binary, "serve", "--web", "--port", str(self.grpc), "--web-port", str(self.web),
                     "--out", self.out, *extra]
        self.lines, self.stderr = [], []
        self.proc = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        threading.Thread(target=self._read, args=(self.proc.stdout, self.lines), daemon=True).start()
        threading.Thread(target=self._read, args=(self.proc.stderr, self.stderr), daemon=True).start()
        self.base = f"http://127.0.0.1:{self.web}"

    @staticmethod
    def _read(stream, into):
        for line in stream:
            into.append(line.rstrip("\n"))

    def wait_line(self, prefix, timeout=60.0):
        """The first printed line that starts with `prefix` (fails if the server stops first)."""
        end = time.time() + timeout
        while time.time() < end:
            for line in list(self.lines):
                if line.startswith(prefix):
                    return line
            if self.proc.poll() is not None:
                time.sleep(0.2)
                raise RuntimeError(f"serve exited with {self.proc.returncode} before printing {prefix!r}:\n"
                                   + self.log())
            time.sleep(0.05)
        raise RuntimeError(f"serve printed no line starting {prefix!r} in {timeout} s:\n" + self.log())

    def page_url(self):
        line = self.wait_line("control page: open ")
        return line[len("control page: open "):].split(" in a browser")[0].strip()

    def log(self):
        return "stdout:\n  " + "\n  ".join(self.lines[-30:]) + "\nstderr:\n  " + "\n  ".join(self.stderr[-30:])

    def stop(self, sig=signal.SIGTERM, timeout=60.0):
        """Sends `sig` and returns the exit code (None if it did not exit in time; then it is killed)."""
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            return None

    def kill(self):
        if self.proc.poll() is None:
            self.proc.kill()
        self.proc.wait()

    def cleanup(self):
        """Stops the server if it still runs, and removes the temporary --out it made (unless
        SYNSEEK_KEEP_OUT is set)."""
        self.kill()
        if self.owns_out and not os.environ.get("SYNSEEK_KEEP_OUT"):
            shutil.rmtree(self.out, ignore_errors=True)

    def memory_kb(self):
        """(VmRSS, VmHWM) in kB from /proc/PID/status."""
        fields = {}
        with open(f"/proc/{self.proc.pid}/status") as f:
            for line in f:
                key, _, value = line.partition(":")
                if key in ("VmRSS", "VmHWM"):
                    fields[key] = int(value.split()[0])
        return fields.get("VmRSS", 0), fields.get("VmHWM", 0)


def http(method, url, body=None, headers=None, timeout=30.0):
    """(status, headers, bytes) of one request; HTTP errors are answers, not exceptions."""
    data = None
    hdrs = dict(headers or {})
    if body is not None:
        data = body if isinstance(body, bytes) else json.dumps(body).encode()
        hdrs.setdefault("Content-Type", "application/json")
    req = urllib.request.Request(url, data=data, method=method, headers=hdrs)
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, r.headers, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers, e.read()


def http_json(method, url, body=None, **kw):
    status, headers, raw = http(method, url, body, **kw)
    try:
        value = json.loads(raw) if raw else None
    except ValueError:
        value = None
    return status, headers, value


class Tally:
    """Counts checks; `check` prints a failure at once and goes on."""

    def __init__(self, name):
        self.name, self.passed, self.failures = name, 0, []

    def check(self, ok, what, detail=""):
        if ok:
            self.passed += 1
            print(f"ok   {what}")
        else:
            self.failures.append(what)
            print(f"FAIL {what}" + (f": {detail}" if detail else ""))
        return ok

    def finish(self):
        for f in self.failures:
            print(f"FAIL: {f}")
        print(f"{self.name}: {self.passed} passed, {len(self.failures)} failed")
        return 1 if self.failures else 0


def wait_for(predicate, timeout, interval=0.1):
    """Calls `predicate` until it returns something true or `timeout` passes; returns the last value."""
    end = time.time() + timeout
    value = predicate()
    while not value and time.time() < end:
        time.sleep(interval)
        value = predicate()
    return value
