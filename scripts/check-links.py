#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Checks that every relative link and image in the repository's Markdown files resolves to a
file or folder of the repository, and that no file refers to the founding documents by their
old names (they live in docs/ now).  Prints one line per broken link; exit status 1 if any.

Usage: scripts/check-links.py [REPO_ROOT]   (default: the folder above this script)
"""
import pathlib
import re
import subprocess
import sys

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
OLD = re.compile(r"\b(DESIGN|STYLE|REFERENCES)\.md\b|\.\./shared\b")


def tracked(root):
    """The repository's files (git's list; without git, the tree minus build folders)."""
    try:
        out = subprocess.run(["git", "-C", str(root), "ls-files", "--cached", "--others",
                              "--exclude-standard"], check=True, capture_output=True, text=True)
        return [root / p for p in out.stdout.splitlines()]
    except (OSError, subprocess.CalledProcessError):
        skip = {".git", "build", "build-asan", "build-fuzz"}
        return [p for p in root.rglob("*")
                if not any(part in skip or part.startswith("build") for part in p.relative_to(root).parts)]


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent.parent)
    root = root.resolve()
    bad = 0
    for path in tracked(root):
        if not path.is_file():
            continue
        rel = path.relative_to(root)
        if path.suffix == ".md":
            text = path.read_text(encoding="utf-8")
            in_code = False
            for n, line in enumerate(text.splitlines(), 1):
                if line.lstrip().startswith("```"):
                    in_code = not in_code
                if in_code:
                    continue
                for target in LINK.findall(line):
                    if re.match(r"^[a-z]+:", target) or target.startswith("#"):
                        continue  # external or an anchor in the same page
                    file_part = target.split("#", 1)[0]
                    if not (path.parent / file_part).exists():
                        print(f"{rel}:{n}: broken link {target}")
                        bad += 1
        if rel.name == "check-links.py" or path.suffix in (".png", ".exr", ".spv"):
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        for n, line in enumerate(text.splitlines(), 1):
            if OLD.search(line):
                print(f"{rel}:{n}: refers to a document the repository lacks: {line.strip()[:80]}")
                bad += 1
    if bad:
        print(f"check-links: {bad} problem(s)")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
