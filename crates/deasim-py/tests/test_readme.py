"""The Python examples of the README and the manual print what they say they print."""

import contextlib
import io
import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[3] / "README.md"
PAGES = [README, *sorted((README.parent / "docs").rglob("*.md"))]


def test_every_python_example_with_its_output_prints_it():
    """A ```python block followed (after an optional "prints …" line) by a ```text
    block prints that text, in the README and on every page of the manual."""
    pytest.importorskip("pandas")
    checked = {}
    for page in PAGES:
        pattern = r"```python\n(.*?)```\n\n(?:prints[^\n]*\n\n)?```text\n(.*?)```"
        for code, stated in re.findall(pattern, page.read_text(), re.S):
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                exec(compile(code, str(page), "exec"), {})
            assert out.getvalue() == stated, page.name
            checked[page.name] = checked.get(page.name, 0) + 1
    assert checked.get("README.md", 0) >= 1 and checked.get("python.md", 0) >= 2, checked


def test_every_readme_python_example_with_stated_output_prints_it():
    """A ```python block of the README or the docs whose last lines are comments
    "# …" prints those lines."""
    text = "".join(p.read_text() for p in PAGES)
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    checked = 0
    for code in blocks:
        lines = code.rstrip("\n").split("\n")
        stated = []
        while lines and lines[-1].startswith("# "):
            stated.insert(0, lines.pop()[2:])
        if not stated:
            continue
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile("\n".join(lines), "README.md", "exec"), {})
        assert out.getvalue().splitlines() == stated
        checked += 1
    assert checked >= 1
