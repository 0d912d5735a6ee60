"""Sphinx extension: docstrings that are not valid reStructuredText are shown verbatim.

The project's docstrings are written for ``help()`` (plain text with formulas such as
``|zeta_i* - zeta*|`` and aligned continuation lines), some in the numpydoc layout. Each
docstring is parsed with docutils after numpydoc has turned its sections into reST; when
docutils reports any problem, the docstring as written becomes a literal block, so that the
API reference shows it exactly instead of failing the build (warnings are errors) or mangling
it.
"""

from __future__ import annotations

import io
import re

import docutils.core
import docutils.utils
from sphinx.util.inspect import getdoc

_SPHINX_ROLE = re.compile(r":(?:\w+:)?\w+:`")
_SPHINX_DIRECTIVE = re.compile(
    r"^(\s*)\.\. (?:autosummary|seealso|versionadded|deprecated)::", re.M
)


def is_clean_rest(text: str) -> bool:
    """Whether docutils parses ``text`` without a message (Sphinx roles count as valid)."""
    stream = io.StringIO()
    settings = {"report_level": docutils.utils.Reporter.INFO_LEVEL + 1, "halt_level": 5,
                "warning_stream": stream, "file_insertion_enabled": False, "raw_enabled": False}
    text = _SPHINX_DIRECTIVE.sub(r"\1.. note::", _SPHINX_ROLE.sub("`", text))
    docutils.core.publish_doctree(text, settings_overrides=settings)
    return not stream.getvalue()


def _process(app, what, name, obj, options, lines: list[str]) -> None:
    if lines and not is_clean_rest("\n".join(lines)):
        original = (getdoc(obj) or "\n".join(lines)).expandtabs().splitlines()
        lines[:] = ["::", "", *("    " + line if line.strip() else "" for line in original), ""]


def setup(app):
    """Run after numpydoc's docstring processing (priority 600 > its 500)."""
    app.connect("autodoc-process-docstring", _process, priority=600)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
