#!/usr/bin/env python3
"""Checks the relative links of Markdown files: every link or image that is not a URL or
an anchor of the same page must name a file or folder that exists. MkDocs (mkdocs build
--strict) checks the pages under docs/; this checks README.md, which MkDocs does not see.

    python3 tools/check_links.py                 # README.md and docs/**/*.md
    python3 tools/check_links.py FILE.md ...     # those files

Prints one line per broken link (file:line: target) and exits 1 if there is any.
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
# [text](target "title") and ![alt](target); [label]: target reference definitions.
INLINE = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE = re.compile(r"^\s{0,3}\[[^\]]+\]:\s*<?(\S+?)>?(?:\s+.*)?$")
SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.-]*:")


def links(text):
    """(line number, target) of every link outside code blocks and code spans."""
    fenced = False
    for number, line in enumerate(text.splitlines(), 1):
        if re.match(r"^\s*(```|~~~)", line):
            fenced = not fenced
            continue
        if fenced or line.startswith("    "):
            continue
        line = re.sub(r"(`+)(?:(?!\1).)*\1", "", line)  # code spans
        for match in INLINE.finditer(line):
            yield number, match.group(1)
        match = REFERENCE.match(line)
        if match:
            yield number, match.group(1)


def broken(path):
    """(line, target) of each relative link of the file at path whose target is missing."""
    path = pathlib.Path(path)
    out = []
    for number, target in links(path.read_text(encoding="utf-8")):
        if SCHEME.match(target) or target.startswith("#"):
            continue
        name = target.split("#", 1)[0].split("?", 1)[0]
        if not name:
            continue
        if name.startswith("/"):
            out.append((number, target + " (absolute path)"))
        elif not (path.parent / name).exists():
            out.append((number, target))
    return out


def main(argv):
    files = [pathlib.Path(a).resolve() for a in argv] or [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
    bad = 0
    for f in files:
        if not f.is_file():
            print(f"check_links: {f}: no such file", file=sys.stderr)
            return 1
        for number, target in broken(f):
            shown = f.relative_to(ROOT) if f.is_relative_to(ROOT) else f
            print(f"{shown}:{number}: broken link: {target}", file=sys.stderr)
            bad += 1
    if bad:
        print(f"check_links: {bad} broken link(s)", file=sys.stderr)
        return 1
    print(f"check_links: {len(files)} files, no broken relative link")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
