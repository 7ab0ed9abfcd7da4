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
