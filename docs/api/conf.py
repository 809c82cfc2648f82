# Sphinx configuration of qpole's Python API reference (Debian's
# python3-sphinx; no extension outside Sphinx itself). autodoc imports the
# package, so build it with the package on PYTHONPATH:
#   PYTHONPATH=build/python /usr/bin/python3 -m sphinx -W -b html docs/api build/docs/api
# (tests/packaging/docs_test.sh does this and checks every public name is in it).
import qpole

project = "qpole"
author = "the qpole authors"
version = release = qpole.__version__
extensions = ["sphinx.ext.autodoc"]
root_doc = "index"
exclude_patterns = ["_build"]
autodoc_member_order = "bysource"
autodoc_typehints = "signature"
autodoc_default_options = {"members": True}
# The docstrings write ``x`` for code; a single-backquoted name is code too.
default_role = "code"
html_theme = "alabaster"
html_static_path: list[str] = []
