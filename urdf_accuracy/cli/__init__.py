"""The ``urdf-accuracy`` command line: one subcommand per module, formatting only.

Every subcommand calls the public API. Bad input, and an input or output file the system
refuses, print one line naming what is wrong and exit with status 2; Ctrl-C prints
``urdf-accuracy: interrupted`` and exits with status 130 (files are written whole or not at
all, see :mod:`urdf_accuracy._outputs`).
"""

from __future__ import annotations

import argparse
import gc
import importlib
import re
import sys
import warnings
from collections.abc import Collection, Sequence

from .._blas import start_single_threaded
from .._provenance import begin_command, end_command
from .._version import __version__
from ..exceptions import UrdfAccuracyError

#: ``{subcommand: (module, one-line help)}``. Each module has ``register(subparsers)``, which
#: adds its parser (with the same help) and sets ``func``; a module is imported only when its
#: subcommand runs, so ``urdf-accuracy --help`` imports none of the numerical libraries.
COMMANDS: dict[str, tuple[str, str]] = {
    "info": ("_info", "list the meta-action units, FMA tree and error parameters"),
    "screw": ("_screw", "error twist and error screw of the tool for given joint errors"),
    "errormap": ("_errormap", "tool position error over the workspace"),
    "check": ("_check", "Monte Carlo check of an allocation with the exact model"),
    "report": ("_report", "HTML report of a mapping result"),
    "view": ("_view", "show the machine, its perturbed ghost and its error screw in a browser"),
    "map": ("_map", "map an accuracy target onto the units' accuracies (NSGA-II)"),
    "test": ("_acceptance", "predict a standard acceptance test (positioning, circular, R-test)"),
    "identify": ("_identify", "identify the error parameters from measured tool positions"),
    "plan-measurement": ("_plan", "pick the poses to measure that best identify the errors"),
    "compensate": ("_compensate", "per-axis compensation table of given (identified) errors"),
    "catalogue": (
        "_catalogue",
        "write the catalogue figures a machine's parts need and the catalogue lacks",
    ),
    "compare": (
        "_compare",
        "compare machine layouts at one accuracy target (cost, optimum, yield, parts)",
    ),
}

#: The subcommands whose work runs on one BLAS thread (the mapping's small arrays): run as
#: the program, they start numpy's BLAS single-threaded rather than limit it once started.
ONE_BLAS_THREAD = frozenset({"map"})


class _Parser(argparse.ArgumentParser):
    """argparse's parser whose errors are one line, like every other error of the command."""

    def error(self, message: str):
        """Print ``urdf-accuracy: error: <subcommand>: <message> ...`` and exit with status 2."""
        command = self.prog.removeprefix("urdf-accuracy").strip()
        where = f"{command}: " if command else ""
        self.exit(2, one_line(f"urdf-accuracy: error: {where}{message} (see {self.prog} --help)"))


def build_parser(commands: Collection[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser.

    Args:
        commands: The subcommands whose full parsers are built (their modules imported); the
            others are left out, or listed with their help only where no subcommand is
            given (the empty set: ``--help``, ``--version``, a name that is none). None:
            every subcommand in full.
    """
    parser = _Parser(
        prog="urdf-accuracy",
        description="Kinematic accuracy of a machine tool from its URDF: meta-action units, "
        "error twist and error screw of the tool relative to the workpiece.",
    )
    parser.add_argument("--version", action="version", version=f"%(prog)s {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for name, (module, help_text) in COMMANDS.items():
        if commands is None or name in commands:
            importlib.import_module(f".{module}", __name__).register(subparsers)
        elif not commands:  # (a parser costs 1-2 ms: none that the run does not show)
            subparsers.add_parser(name, help=help_text)
    return parser


_NEGATIVE = re.compile(r"^-\.?\d")


def _negative_values_attached(argv: list[str]) -> list[str]:
    """``--target -5um`` as ``--target=-5um``: argparse takes ``-5um`` for an option.

    A negative quantity (a minus, then a digit) after a long option is its value, so that
    the option's own check can say what is wrong with it (or take it, for a position).
    """
    out: list[str] = []
    i = 0
    while i < len(argv):
        token = argv[i]
        if (
            token.startswith("--")
            and "=" not in token
            and i + 1 < len(argv)
            and _NEGATIVE.match(argv[i + 1])
        ):
            out.append(f"{token}={argv[i + 1]}")
            i += 2
            continue
        out.append(token)
        i += 1
    return out


def _requested(argv: Sequence[str]) -> set[str]:
    """The subcommand named in argv (the first argument not an option), as a set."""
    first = next((a for a in argv if not a.startswith("-")), None)
    return {first} if first in COMMANDS else set()


#: What ``str.splitlines`` breaks a line at (and other control characters).
_BREAKS = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029]")


def one_line(text: str) -> str:
    """The text as one line (and a final newline): breaks and control characters as escapes."""
    return _BREAKS.sub(lambda m: repr(m.group())[1:-1], str(text)) + "\n"


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    sys.stderr.write(one_line(f"urdf-accuracy: warning: {message}"))


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line.

    Args:
        argv: The arguments (without the program name); None means ``sys.argv[1:]``, run
            as the program: then ``map`` starts numpy's BLAS on one thread (before numpy is
            imported, see :mod:`urdf_accuracy._blas`) rather than limit it later, and at the
            end the objects are frozen for the garbage collector (``gc.freeze``), so that the
            interpreter's exit does not search them all for cycles (30-60 ms of ``map``'s
            CPU time here).

    Returns:
        The exit status: 0 on success, 2 on bad input (or a file that cannot be read or
        written), 130 on Ctrl-C.
    """
    program = argv is None  # run as the program (the console script, python -m)
    argv = _negative_values_attached(list(sys.argv[1:] if argv is None else argv))
    requested = _requested(argv)
    if program and requested & ONE_BLAS_THREAD:
        start_single_threaded()  # before numpy is imported (see urdf_accuracy._blas)
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        try:
            parser = build_parser(requested)
            args = parser.parse_args(argv)
            begin_command(argv, args)
            return int(args.func(args) or 0)
        except UrdfAccuracyError as exc:
            print_error(exc)
            return 2
        except KeyboardInterrupt:
            print("urdf-accuracy: interrupted", file=sys.stderr)
            return 130
        except BrokenPipeError:  # pragma: no cover - output piped into head
            return 0
        except OSError as exc:  # a file the system refuses (read-only, full disk, ...)
            where = f"{exc.filename}: " if exc.filename else ""
            sys.stderr.write(one_line(f"urdf-accuracy: error: {where}{exc.strerror or exc}"))
            return 2
        finally:
            end_command()
            if program:  # the process ends: its exit need not traverse every object for cycles
                gc.freeze()


def print_error(exc: BaseException) -> None:
    """Print an error as the command line does: one line, ``urdf-accuracy: error: ...``."""
    sys.stderr.write(one_line(f"urdf-accuracy: error: {exc}"))


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
