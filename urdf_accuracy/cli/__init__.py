"""The ``urdf-accuracy`` command line: one subcommand per module, formatting only.

Every subcommand calls the public API; errors on bad input print one line naming what is
wrong and exit with status 2.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Sequence

from ..exceptions import UrdfAccuracyError
from . import _check, _errormap, _info, _map, _report, _screw, _view

#: Subcommand modules, each with ``register(subparsers)`` setting ``func`` on its parser.
COMMANDS = (_info, _screw, _errormap, _check, _report, _view, _map)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of every subcommand."""
    parser = argparse.ArgumentParser(
        prog="urdf-accuracy",
        description="Kinematic accuracy of a machine tool from its URDF: meta-action units, "
        "error twist and error screw of the tool relative to the workpiece.",
    )
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for module in COMMANDS:
        module.register(subparsers)
    return parser


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"urdf-accuracy: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line.

    Args:
        argv: The arguments (without the program name); None means ``sys.argv[1:]``.

    Returns:
        The exit status: 0 on success, 2 on bad input.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        try:
            return int(args.func(args) or 0)
        except UrdfAccuracyError as exc:
            print(f"urdf-accuracy: error: {exc}", file=sys.stderr)
            return 2
        except BrokenPipeError:  # pragma: no cover - output piped into head
            return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
