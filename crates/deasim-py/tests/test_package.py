"""The package as users meet it: its stubs, its interruption and crash behaviour."""

import ast
import os
import pathlib
import signal
import subprocess
import sys
import textwrap
import time

import pytest

import deasim
from deasim import _core

PACKAGE = pathlib.Path(__file__).resolve().parents[1] / "python" / "deasim"


def test_the_stubs_cover_the_compiled_module():
    tree = ast.parse((PACKAGE / "_core.pyi").read_text())
    stubbed = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    stubbed |= {t.id for n in tree.body if isinstance(n, ast.AnnAssign) for t in [n.target]}
    public = {n for n in dir(_core) if not n.startswith("_")} | {"__version__"}
    assert public - stubbed == set(), "names of deasim._core without a stub"
    assert stubbed - public - {"_Path"} == set(), "stubs of names deasim._core does not have"
    for cls in ("Simulation", "PlannedStudy", "StudyFolder", "StudyResult"):
        node = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == cls)
        methods = {f.name for f in node.body if isinstance(f, ast.FunctionDef)}
        real = {m for m in dir(getattr(_core, cls)) if not m.startswith("_")} | ({"__len__"} & set(dir(getattr(_core, cls))))
        assert real - methods == set(), f"{cls}: methods without a stub"


def test_the_package_is_typed_and_versioned():
    assert (PACKAGE / "py.typed").exists()
    assert deasim.__version__ == _core.__version__
    assert issubclass(deasim.DeasimError, ValueError)
    for name in deasim.__all__:
        assert getattr(deasim, name).__doc__ or name == "__version__", name


SCRIPT = textwrap.dedent(
    """
    import sys, deasim
    out = sys.argv[1]
    try:
        deasim.run_study("paper", preload="released", duration="1s", out=out, threads=1,
                         resume=len(sys.argv) > 2,
                         progress=lambda d, t: print(d, flush=True))
        print("done", flush=True)
    except KeyboardInterrupt as e:
        print("interrupted:", e, flush=True)
        sys.exit(130)
    """
)


def _start(out, *extra):
    return subprocess.Popen(
        [sys.executable, "-c", SCRIPT, str(out), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def _wait_for_cases(p, n):
    """Reads the child's progress lines until n cases are done."""
    for line in p.stdout:
        if line.strip().isdigit() and int(line) >= n:
            return
    raise AssertionError(f"the run ended before {n} cases: {p.stderr.read()}")


@pytest.mark.parametrize("how", ["SIGINT", "SIGKILL"])
def test_a_stopped_or_killed_run_resumes_to_the_same_bytes(tmp_path, how):
    whole = deasim.run_study("paper", preload="released", duration="1s")
    p = _start(tmp_path / "r")
    _wait_for_cases(p, 5)
    p.send_signal(signal.SIGINT if how == "SIGINT" else signal.SIGKILL)
    out, err = p.communicate(timeout=120)
    if how == "SIGINT":
        assert p.returncode == 130, (out, err)
        assert "interrupted:" in out and "resume=True" in out
    else:
        assert p.returncode == -signal.SIGKILL
    assert not (tmp_path / "r" / "manifest.json").exists()
    saved = len((tmp_path / "r" / "journal.jsonl").read_text().splitlines())
    assert saved >= 5
    p = _start(tmp_path / "r", "resume")
    out, err = p.communicate(timeout=600)
    assert p.returncode == 0 and "done" in out, err
    assert (tmp_path / "r" / "cases.csv").read_bytes() == whole.cases_csv()
    assert (tmp_path / "r" / "manifest.json").exists()


def test_two_processes_on_one_folder_the_second_is_refused(tmp_path):
    p = _start(tmp_path / "r")
    try:
        _wait_for_cases(p, 1)
        with pytest.raises(deasim.DeasimError, match="lock|in use|another"):
            deasim.run_study("paper", preload="released", duration="1s", out=tmp_path / "r", resume=True)
    finally:
        p.kill()
        p.communicate()


def test_a_folder_that_cannot_be_made_is_an_os_error(tmp_path):
    (tmp_path / "file").write_text("not a folder")
    with pytest.raises(OSError, match="file"):
        deasim.run_study({"name": "x", "vary": {"mode": "oat", "voltage": ["1kV"]}}, out=tmp_path / "file" / "r")


def test_a_symlinked_output_folder_is_refused(tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    with pytest.raises(deasim.DeasimError, match="symbolic link"):
        deasim.run_study({"name": "x", "vary": {"mode": "oat", "voltage": ["1kV"]}}, out=tmp_path / "link")
