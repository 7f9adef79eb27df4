"""Shared fixtures: the command-line binary whose files the Python results are compared with."""

import os
import subprocess
from pathlib import Path

import pytest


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
