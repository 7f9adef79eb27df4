"""Reads cargo's JSON messages (`--message-format=json-render-diagnostics`) on standard input and
prints the packages (name@version) that the build compiled, i.e. whose artifacts were not already
fresh in the build directory. CI uses it to check that a build reuses what another one built.
"""

import json
import sys

for line in sys.stdin:
    if not line.startswith("{"):
        continue
    message = json.loads(line)
    if message.get("reason") == "compiler-artifact" and not message.get("fresh", False):
        print(message["package_id"].split("#")[-1])
