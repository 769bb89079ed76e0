#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""The longest top-level function definitions of C++ files (signature line to closing brace), longest
first: scripts/function_lengths.py src/vulkan/*.cpp src/vulkan/*.h  (TOP=N lines, default 10)."""
import re, sys
res = []
for path in sys.argv[1:]:
    lines = open(path).read().split('\n')
    depth = 0; start = None; name = None; ns_depth = 0
    for i, raw in enumerate(lines):
        line = re.sub(r'//.*', '', raw)
        line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
        line = re.sub(r"'(\\.|[^'\\])*'", "''", line)
        if depth == ns_depth and start is None and re.match(r'^[A-Za-z_].*\(', raw) and not re.match(r'^(namespace|struct|class|enum|union|#|typedef|using)\b', raw):
            start = i; name = raw.strip()[:90]
        if re.match(r'^(namespace)\b', raw) and '{' in line:
            ns_depth += 1; depth += 1; continue
        for c in line:
            if c == '{': depth += 1
            elif c == '}':
                depth -= 1
                if depth == ns_depth - 1 and ns_depth > 0 and start is None: ns_depth -= 1
        if start is not None and depth == ns_depth and ('}' in line or line.rstrip().endswith(';')):
            if '{' in ''.join(lines[start:i+1]):
                res.append((i - start + 1, path, start + 1, name))
            start = None
res.sort(reverse=True)
n = int(__import__('os').environ.get('TOP', '10'))
for r in res[:n]: print('%4d %s:%d %s' % r)
