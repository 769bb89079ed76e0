#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The house rules the tree keeps, checked: every source file under src/, include/ and lut/ at
most 800 lines; no function over 150 lines in src/vulkan, src/render and src/tools
(scripts/function-lengths.py); no `#include "../` anywhere.  Prints each breach, exit 1 if any.

usage: scripts/check-structure.py ROOT
"""
import importlib.util
import os
import re
import sys

MAX_FILE_LINES = 800
MAX_FUNCTION_LINES = 150
SOURCE_EXTS = (".h", ".hpp", ".cpp", ".glsl", ".comp", ".vert", ".frag")


def sources(root, folders, exts):
    for folder in folders:
        for base, _, names in os.walk(os.path.join(root, folder)):
            for n in sorted(names):
                if n.endswith(exts):
                    yield os.path.join(base, n)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    spec = importlib.util.spec_from_file_location("fl", os.path.join(root, "scripts", "function-lengths.py"))
    fl = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fl)
    breaches = []
    for path in sources(root, ("src", "include", "lut"), SOURCE_EXTS):
        with open(path, encoding="utf-8", errors="replace") as f:
            n = sum(1 for _ in f)
        if n > MAX_FILE_LINES:
            breaches.append(f"{os.path.relpath(path, root)}: {n} lines (at most {MAX_FILE_LINES})")
    for path in sources(root, ("src/vulkan", "src/render", "src/tools"), fl.EXTS):
        for n, _, line, name in fl.functions(path):
            if n > MAX_FUNCTION_LINES:
                breaches.append(f"{os.path.relpath(path, root)}:{line}: {name.strip()} is {n} lines "
                                f"(at most {MAX_FUNCTION_LINES})")
    up = re.compile(r'^\s*#\s*include\s*"\.\./')
    for path in sources(root, ("src", "include", "lut", "tests", "bench", "python_bindings", "examples"),
                        SOURCE_EXTS):
        with open(path, encoding="utf-8", errors="replace") as f:
            for i, text in enumerate(f, 1):
                if up.match(text):
                    breaches.append(f"{os.path.relpath(path, root)}:{i}: #include reaching up a folder")
    for b in breaches:
        print(b)
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())
