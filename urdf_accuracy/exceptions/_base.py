"""The base classes: every error on bad input is a UrdfAccuracyError; file errors a FileProblem."""

from __future__ import annotations

from collections.abc import Iterable


def _listing(values: Iterable[str], limit: int = 40) -> str:
    values = list(values)
    shown = ", ".join(values[:limit])
    if len(values) > limit:
        shown += f", ... ({len(values) - limit} more)"
    return shown


def _suggestion(name: str, valid: Iterable[str]) -> str:
    import difflib  # (here: a refusal is rare, a start is every time)

    close = difflib.get_close_matches(name, list(valid), n=3, cutoff=0.6)
    return f" Did you mean {' or '.join(repr(c) for c in close)}?" if close else ""


class UrdfAccuracyError(Exception):
    """Base class of every error raised by urdf_accuracy on bad input."""


class FileProblem(UrdfAccuracyError):
    """A file that cannot be read or written as asked; the base of the file errors.

    Attributes:
        path: The file.
        reason: What is wrong with it.
    """

    def __init__(self, path: str, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")
