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
    code = re.search(r"```python\n(.*?)```", section, re.S).group(1)
    stated = re.search(r"prints[^\n]*\n\n```text\n(.*?)```", section, re.S).group(1)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, "README.md", "exec"), {})
    assert out.getvalue() == stated
