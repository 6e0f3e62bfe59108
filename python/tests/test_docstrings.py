"""Every public function and class of intent shows an example in its docstring, and every example runs
and prints what it says (doctest), from the repository root, where their data/ paths lead. The Python
reference (`make docs`, Sphinx) renders these docstrings: an example that rots fails here first."""

import doctest

import pytest

import intent
from conftest import SOURCE


def docstring(name):
    return getattr(intent, name).__doc__ or ""


@pytest.mark.parametrize("name", intent.__all__)
def test_the_docstring_has_an_example(name):
    assert ">>>" in docstring(name), f"intent.{name}: the docstring has no example (an Examples section)"


@pytest.mark.parametrize("name", intent.__all__)
def test_the_docstring_examples_run_and_print_what_they_show(name, monkeypatch):
    monkeypatch.chdir(SOURCE)
    test = doctest.DocTestParser().get_doctest(docstring(name), {"intent": intent}, f"intent.{name}", None, 0)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report = []
    runner.run(test, out=report.append)
    assert runner.tries > 0
    assert runner.failures == 0, "".join(report)
