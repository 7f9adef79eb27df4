"""The type stubs match the extension (mypy's stubtest), and the example type-checks strictly."""

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def test_the_stubs_match_the_extension():
    done = subprocess.run([sys.executable, "-m", "mypy.stubtest", "synseek._synseek"], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr


def test_the_example_type_checks_strictly():
    example = HERE.parent / "examples" / "circle_comparison.py"
    done = subprocess.run([sys.executable, "-m", "mypy", "--strict", str(example)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
