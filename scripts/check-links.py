#!/usr/bin/env python3
"""Fails when a relative link in README.md or docs/*.md does not resolve.

    python3 scripts/check-links.py [FILE.md ...]     (default: README.md docs/*.md)

A link `[text](path)` or `![alt](path)` must name a file or folder of the repository
(relative to the page); a fragment (`path#heading`, `#heading`) must name a heading of
the target page by its GitHub anchor (lower case, punctuation dropped, spaces to
hyphens). Links with a scheme (https:, mailto:) are not checked: the check is offline.
Prints each broken link with its page and line, and exits with 1 if there is one.
"""

import glob
import os
import re
import sys

LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^\s*(```|~~~)")


def lines_outside_code(text):
    """(line number, line) of the page outside fenced code blocks."""
    inside = False
    for number, line in enumerate(text.split("\n"), 1):
        if FENCE.match(line):
            inside = not inside
            continue
        if not inside:
            yield number, line


def anchor(heading):
    """GitHub's anchor of a heading: lower case, markup and punctuation dropped."""
    text = re.sub(r"`([^`]*)`", r"\1", heading)
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", text)
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(path):
    """Every heading anchor of a markdown page (repeated headings get -1, -2, …)."""
    seen, result = {}, set()
    with open(path, encoding="utf-8") as f:
        for _, line in lines_outside_code(f.read()):
            m = HEADING.match(line)
            if m:
                a = anchor(m.group(2))
                n = seen.get(a, 0)
                seen[a] = n + 1
                result.add(a if n == 0 else f"{a}-{n}")
    return result


def broken_links(page):
    """(line, link, why) of every link of `page` that does not resolve."""
    with open(page, encoding="utf-8") as f:
        text = f.read()
    result = []
    for number, line in lines_outside_code(text):
        line = re.sub(r"`[^`]*`", "", line)  # inline code is not a link
        for target in LINK.findall(line):
            if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I):
                continue
            path, _, fragment = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
            if not os.path.exists(resolved):
                result.append((number, target, f"{resolved} does not exist"))
            elif fragment and resolved.endswith(".md") and fragment not in anchors(resolved):
                result.append((number, target, f"{resolved} has no heading #{fragment}"))
    return result


def main(pages):
    failures = [(page, *b) for page in pages for b in broken_links(page)]
    for page, number, target, why in failures:
        print(f"{page}:{number}: broken link {target}: {why}")
    if failures:
        return 1
    print(f"links: {len(pages)} pages, every relative link resolves")
    return 0


if __name__ == "__main__":
    os.chdir(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    sys.exit(main(sys.argv[1:] or ["README.md", *sorted(glob.glob("docs/*.md"))]))
