"""Shared fixtures: the command-line binary whose files the Python results are compared with."""

import os
import signal
import subprocess
from pathlib import Path

import pytest

# A test run started in the background (`cmd &` in a script, `nohup`) inherits SIGINT ignored, and
# Python then installs no KeyboardInterrupt handler, so Ctrl-C (and the tests of it) would do
# nothing. The Ctrl-C tests are of a user's terminal or notebook: give the process Python's own
# handler before synseek is imported (it adds its own on top of that one only).
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


def _binary() -> Path:
    if "SYNSEEK_BIN" in os.environ:
        return Path(os.environ["SYNSEEK_BIN"])
    target = os.environ.get("CARGO_TARGET_DIR", str(Path(__file__).resolve().parents[2] / "target"))
    return Path(target) / "release" / "synseek"


@pytest.fixture(scope="session")
def cli():
    """`cli(*args, cwd=...)` runs the synseek binary and returns the completed process (checked)."""
    binary = _binary()
    if not binary.is_file():
        pytest.fail(f"the synseek binary is not at {binary}: build it (cargo build --release) or set SYNSEEK_BIN")

    def run(*args: str, cwd: Path) -> subprocess.CompletedProcess:
        return subprocess.run([str(binary), *args], cwd=cwd, capture_output=True, text=True, check=True)

    return run
