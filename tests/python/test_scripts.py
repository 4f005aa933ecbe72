"""tools/format.sh on a scratch git repository: --check lists a file that clang-format
would change and exits 1; without --check it formats the file, and --check then passes.
tools/install-deps.sh refuses an unknown option."""

import shutil
import subprocess

import pytest

from conftest import SOURCE, scratch


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


@pytest.mark.skipif(shutil.which("clang-format-14") is None or shutil.which("git") is None,
                    reason="clang-format-14 (tools/install-deps.sh --tests) and git")
def test_format_check_lists_unformatted_files_and_format_fixes_them():
    repo = scratch("format_repo")
    (repo / "tools").mkdir()
    shutil.copy(SOURCE / "tools" / "format.sh", repo / "tools" / "format.sh")
    shutil.copy(SOURCE / ".clang-format", repo / ".clang-format")
    (repo / "good.cpp").write_text("int f(int x) { return x + 1; }\n")
    (repo / "bad.hpp").write_text("int   g( int x ){\nreturn x*2;}\n")
    (repo / "notes.txt").write_text("int   not_code ;\n")
    assert run(["git", "init", "-q"], cwd=repo).returncode == 0
    assert run(["git", "add", "."], cwd=repo).returncode == 0

    r = run(["bash", "tools/format.sh", "--check"], cwd=repo)
    assert r.returncode == 1
    assert "1 of 2 files are not formatted" in r.stderr, r.stderr
    assert "  bad.hpp" in r.stderr.splitlines()
    assert "good.cpp" not in r.stderr
    assert (repo / "bad.hpp").read_text() == "int   g( int x ){\nreturn x*2;}\n"  # --check changes nothing

    r = run(["bash", "tools/format.sh"], cwd=repo)
    assert r.returncode == 0, r.stderr
    assert (repo / "bad.hpp").read_text() == "int g(int x) { return x * 2; }\n"
    assert (repo / "notes.txt").read_text() == "int   not_code ;\n"
    r = run(["bash", "tools/format.sh", "--check"], cwd=repo)
    assert r.returncode == 0, r.stderr
    assert "2 files formatted" in r.stdout


def test_format_and_install_deps_refuse_unknown_options():
    for script in ("format.sh", "install-deps.sh"):
        r = run(["bash", str(SOURCE / "tools" / script), "--no-such-option"])
        assert r.returncode == 1
        assert "unknown option '--no-such-option'" in r.stderr


def test_cmake_install_puts_the_command_and_the_module_under_the_prefix():
    import os
    import sys
    build = os.environ.get("STAPLES_PYTHONPATH")
    if not build or shutil.which("cmake") is None:
        pytest.skip("needs the build tree (ctest sets STAPLES_PYTHONPATH) and cmake")
    build = os.path.dirname(build)
    prefix = scratch("install_prefix")
    r = run(["cmake", "--install", build, "--prefix", str(prefix)])
    assert r.returncode == 0, r.stdout + r.stderr
    staples = prefix / "bin" / "staples"
    assert os.access(staples, os.X_OK)
    r = run([str(staples), "--version"])
    assert r.returncode == 0 and r.stdout.startswith("staples "), r.stdout + r.stderr
    site = prefix / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages"
    assert (site / "staples" / "__init__.py").is_file()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(site)
    r = run([sys.executable, "-c", "import staples; print(staples.__file__)"], env=env, cwd=prefix)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == str(site / "staples" / "__init__.py")
