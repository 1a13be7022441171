"""Provenance: what made a file, recorded in it; a file made for another machine refused.

Every JSON document the package writes (results, ``--json`` outputs) and every errors file
carries ``"schema_version"`` (:data:`SCHEMA_VERSION`, the version of the schemas in
``docs/schema/``) and ``"provenance"`` (:func:`record`)::

    {"version": "0.2.0", "date": "2026-12-21T17:00:00+00:00",
     "command": "urdf-accuracy map robots/vmc_3axis.urdf --target 20um --out r.json",
     "inputs": [{"path": "robots/vmc_3axis.urdf", "sha256": "..."}],
     "xacro_args": {"z_travel": "0.3"},
     "machine": {"name": "vmc_3axis", "fingerprint": "<sha256>", "model": {...}}}

``machine.model`` is the canonical description of :func:`urdf_accuracy._fingerprint.machine_model`
(joint tree, placements, axes, limits, error parameters) and ``fingerprint`` its SHA-256, so
whitespace or comments in the URDF do not change it. :func:`check_machine` compares a file's
machine with the one it is used with and refuses it (:class:`MachineMismatchError`, one line
naming the first difference) unless forced (``--force``: a :class:`MachineMismatchWarning`).

The command line sets the context once per run (:func:`begin_command`, from ``cli.main``; the
machine from ``machine_from_args``); from Python, the command is the interpreter's ``sys.argv``
and the machine is given to :func:`record` where the writer knows it (a mapping result carries
its machine's :func:`machine_record` and :func:`machine_files` from ``map_accuracy`` on).
"""

from __future__ import annotations

import json
import os
import sys
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path

from ._fingerprint import fingerprint, machine_model, model_difference
from ._version import __version__
from .exceptions import MachineMismatchError, MachineMismatchWarning

__all__ = [
    "SCHEMA_VERSION",
    "begin_command",
    "check_machine",
    "end_command",
    "layouts_provenance_section",
    "machine_files",
    "machine_record",
    "note_machine",
    "one_line_comment",
    "provenance_section",
    "record",
    "sha256_file",
    "stamp",
    "stamp_json_text",
]

#: The version of the JSON documents' schemas (``docs/schema/*.schema.json``).
SCHEMA_VERSION = 1
#: Options of the command line that name files it writes (never hashed as inputs).
OUTPUT_OPTIONS = frozenset({"out", "plot", "csv", "html", "plot_3d", "plot3d", "save"})
#: Keys reserved in an errors file for what made it (not parameter names).
RESERVED_KEYS = ("schema_version", "provenance", "generator")

_CONTEXT: dict[str, object] = {}
# (hashlib, shlex and datetime are imported where a record is made: a command that writes
# nothing does not load them)


def begin_command(argv: Sequence[str], args: object = None) -> None:
    """Record the command line that runs (called by ``urdf_accuracy.cli.main``).

    Args:
        argv: The arguments after the program name.
        args: The parsed arguments: their existing files (not the outputs) are the inputs;
            ``xacro_arg`` the xacro arguments; ``force`` whether a file made for another
            machine model may be used.
    """
    _CONTEXT.clear()
    _CONTEXT["argv"] = ["urdf-accuracy", *argv]
    values = {} if args is None else dict(vars(args))
    _CONTEXT["force"] = bool(values.get("force", False))
    inputs: list[str] = []
    for dest, value in values.items():
        if dest in OUTPUT_OPTIONS or dest == "func":
            continue
        for item in value if isinstance(value, (list, tuple)) else [value]:
            if not isinstance(item, str):
                continue
            parts = (item.partition("=")[2], item.rpartition(":")[0], item.rpartition(":")[2])
            for candidate in (item, *parts):
                if candidate and Path(candidate).is_file() and candidate not in inputs:
                    inputs.append(candidate)
    _CONTEXT["inputs"] = inputs
    pairs = values.get("xacro_arg") or []
    _CONTEXT["xacro_args"] = {
        k.strip(): v.strip() for k, _, v in (str(p).partition("=") for p in pairs)
    }


def end_command() -> None:
    """Forget the command line's context (the run is over)."""
    _CONTEXT.clear()


def forced() -> bool:
    """Whether the command line asked for ``--force``."""
    return bool(_CONTEXT.get("force", False))


def note_machine(machine) -> None:
    """Record the machine the command runs on (its files become inputs too)."""
    _CONTEXT["machine"] = machine


