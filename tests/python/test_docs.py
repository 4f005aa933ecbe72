"""The documentation's links: tools/check_links.py finds a relative link to a missing file
(and passes README.md and docs/ as they are), and MkDocs builds docs/ with --strict
(where the project's venv has mkdocs)."""

import subprocess
import sys

import pytest

from conftest import SOURCE, scratch

CHECK = [sys.executable, str(SOURCE / "tools" / "check_links.py")]


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


def test_a_link_to_a_missing_file_fails():
    d = scratch("docs_missing")
    (d / "there.md").write_text("# there\n")
    (d / "pic.png").write_bytes(b"")
    page = d / "page.md"
    page.write_text(
        "See [there](there.md#there), ![pic](pic.png), [web](https://example.org) and [top](#top).\n"
        "`[code](not/a/link.md)`\n"
        "```\n[fenced](not/either.md)\n```\n"
        "Then [gone](sub/gone.md) and\n"
        "[ref]: missing.txt\n")
    r = run(CHECK + [str(page)])
    assert r.returncode == 1
    lines = r.stderr.splitlines()
    assert any(l.endswith("page.md:6: broken link: sub/gone.md") for l in lines), r.stderr
    assert any(l.endswith("page.md:7: broken link: missing.txt") for l in lines), r.stderr
    assert "check_links: 2 broken link(s)" in r.stderr
    assert not any("there.md" in l or "pic.png" in l or "not/" in l for l in lines), r.stderr


def test_good_links_pass():
    d = scratch("docs_good")
    (d / "a.md").write_text("# a\n[b](b.md) [dir](.)\n")
    (d / "b.md").write_text("# b\n[a](a.md#a)\n")
    r = run(CHECK + [str(d / "a.md"), str(d / "b.md")])
    assert r.returncode == 0, r.stderr
    assert "2 files, no broken relative link" in r.stdout


def test_readme_and_docs_have_no_broken_link():
    r = run(CHECK, cwd=SOURCE)
    assert r.returncode == 0, r.stderr


def test_mkdocs_strict_build():
    pytest.importorskip("mkdocs", reason="mkdocs is in the project's venv (tools/setup-python.sh)")
    site = scratch("docs_site")
    r = run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(site)], cwd=SOURCE)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (site / "index.html").is_file()
