"""Errors in scene files, located at the line of the offending key.

tomllib reports syntax errors with a line number; semantic errors (an unknown output, a bad
range) are raised with the key's path in the parsed document, and :func:`locate` finds that
key's line in the source text.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

KeyPath = tuple[str | int, ...]

_HEADER = re.compile(r"^\s*(\[\[?)\s*([^\]]+?)\s*\]\]?\s*(#.*)?$")
_PART = r"""(?:[A-Za-z0-9_-]+|"[^"]*"|'[^']*')"""
_KEY = re.compile(rf"^\s*({_PART}(?:\s*\.\s*{_PART})*)\s*=")


class SceneError(ValueError):
    """A bad scene file: ``str()`` is "FILE:LINE: key KEY: MESSAGE" (parts known so far)."""

    def __init__(self, message: str, *, key: KeyPath = (), line: int | None = None,
                 source: str = "<scene>") -> None:
        self.message, self.key, self.line, self.source = message, tuple(key), line, source
        super().__init__(self._text())

    def _text(self) -> str:
        where = self.source if self.line is None else f"{self.source}:{self.line}"
        key = f" key {format_key(self.key)}:" if self.key else ""
        return f"{where}:{key} {self.message}"

    def located(self, text: str, source: str) -> SceneError:
        """This error with its line found in the scene's source ``text`` (if not known yet)."""
        line = self.line if self.line is not None else locate(text, self.key)
        return SceneError(self.message, key=self.key, line=line, source=source)


def format_key(key: Sequence[str | int]) -> str:
    """('sweep', 1, 'range') -> 'sweep[2].range' (array entries numbered from 1)."""
    text = ""
    for part in key:
        text += f"[{part + 1}]" if isinstance(part, int) else (f".{part}" if text else part)
    return text


def _split_dotted(text: str) -> tuple[str, ...]:
    parts = re.findall(r'"[^"]*"|\'[^\']*\'|[A-Za-z0-9_-]+', text)
    return tuple(p[1:-1] if p[0] in "\"'" else p for p in parts)


def locate(text: str, key: Sequence[str | int]) -> int | None:
    """The line (from 1) defining ``key`` in a TOML text, or of its closest enclosing key."""
    key = tuple(key)
    table: KeyPath = ()
    counts: dict[KeyPath, int] = {}
    best: tuple[int, int] | None = None  # (depth matched, line)

    def consider(path: KeyPath, line: int) -> None:
        nonlocal best
        if path and key[: len(path)] == path and (best is None or len(path) > best[0]):
            best = (len(path), line)

    for number, line in enumerate(text.splitlines(), start=1):
        header = _HEADER.match(line)
        if header:
            name = _split_dotted(header.group(2))
            if header.group(1) == "[[":
                counts[name] = counts.get(name, -1) + 1
                table = (*name, counts[name])
            else:
                table = name
            consider(table, number)
            continue
        match = _KEY.match(line)
        if match:
            consider((*table, *_split_dotted(match.group(1))), number)
    return None if best is None else best[1]
