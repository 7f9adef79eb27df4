"""Reads cargo's JSON messages (`--message-format=json`) on standard input and prints one line per
compiled artifact: the package, then its files, whose names carry cargo's hash of the features and
dependencies it was built with. Two builds that print the same line for a package share its build.
"""

import json
import sys

for line in sys.stdin:
    message = json.loads(line)
    if message.get("reason") == "compiler-artifact":
        package = message["package_id"].split("#")[-1]
        print(package, " ".join(sorted(message["filenames"])))
