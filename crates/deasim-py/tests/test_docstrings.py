"""Every public function, class, method and property has a numpydoc docstring that
numpydoc's own validator accepts, and every example in a docstring runs."""

from __future__ import annotations

import doctest
import inspect
import re
from typing import Iterator

import pytest

import deasim

numpydoc_validate = pytest.importorskip("numpydoc.validate")

# numpydoc's checks this package does not follow: a See Also and an Examples section
# on every item, an extended summary even for a one-line property, a summary that
# fits one line whatever the name it documents (the rest are kept: every parameter
# documented with its type and nothing else, sections in order, returns described,
# capitalised sentences).
IGNORED = {"SA01", "EX01", "ES01", "SS05", "GL01", "GL02", "GL08", "SS03", "SS06", "PR09", "RT05"}


def public_names() -> Iterator[str]:
    for name in deasim.__all__:
        if name in ("__version__", "CaseSettings"):
            continue
        obj = getattr(deasim, name)
        yield f"deasim.{name}"
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member, value in vars(obj).items():
                if not member.startswith("_") and (callable(value) or isinstance(value, property)):
                    yield f"deasim.{name}.{member}"


# Case keys whose meaning starts with a symbol ("β of …", "k of …"): a capital would
# change the symbol, so numpydoc's "start with a capital letter" does not apply.
SYMBOL_FIRST = {k["name"] for k in deasim.case_keys() if not re.match(r"[a-z]{2,}\b", k["meaning"])}


def _applies(code: str, message: str) -> bool:
    if code in IGNORED:
        return False
    quoted = re.search(r'Parameter "(\w+)"', message)
    return not (code == "PR08" and quoted is not None and quoted.group(1) in SYMBOL_FIRST)


@pytest.mark.parametrize("name", list(public_names()))
def test_numpydoc(name: str) -> None:
    result = numpydoc_validate.validate(name)
    errors = [f"{code}: {message}" for code, message in result["errors"] if _applies(code, message)]
    assert not errors, f"{name}'s docstring:\n" + "\n".join(errors)


def test_every_public_item_is_checked() -> None:
    names = set(public_names())
    assert {"deasim.simulate", "deasim.Study.to_pandas", "deasim.Simulation.save"} <= names
    assert len(names) > 40


def test_case_keys_are_other_parameters() -> None:
    # The generated key list is numpydoc's "Other Parameters", before Raises and
    # Examples, so that help(), IDEs and the API reference read it.
    doc = inspect.getdoc(deasim.simulate) or ""
    sections = [line for i, line in enumerate(doc.splitlines()[:-1]) if set(doc.splitlines()[i + 1]) == {"-"}]
    assert sections == ["Parameters", "Returns", "Other Parameters", "Raises", "Warns", "See Also", "Examples"]
    assert "film_voltage : float or str (V), default 20kV" in doc
    # A meaning that starts with a symbol keeps its case; an ordinary word is capitalised.
    assert "\n    β of a stretch-dependent permittivity" in doc
    assert "\n    Sine, square, triangle" in doc


def test_docstring_examples_run() -> None:
    result = doctest.testmod(deasim, extraglobs={"deasim": deasim}, optionflags=doctest.ELLIPSIS)
    assert result.attempted >= 15
    assert result.failed == 0
