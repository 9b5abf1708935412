"""An mkdocs hook: the Sphinx roles of the docstrings (``:func:`name```) shown as code.

The docstrings name other objects with Sphinx's cross-reference roles (``:func:``,
``:class:``, ``:mod:`` ...), which Markdown leaves as text: ``:func:<code>eigen</code>``. This
hook drops the role and, as Sphinx does for a leading ``~``, keeps only the last component of
the name. Nothing else of the page changes.
"""

from __future__ import annotations

import re
from typing import Any

_ROLES = r":(?:func|class|mod|meth|data|attr|obj|exc|const|py:\w+):"
_RENDERED = re.compile(_ROLES + r"<code>(~?)([^<]*)</code>")
_RAW = re.compile(_ROLES + r"`(~?)([^`]*)`")


def _name(match: re.Match[str]) -> str:
    tilde, name = match.groups()
    return name.rsplit(".", 1)[-1] if tilde else name


def on_page_content(html: str, **kwargs: Any) -> str:
    """Replace every role by its target in ``<code>`` (mkdocs ``on_page_content`` event)."""
    html = _RENDERED.sub(lambda m: f"<code>{_name(m)}</code>", html)
    return _RAW.sub(_name, html)
