#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The house rules the tree keeps, checked: every source file under src/, include/ and lut/ at
most 800 lines; no function over 150 lines in src/vulkan, src/render and src/tools
(scripts/function-lengths.py); no `#include "../` anywhere; who may include what (the include
closures of INCLUDE_RULES: the renderer's public header pulls neither table builder nor <thread>,
the header-only core's umbrella no compiled library's header).  Prints each breach, exit 1 if any.

usage: scripts/check-structure.py ROOT
       scripts/check-structure.py ROOT --closure media/vulkan/volumetric.h   (what a header pulls)
"""
import importlib.util
import os
import re
import sys

MAX_FILE_LINES = 800
MAX_FUNCTION_LINES = 150
SOURCE_EXTS = (".h", ".hpp", ".cpp", ".glsl", ".comp", ".vert", ".frag")

# Header (under include/) -> what its include closure must not hold, as project headers
# ("media/...") or system headers ("<...>", named directly by some project header of the closure),
# and why.  The table builders are polyvol::lut's; a renderer user includes them only if it builds
# or reads a table.
TABLE_BUILDERS = ("media/tables/medium_lut.h", "media/tables/point_light_table.h")
COMPILED_LIBRARY_HEADERS = ("media/io/medium_json.h", "media/io/phase_curve_csv.h", "media/fit/fit.h", "media/mie/mie.h",
                            "media/shadergen/shadergen.h", "media/lut/lut_file.h", "media/tables/error_model.h") + TABLE_BUILDERS
INCLUDE_RULES = {
    "media/vulkan/volumetric.h": (TABLE_BUILDERS + ("<thread>",),
                                  "the renderer's API takes a MediumLut / PointLightTable by reference "
                                  "(forward-declare it; light types come from media/point_light.h, "
                                  "media/spot_light.h)"),
    "media/vulkan/light.h": (TABLE_BUILDERS + ("<thread>",),
                             "the renderer's light needs the light types only (media/point_light.h, "
                             "media/spot_light.h)"),
    "media/media.h": (COMPILED_LIBRARY_HEADERS + ("<vulkan/vulkan.h>", "<ceres/ceres.h>", "<thread>"),
                      "the header-only core (polyvol::media) includes no compiled library's header"),
    # polyvol::io's readers sit below lut and fit: a CSV phase curve is media/phase_curve.h's.
    "media/io/phase_curve_csv.h": (("media/fit/fit.h", "media/mie/mie.h") + TABLE_BUILDERS + ("media/lut/lut_file.h",),
                                "polyvol::io's CSV reader includes no higher library's header"),
    "media/io/medium_json.h": (("media/fit/fit.h", "media/mie/mie.h") + TABLE_BUILDERS + ("media/lut/lut_file.h",),
                            "polyvol::io's JSON reader includes no higher library's header"),
}
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')


def sources(root, folders, exts):
    for folder in folders:
        for base, _, names in os.walk(os.path.join(root, folder)):
            for n in sorted(names):
                if n.endswith(exts):
                    yield os.path.join(base, n)


def include_closure(root, header):
    """The project headers (paths under include/, with `header`) that `header` pulls, by every
    #include line (conditional ones too: the closure errs on the large side), and the system
    headers those name directly ("<...>")."""
    inc = os.path.join(root, "include")
    seen, system, todo = set(), set(), [header]
    while todo:
        h = todo.pop()
        if h in seen:
            continue
        seen.add(h)
        with open(os.path.join(inc, h), encoding="utf-8", errors="replace") as f:
            for text in f:
                m = INCLUDE.match(text)
                if not m:
                    continue
                quote, name = m.groups()
                local = os.path.normpath(os.path.join(os.path.dirname(h), name))
                if quote == '"' and os.path.isfile(os.path.join(inc, local)):
                    todo.append(local)
                elif os.path.isfile(os.path.join(inc, name)):
                    todo.append(os.path.normpath(name))
                else:
                    system.add(f"<{name}>")
    return seen, system


def include_breaches(root):
    out = []
    for header, (banned, why) in INCLUDE_RULES.items():
        headers, system = include_closure(root, header)
        for b in banned:
            if b in headers or b in system:
                out.append(f"include/{header}: its include closure holds {b} ({why})")
    return out


def print_closure(root, header):
    headers, system = include_closure(root, header)
    lines = 0
    for h in sorted(headers):
        with open(os.path.join(root, "include", h), encoding="utf-8", errors="replace") as f:
            lines += sum(1 for _ in f)
        print(h)
    print(f"{len(headers)} polyvol headers, {lines} lines; system headers named: {' '.join(sorted(system))}")


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    if len(sys.argv) > 3 and sys.argv[2] == "--closure":
        print_closure(root, sys.argv[3])
        return 0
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
    breaches += include_breaches(root)
    for b in breaches:
        print(b)
    return 1 if breaches else 0


if __name__ == "__main__":
    sys.exit(main())
