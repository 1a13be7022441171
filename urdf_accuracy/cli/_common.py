"""Arguments and formatting shared by the subcommands."""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence

import numpy as np

from .._machine import Machine, load_machine
from ..exceptions import QuantityError


def add_machine_arguments(parser: argparse.ArgumentParser) -> None:
    """The URDF and its functional frames."""
    parser.add_argument("urdf", metavar="URDF", help="the machine's URDF file")
    parser.add_argument("--tool", metavar="FRAME", help="tool frame (default: found in the URDF)")
    parser.add_argument(
        "--workpiece",
        metavar="FRAME",
        help="workpiece frame (default: a frame named like workpiece/part, else the root link)",
    )
    parser.add_argument(
        "--package-dir",
        metavar="DIR",
        action="append",
        default=[],
        help="folder where package:// meshes are found (repeatable)",
    )


def add_pose_argument(parser: argparse.ArgumentParser) -> None:
    """``--q JOINT=VALUE`` pairs."""
    parser.add_argument(
        "--q",
        metavar="JOINT=VALUE",
        action="append",
        default=[],
        help="joint position, with a unit (X=100mm, A3=30deg) or SI; repeatable; "
        "joints not given are at 0 (within their limits)",
    )


def machine_from_args(args: argparse.Namespace) -> Machine:
    """Load the machine the arguments name."""
    return load_machine(
        args.urdf, tool=args.tool, workpiece=args.workpiece, package_dirs=args.package_dir
    )


def pose_from_args(pairs: Sequence[str]) -> dict[str, object]:
    """``["X=100mm", ...]`` -> ``{"X": "100mm"}``; bare numbers become floats (SI)."""
    out: dict[str, object] = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise QuantityError(pair, f"--q {pair!r}: write JOINT=VALUE, e.g. X=100mm or A3=30deg")
        value = value.strip()
        try:
            out[name.strip()] = float(value)
        except ValueError:
            out[name.strip()] = value
    return out


def _clean(value: object) -> object:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return _clean(value.tolist())
    if isinstance(value, np.generic):
        return _clean(value.item())
    return value


def print_json(value: object) -> None:
    """Print JSON (infinities and NaN as null)."""
    json.dump(_clean(value), sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write("\n")


def table(headers: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    """A plain text table, columns left-aligned."""
    cells = [[str(h) for h in headers]] + [[str(c) for c in row] for row in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(headers))]
    lines = [
        "  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip() for row in cells
    ]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def vector(values: np.ndarray | None, scale: float, digits: int = 4) -> str:
    """``(a, b, c)`` of values divided by scale."""
    if values is None:
        return "-"
    return "(" + ", ".join(f"{v / scale:.{digits}g}" for v in values) + ")"
