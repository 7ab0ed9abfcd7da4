"""The README's Python example prints what the README says it prints."""

import contextlib
import io
import pathlib
import re

import pytest

README = pathlib.Path(__file__).resolve().parents[3] / "README.md"


def test_the_readme_python_example_prints_its_stated_output():
    pytest.importorskip("pandas")
    text = README.read_text()
    section = text[text.index("## Python\n") :]
    examples = re.findall(r"```python\n(.*?)```\n\nprints[^\n]*\n\n```text\n(.*?)```", section, re.S)
    assert len(examples) >= 2
    for code, stated in examples:
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(code, "README.md", "exec"), {})
        assert out.getvalue() == stated


def test_every_readme_python_example_with_stated_output_prints_it():
    """A ```python block of the README or the docs whose last lines are comments
    "# …" prints those lines."""
    text = README.read_text() + "".join(p.read_text() for p in sorted((README.parent / "docs").glob("*.md")))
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
