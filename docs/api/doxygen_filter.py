#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Doxygen INPUT_FILTER: polyvol's header comments are plain `//` comments (written to be read
in the header; the same text is the API reference).  This turns them into Doxygen comments on
the fly, without touching the headers:

- a block of `//` lines before a declaration becomes `///` (its documentation);
- `code;  // text` and `code,  // text` become `///<` (documents the member on that line);
- the file's first comment block becomes the `@file` description;
- separator lines (`// ---- Title ----`) stay plain comments.

Usage (Doxygen calls it): doxygen_filter.py FILE  → the filtered text on stdout.
"""
import re
import sys

LEADING = re.compile(r"^(\s*)//(?![/!])(.*)$")
TRAILING = re.compile(r"^(.*?[;,])(\s+)//(?![/!])\s?(.*)$")
SEPARATOR = re.compile(r"^\s*//\s*-{3,}")


def escape(body):
    """Outside code spans `<` and `>` are maths here (⟨C_sca⟩, <r>), not HTML tags, and `#` is
    text (#include, #version), not a link request."""
    parts = body.split("`")
    for i in range(0, len(parts), 2):
        parts[i] = parts[i].replace("<", "\\<").replace(">", "\\>").replace("#", "\\#")
    return "`".join(parts)


def filter_text(text):
    out = []
    seen_code = False
    in_first_block = False
    for line in text.splitlines():
        if SEPARATOR.match(line):
            out.append(line)
            continue
        m = LEADING.match(line)
        if m:
            indent, body = m.groups()
            if not seen_code and not in_first_block:
                in_first_block = True
                out.append(f"{indent}/// @file")
            out.append(f"{indent}///{escape(body)}")
            continue
        if in_first_block:
            in_first_block = False
            seen_code = True
            out.append("")  # the file comment ends here: do not attach it to what follows
        if line.strip() and not line.lstrip().startswith("#"):
            seen_code = True
        # Not inside string literals: only when the code part has an even number of quotes.
        t = TRAILING.match(line)
        if t and t.group(1).count('"') % 2 == 0:
            code, space, body = t.groups()
            line = f"{code}{space}///< {escape(body)}"
        out.append(line)
    return "\n".join(out) + "\n"


if __name__ == "__main__":
    with open(sys.argv[1], encoding="utf-8") as f:
        sys.stdout.write(filter_text(f.read()))
