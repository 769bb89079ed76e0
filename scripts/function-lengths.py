#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Lengths of the C++ function bodies in the given files or folders, longest first.

usage: scripts/function-lengths.py [--max N] [--top K] PATH...
Counts lines from a function's signature to its closing brace (lambdas count with the function
that holds them).  A brace scanner, not a parser: comments, string and character literals
(raw strings included) are blanked first; a '{' opens a function when the text before it, since
the last ';', '{' or '}', ends in a parameter list (with const, noexcept, override, a trailing
return type or a constructor's initialiser list) and the enclosing scope is a namespace or a
class.  Exit status 1 when --max is given and some function is longer.
"""
import argparse
import os
import re
import sys

EXTS = (".h", ".hpp", ".cpp", ".cc", ".cxx", ".inl")


def blank(text):
    """Comments and literals replaced by spaces (newlines kept, so line numbers hold)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "R" and i + 1 < n and text[i + 1] == '"' and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == "_")):
            m = re.match(r'R"([^(\s]*)\(', text[i:])
            if not m:
                out.append(c)
                i += 1
                continue
            end = text.find(")" + m.group(1) + '"', i)
            j = n if end < 0 else end + len(m.group(1)) + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c in "\"'":
            if c == "'" and i > 0 and text[i - 1].isalnum():  # digit separator 1'000
                out.append(" ")
                i += 1
                continue
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "#" and (i == 0 or text[i - 1] == "\n"):  # preprocessor line (with continuations)
            j = i
            while True:
                k = text.find("\n", j)
                if k < 0:
                    k = n
                    break
                if text[k - 1] != "\\":
                    break
                j = k + 1
            out.append(re.sub(r"[^\n]", " ", text[i:k]))
            i = k
        else:
            out.append(c)
            i += 1
    return "".join(out)


FUNC_TAIL = re.compile(r"\)\s*(const|noexcept(\s*\([^)]*\))?|override|final|mutable|&|&&|\s)*"
                       r"(->\s*[\w:<>,\s\*&]+)?\s*$", re.S)
CTOR_INIT = re.compile(r"\)\s*(noexcept\s*)?:\s*[\w:]+\s*[\({]", re.S)


def functions(path):
    text = blank(open(path, encoding="utf-8", errors="replace").read())
    stack = []  # (kind, start offset, name)
    found = []
    last = 0  # offset after the last ; { }
    for i, c in enumerate(text):
        if c == "{":
            head = text[last:i]
            enclosing = stack[-1][0] if stack else "ns"
            kind = "other"
            if enclosing in ("ns", "class"):
                if re.search(r"\bnamespace\b|extern\s*$", head):
                    kind = "ns"
                elif re.search(r"\b(struct|class|union|enum)\b[^()]*$", head):
                    kind = "class"
                elif "(" in head and (FUNC_TAIL.search(head) or CTOR_INIT.search(head)) and not re.search(r"=\s*$", head):
                    kind = "func"
            if kind == "func":
                start = last + len(head) - len(head.lstrip())
                name = re.sub(r"\s+", " ", head.strip().split("(")[0])[-60:]
                stack.append(("func", start, name))
            else:
                stack.append((kind, i, ""))
            last = i + 1
        elif c == "}":
            if stack:
                kind, start, name = stack.pop()
                if kind == "func":
                    l0 = text.count("\n", 0, start) + 1
                    l1 = text.count("\n", 0, i) + 1
                    found.append((l1 - l0 + 1, path, l0, name))
            last = i + 1
        elif c == ";":
            last = i + 1
        # a constructor's member initialiser braces (x_{v}) inside the head: keep scanning
        if c == "{" and stack and stack[-1][0] == "other" and len(stack) >= 2 and stack[-2][0] in ("ns", "class"):
            pass
    return found


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max", type=int, default=0)
    ap.add_argument("--top", type=int, default=10)
    ap.add_argument("paths", nargs="+")
    a = ap.parse_args()
    files = []
    for p in a.paths:
        if os.path.isdir(p):
            for root, _, names in os.walk(p):
                files += [os.path.join(root, f) for f in names if f.endswith(EXTS)]
        else:
            files.append(p)
    allf = sorted((f for path in sorted(files) for f in functions(path)), reverse=True)
    for n, path, line, name in allf[: a.top]:
        print(f"{n:5d}  {path}:{line}  {name}")
    if a.max:
        over = [f for f in allf if f[0] > a.max]
        if over:
            print(f"{len(over)} function(s) over {a.max} lines", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