def one_line_comment(text: str) -> str:
    """A comment's text on one line (line breaks and control characters as escapes)."""
    return "".join(repr(c)[1:-1] if ord(c) < 32 or 127 <= ord(c) < 160 else c for c in text)


def sha256_file(path: str | os.PathLike) -> str:
    """The SHA-256 (hex) of a file's bytes."""
    import hashlib

    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _shown_path(path: str | os.PathLike) -> str:
    """A path as given, or relative to the working folder when it lies inside it."""
    path = Path(path)
    if not path.is_absolute():
        return path.as_posix()
    try:
        return path.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return path.as_posix()


def machine_files(machine) -> list[str]:
    """The files a machine was read from that exist: URDF, sidecar, measured tables."""
    files = [getattr(machine, "path", None), getattr(machine, "sidecar", None)]
    for table in (getattr(machine, "tables", None) or {}).values():
        files += list(getattr(table, "paths", ()) or [getattr(table, "path", None)])
    return [str(f) for f in files if f is not None and Path(f).is_file()]


def machine_record(machine) -> dict[str, object]:
    """``{"name", "fingerprint", "model"}`` of a machine (see :func:`machine_model`)."""
    model = machine_model(machine)
    return {"name": model["name"], "fingerprint": fingerprint(model), "model": model}


def record(
    machine=None,
    inputs: Sequence[str | os.PathLike] = (),
    recorded_machine: Mapping[str, object] | None = None,
) -> dict[str, object]:
    """What makes a file now: version, UTC date, command, inputs with SHA-256, xacro args.

    Args:
        machine: The machine the file is about (default: the command line's, if any).
        inputs: Further input files (beside the command line's and the machine's own).
        recorded_machine: The :func:`machine_record` of the file's machine, made earlier (a
            mapping result's); it is recorded instead of ``machine``'s.

    Returns:
        The JSON-ready provenance (no None values, so that TOML holds it too).
    """
    import shlex
    from datetime import datetime, timezone

    machine = machine if machine is not None else _CONTEXT.get("machine")
    argv = _CONTEXT.get("argv") or [Path(sys.executable).name, *sys.argv]
    command = shlex.join(argv)  # type: ignore[arg-type]
    seen: dict[str, str] = {}
    given = [
        *(_CONTEXT.get("inputs") or []),
        *(machine_files(machine) if machine else []),
        *inputs,
    ]
    for path in given:
        try:
            key = str(Path(path).resolve())
        except OSError:  # pragma: no cover
            continue
        if key not in seen and Path(path).is_file():
            seen[key] = _shown_path(path)
    out: dict[str, object] = {
        "version": __version__,
        "date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "command": str(command),
        "inputs": [{"path": shown, "sha256": sha256_file(key)} for key, shown in seen.items()],
        "xacro_args": dict(_CONTEXT.get("xacro_args") or {}),
    }
    if recorded_machine is not None:
        out["machine"] = dict(recorded_machine)
    elif machine is not None:
        out["machine"] = machine_record(machine)
    return out


def stamp(
    document: object,
    machine=None,
    inputs: Sequence[str | os.PathLike] = (),
    recorded_machine: Mapping[str, object] | None = None,
) -> object:
    """A JSON document with ``schema_version`` (first) and ``provenance`` (last) added.

    A document that is not a mapping, or already has both, is returned as it is; the
    provenance is :func:`record`'s of ``machine``, ``inputs`` and ``recorded_machine``.
    """
    if not isinstance(document, Mapping):
        return document
    out: dict[str, object] = {}
    if "generator" in document:
        out["generator"] = document["generator"]
    out["schema_version"] = document.get("schema_version", SCHEMA_VERSION)
    out.update(document)
    if "provenance" not in out:
        out["provenance"] = record(machine, inputs, recorded_machine)
    return out


def stamp_json_text(text: str, generator: str) -> str:
    """The JSON text of one of our documents with :func:`stamp` applied (others unchanged)."""
    try:
        document = json.loads(text)
    except ValueError:
        return text
    if not isinstance(document, dict) or document.get("generator") != generator:
        return text
    if "provenance" in document and "schema_version" in document:
        return text
    ending = "\n" if text.endswith("\n") else ""
    return json.dumps(stamp(document), indent=2, allow_nan=False, ensure_ascii=False) + ending


