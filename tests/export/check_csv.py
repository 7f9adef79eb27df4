"""Loads an exported hybrid arc with Python's csv module and checks its jump rows.

    python3 check_csv.py ARC.csv ARC.json

Every row has every column as a number; j never decreases and steps by at most one; at every step
of j the two rows share t (HyEQ's pre-jump and post-jump rows); the sidecar names the scenario, the
controller, the seed and a unit per column, and counts the rows and the jumps found here.
"""
import csv
import json
import sys

path, sidecar_path = sys.argv[1], sys.argv[2]
with open(path, newline="") as f:
    rows = list(csv.DictReader(f))
with open(sidecar_path) as f:
    sidecar = json.load(f)
assert rows, "no rows"
names = [c["name"] for c in sidecar["columns"]]
assert list(rows[0].keys()) == names, (list(rows[0].keys()), names)
assert all(c["unit"] for c in sidecar["columns"])
for key in ("scenario", "controller", "seed"):
    assert key in sidecar, key
jumps = 0
for a, b in zip(rows, rows[1:]):
    ja, jb = int(a["j"]), int(b["j"])
    assert jb in (ja, ja + 1), (ja, jb)
    assert float(b["t"]) >= float(a["t"])
    if jb == ja + 1:
        jumps += 1
        assert a["t"] == b["t"], f"jump rows at different t: {a['t']} {b['t']}"
for r in rows:
    for k, v in r.items():
        float(v)
assert len(rows) == sidecar["rows"] and jumps == sidecar["jumps"], (len(rows), jumps, sidecar["rows"], sidecar["jumps"])
assert jumps > 0, "a run of this scenario jumps"
print(f"{path}: {len(rows)} rows, {jumps} jumps, each with its pre-jump and post-jump row")
