#!/usr/bin/env python3
"""Fails when a relative link of a tracked Markdown file points nowhere.

Checks every [text](target) outside code blocks: the file or folder must
exist, and a #fragment into a Markdown file must name one of its headings
(GitHub's anchors: lower case, punctuation dropped, spaces as hyphens, -1,
-2 ... for repeats). Links with a scheme (https:, mailto:) are not fetched.
.ci/run runs it after the format check; about 0.3 s of CPU (21 files).

Usage: .ci/check_links.py [FILE.md ...]   (default: every tracked *.md; exit 1 on a broken link)
"""
import os
import re
import subprocess
import sys

REPO = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))


def slug(heading):
    heading = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading.replace("`", ""))
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def anchors(path):
    found, seen, in_code = set(), {}, False
    for line in open(path, encoding="utf-8"):
        if line.startswith("```"):
            in_code = not in_code
        m = None if in_code else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if m:
            s = slug(m.group(1))
            n = seen.get(s, 0)
            seen[s] = n + 1
            found.add(s if n == 0 else f"{s}-{n}")
    return found


def main():
    files = sys.argv[1:] or subprocess.check_output(["git", "ls-files", "*.md"], cwd=REPO, text=True).split()
    broken = []
    for f in files:
        text = re.sub(r"```.*?```", "", open(os.path.join(REPO, f), encoding="utf-8").read(), flags=re.S)
        for m in re.finditer(r"\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)", text):
            link = m.group(1)
            if re.match(r"^[a-z][a-z0-9+.-]*:", link):
                continue
            path, _, fragment = link.partition("#")
            target = os.path.normpath(os.path.join(REPO, os.path.dirname(f), path)) if path else os.path.join(REPO, f)
            if not os.path.exists(target):
                broken.append(f"{f}: {link}: no such file")
            elif fragment and target.endswith(".md") and fragment not in anchors(target):
                broken.append(f"{f}: {link}: no heading with that anchor")
    for b in broken:
        print(f"check_links: error: {b}")
    print(f"check_links: {len(broken)} broken link(s) in {len(files)} file(s)")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
