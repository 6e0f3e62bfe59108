# Sphinx configuration of intent's Python reference: `make docs` builds it into build/docs/python from the
# docstrings of the package in build/release/python (its C++ modules' docstrings, each with an example that
# python/tests/test_docstrings.py runs).
import os
import sys

sys.path.insert(0, os.environ.get("INTENT_PYTHONPATH", os.path.join(os.path.dirname(__file__), "../../build/release/python")))

project = "intent"
author = "the intent developers"
extensions = ["sphinx.ext.autodoc", "sphinx.ext.napoleon"]
# pybind11 puts each function's signature on the first line of its docstring.
autodoc_docstring_signature = True
autodoc_member_order = "bysource"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
html_theme = "alabaster"
html_title = "intent: the Python reference"
exclude_patterns = []
