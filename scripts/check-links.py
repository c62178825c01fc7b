#!/usr/bin/env python3
"""Fails on a broken relative link in any Markdown file of the repository.

    scripts/check-links.py [FILE.md ...]     (default: every *.md git tracks)

A link [text](target) or [text](target#anchor) whose target is not a URL must name
a file or folder that exists, relative to the file that holds it; an anchor must be
the GitHub slug of a heading of the target file (or of the file itself for
(#anchor)). Links inside code blocks and code spans are not links. Prints each
broken link as FILE:LINE: target (what is wrong) and exits 1 if there is one.
"""

import os
import re
import subprocess
import sys

LINK = re.compile(r"(?<!\!)\[(?:[^\[\]]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")


def prose_lines(text):
    """(line number, line) of the lines outside fenced code, code spans blanked."""
    fence = None
    for number, line in enumerate(text.split("\n"), 1):
        stripped = line.lstrip()
        marker = re.match(r"(```+|~~~+)", stripped)
        if marker:
            if fence is None:
                fence = marker.group(1)[0] * len(marker.group(1))
            elif stripped.startswith(fence):
                fence = None
            continue
        if fence is None:
            yield number, re.sub(r"(`+)(?:(?!\1).)+?\1", "", line)


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    text = re.sub(r"`", "", heading.strip().lower())
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors(path, cache=None):
    if cache is None:
        cache = {}
    if path not in cache:
        seen = {}
        found = set()
        with open(path, encoding="utf-8") as f:
            for _, line in prose_lines(f.read()):
                m = re.match(r"#{1,6}\s+(.*?)\s*#*\s*$", line)
                if m:
                    base = slug(m.group(1))
                    n = seen.get(base, 0)
                    seen[base] = n + 1
                    found.add(base if n == 0 else f"{base}-{n}")
        cache[path] = found
    return cache[path]


def check(path):
    problems = []
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for number, line in prose_lines(text):
        for m in list(LINK.finditer(line)) + list(IMAGE.finditer(line)):
            target = m.group(1)
            if re.match(r"[a-z][a-z0-9+.-]*:", target):
                continue  # a URL (https:, mailto:, …)
            file_part, _, anchor = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
            if not os.path.exists(resolved):
                problems.append(f"{path}:{number}: {target} (no such file: {resolved})")
            elif anchor and resolved.endswith(".md") and anchor not in anchors(resolved):
                problems.append(f"{path}:{number}: {target} (no heading '#{anchor}' in {resolved})")
    return problems


def main(argv):
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    os.chdir(root)
    files = argv or subprocess.run(
        ["git", "ls-files", "--cached", "--others", "--exclude-standard", "*.md"],
        check=True, capture_output=True, text=True,
    ).stdout.split()
    problems = [p for f in files if os.path.exists(f) for p in check(f)]
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(f"links: {len(problems)} broken in {len(files)} Markdown files", file=sys.stderr)
        return 1
    print(f"links: {len(files)} Markdown files, no broken relative link")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
