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
        if message["package_id"].startswith("path+"):
            # A crate of this workspace that the command builds as its own (`cargo build`'s
            # default members) is copied out of deps/ to a name without the hash: compared by
            # what the hash stands for of its own (its dependencies are compared by name).
            p = message["profile"]
            print(package, ",".join(message["target"]["kind"]), "features=" + ",".join(sorted(message["features"])), f"opt={p['opt_level']} debug={p['debuginfo']} test={p['test']}")
        else:
            print(package, " ".join(sorted(message["filenames"])))
