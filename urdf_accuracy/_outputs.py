"""Output files: check them before a long run, and never replace a file the user made.

A file may be replaced only where urdf_accuracy wrote it: PNG figures carry the text chunk
``Software: urdf_accuracy``; JSON results a top-level ``"generator": "urdf_accuracy"``; CSV
and HTML files a first line or a ``<meta name="generator">`` naming urdf_accuracy.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path

from .exceptions import OutputFileError

GENERATOR = "urdf_accuracy"
#: ``savefig(..., metadata=PNG_METADATA)`` marks a PNG as ours.
PNG_METADATA = {"Software": GENERATOR}
#: The first line of the CSV files we write.
CSV_MARK = f"# written by {GENERATOR}"
#: A tag in the head of the HTML pages we write.
HTML_MARK = f'<meta name="generator" content="{GENERATOR}">'


def is_ours(path: Path) -> bool:
    """Whether an existing file was written by urdf_accuracy."""
    suffix = path.suffix.lower()
    try:
        if suffix == ".png":
            from PIL import Image

            with Image.open(path) as image:
                return str(image.info.get("Software", "")).startswith(GENERATOR)
        head = path.read_bytes()[:4096].decode("utf-8", errors="replace")
        if suffix == ".json":
            content = json.loads(path.read_text(encoding="utf-8"))
            return isinstance(content, dict) and content.get("generator") == GENERATOR
        if suffix == ".csv":
            return head.startswith(CSV_MARK)
        if suffix in (".svg", ".pdf"):  # matplotlib's Creator metadata
            return GENERATOR in path.read_bytes()[:65536].decode("latin-1")
        if suffix in (".html", ".htm"):
            return HTML_MARK in head or 'name="generator" content="urdf_accuracy' in head
    except (OSError, ValueError):
        return False
    return False


def check_output(
    path: str | os.PathLike, suffixes: Sequence[str], option: str, inputs: Sequence[object] = ()
) -> Path:
    """Check an output file before any work is done.

    Args:
        path: The file to write.
        suffixes: Valid endings, e.g. ``(".png",)``.
        option: The option that named it (for messages), e.g. ``"--plot"``.
        inputs: Files the user gave as inputs: never an output.

    Returns:
        The path.

    Raises:
        OutputFileError: A wrong ending, a missing folder, a folder in its place, one of the
            inputs, or an existing file that urdf_accuracy did not write.
    """
    path = Path(path)
    if path.suffix.lower() not in suffixes:
        raise OutputFileError(str(path), f"{option} must end in {' or '.join(suffixes)}")
    if not path.parent.is_dir():
        raise OutputFileError(str(path), f"{option}: folder {path.parent} does not exist")
    if path.is_dir():
        raise OutputFileError(str(path), f"{option}: is a folder; give a file name")
    for given in inputs:
        if given and path.exists() and Path(given).exists() and path.samefile(given):
            raise OutputFileError(str(path), f"{option} is one of the inputs; not replacing it")
    if path.exists() and not is_ours(path):
        raise OutputFileError(
            str(path),
            f"{option}: exists and was not written by urdf-accuracy; not replacing it: choose "
            "another name or remove it",
        )
    return path


def check_output_folder(path: str | os.PathLike, option: str, page: str) -> Path:
    """Check a folder for a report: it may exist (a file inside is checked as above).

    Raises:
        OutputFileError: The path is a file, its parent does not exist, or the page inside it
            exists and was not written by urdf_accuracy.
    """
    path = Path(path)
    if path.exists() and not path.is_dir():
        raise OutputFileError(str(path), f"{option}: is a file; give a folder for the report")
    if not path.exists() and not path.parent.is_dir():
        raise OutputFileError(str(path), f"{option}: folder {path.parent} does not exist")
    target = path / page
    if target.exists() and not is_ours(target):
        raise OutputFileError(
            str(target),
            f"{option}: exists and was not written by urdf-accuracy; not replacing "
            "it: choose another folder",
        )
    return path


def pyplot():
    """Matplotlib's pyplot on the Agg backend (no screen needed), imported on first use.

    Raises:
        ImportError: matplotlib is missing, with how to install it.
    """
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - matplotlib is a dependency
        raise ImportError("figures need matplotlib: pip install matplotlib") from exc
    return plt


def save_figure(figure, path: str | os.PathLike, dpi: int = 110) -> None:
    """Save a matplotlib figure marked as ours (PNG text chunk, SVG/PDF Creator) and close it."""
    marked = PNG_METADATA if Path(path).suffix.lower() == ".png" else {"Creator": GENERATOR}
    figure.tight_layout()
    figure.savefig(path, dpi=dpi, metadata=marked)
    pyplot().close(figure)
