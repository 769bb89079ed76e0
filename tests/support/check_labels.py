#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Every ctest test of a build tree carries exactly one kind label (a folder of tests/) and, at
most, `slow`: what `make check` (ctest -LE slow) and the sanitizer tree (-LE install) select by.

    check_labels.py CTEST BUILD_DIR KIND...

Prints each test that breaks the rule and exits 1; exits 0 with a count per kind otherwise."""
import collections
import json
import subprocess
import sys


def main():
    ctest, build, kinds = sys.argv[1], sys.argv[2], set(sys.argv[3:])
    out = subprocess.run([ctest, "--show-only=json-v1"], cwd=build, check=True, capture_output=True, text=True).stdout
    bad, count = [], collections.Counter()
    for t in json.loads(out)["tests"]:
        labels = []
        for p in t.get("properties", []):
            if p["name"] == "LABELS":
                labels = p["value"]
        kind = [l for l in labels if l in kinds]
        other = [l for l in labels if l not in kinds and l != "slow"]
        if len(kind) != 1 or other:
            bad.append(f"{t['name']}: labels {labels or 'none'}")
        else:
            count[kind[0] + (" (slow)" if "slow" in labels else "")] += 1
    for b in bad:
        print("check_labels:", b)
    print("check_labels:", ", ".join(f"{k} {n}" for k, n in sorted(count.items())))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