def check_machine(
    provenance: object,
    machine,
    source: str,
    whose: str = "the result's",
    force: bool | None = None,
) -> None:
    """Refuse a file made for another machine model than ``machine``.

    Args:
        provenance: The file's ``provenance`` (files without one, or without its machine,
            are taken as they are).
        machine: The machine the file is used with.
        source: The file, named in the message.
        whose: Names the file's machine in the message (``"the result's"``).
        force: Proceed with a warning; None: as the command line's ``--force`` says.

    Raises:
        MachineMismatchError: The fingerprints differ (the message names what differs).

    Warns:
        MachineMismatchWarning: They differ and ``force`` is set.
    """
    recorded = provenance.get("machine") if isinstance(provenance, Mapping) else None
    if not isinstance(recorded, Mapping) or not recorded.get("fingerprint"):
        return
    ours = machine_model(machine)
    if recorded["fingerprint"] == fingerprint(ours):
        return
    theirs = recorded.get("model")
    what = (model_difference(theirs, ours, whose) if isinstance(theirs, Mapping) else None) or (
        f"the machine's fingerprint differs ({str(recorded['fingerprint'])[:12]}... in {whose} "
        f"machine, {fingerprint(ours)[:12]}... here)"
    )
    made_with = provenance.get("xacro_args") if isinstance(provenance, Mapping) else None
    if made_with and made_with != _CONTEXT.get("xacro_args"):
        what += "; it was made with --xacro-arg " + " ".join(
            f"{k}={v}" for k, v in made_with.items()
        )
    if forced() if force is None else force:
        warnings.warn(
            f"{source}: made for another machine model: {what}; used anyway (--force)",
            MachineMismatchWarning,
            stacklevel=3,
        )
        return
    raise MachineMismatchError(
        source,
        f"made for another machine model: {what}; give the same machine (URDF, xacro "
        "arguments, sidecar and error options), or --force to use it anyway",
    )


def _rows(provenance: Mapping[str, object], label: str) -> list[tuple[str, str]]:
    rows = [
        (
            f"{label}: made by",
            f"urdf_accuracy {provenance.get('version', '?')}, {provenance.get('date', '?')}",
        ),
        (f"{label}: command", str(provenance.get("command", "?"))),
    ]
    for item in provenance.get("inputs") or []:
        if isinstance(item, Mapping):
            rows.append((f"{label}: input", f"{item.get('path')}  sha256 {item.get('sha256')}"))
    xacro = provenance.get("xacro_args") or {}
    if xacro:
        rows.append((f"{label}: xacro arguments", ", ".join(f"{k}={v}" for k, v in xacro.items())))
    machine = provenance.get("machine")
    if isinstance(machine, Mapping):
        rows.append((f"{label}: machine fingerprint", str(machine.get("fingerprint"))))
    return rows


_WRAP = "style='overflow-wrap:anywhere'"


def provenance_section(recorded: object, machine=None) -> str:
    """The report's provenance section (HTML): what made the result and what made the page.

    Args:
        recorded: The result's ``provenance`` (None for a result that has none).
        machine: The machine of the report.
    """
    here = record(machine)
    rows = _rows(here, "this report")
    if isinstance(recorded, Mapping):
        rows += _rows(recorded, "the result")
        theirs = recorded.get("machine")
        mine = here.get("machine")
        if isinstance(theirs, Mapping) and isinstance(mine, Mapping):
            same = theirs.get("fingerprint") == mine.get("fingerprint")
            rows.append(
                (
                    "machine",
                    "the same model as the result's"
                    if same
                    else "NOT the model of the result (used with --force)",
                )
            )
    else:
        rows.append(("the result", "records no provenance (written before urdf_accuracy 0.2)"))
    return _section(rows)


def layouts_provenance_section(layouts: Sequence[tuple[str, object]]) -> str:
    """The provenance section of a page on several machines: ``[(label, machine)]``."""
    rows = _rows(
        record(None, [m.path for _, m in layouts if getattr(m, "path", None)]), "this page"
    )
    for label, machine in layouts:
        rows.append((f"{label}: machine fingerprint", machine_record(machine)["fingerprint"]))
    return _section(rows)


def _section(rows: Sequence[tuple[str, str]]) -> str:
    from html import escape

    body = "".join(
        f"<tr><th>{escape(k)}</th><td><code {_WRAP}>{escape(v)}</code></td></tr>" for k, v in rows
    )
    return (
        '<h2 id="provenance">Provenance</h2>\n<div class=scroll>'
        f'<table class="provenance" style="width:100%">{body}</table></div>'
    )
