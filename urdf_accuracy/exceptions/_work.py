"""Errors of the work on a machine: results, views, mappings, outputs, catalogues, measurements."""

from __future__ import annotations

from .._format import format_quantity
from ._base import FileProblem, UrdfAccuracyError
from ._machine import SidecarError


class ResultFileError(FileProblem):
    """A mapping result file (``urdf-accuracy map --out x.json``) that cannot be used."""


class MachineMismatchError(FileProblem):
    """A result or errors file made for a machine model other than the one given.

    The fingerprint recorded in the file (its ``provenance.machine``) differs from that of the
    machine at hand; the message names the first difference. ``--force`` proceeds with a
    :class:`MachineMismatchWarning` instead.
    """


class ViewServerError(UrdfAccuracyError):
    """The viewer's server cannot start.

    Attributes:
        port: The port asked for.
    """

    def __init__(self, port: int, reason: str):
        self.port = port
        super().__init__(f"cannot serve the view on 127.0.0.1:{port}: {reason}")


class ViewOutputError(FileProblem):
    """The view's page cannot be written where asked (it would replace another file).

    Attributes:
        path: The file asked for.
        reason: Why it cannot be written.
    """


class MappingConfigError(UrdfAccuracyError, ValueError):
    """A setting of the accuracy mapping that cannot be used (cost, bounds, target, options).

    Attributes:
        setting: The setting (``"cost a of X.dy"``, ``"length bounds"``, ``"target"``, ...).
        value: The value given.
    """

    def __init__(self, setting: str, value: object, message: str, source: str | None = None):
        self.setting = setting
        self.value = value
        self.source = source
        where = f"{source}: " if source else ""
        super().__init__(f"{where}{setting}: {message}")


class InfeasibleTarget(UrdfAccuracyError):
    """No allocation within the bounds meets the accuracy target.

    Attributes:
        target: The target asked for (SI, or the paper's units for the paper formulation).
        best: The best accuracy reachable, at the tightest bounds (same units).
        quantity: What the target bounds (``"position accuracy"``, ``"m_E"``, ...).
        unit: The unit of ``target`` and ``best`` as printed.
    """

    def __init__(self, quantity: str, target: float, best: float, unit: str, hint: str = ""):
        self.quantity = quantity
        self.target = float(target)
        self.best = float(best)
        self.unit = unit
        super().__init__(
            f"no allocation within the bounds meets the {quantity} target "
            f"{_amount(self.target, unit)}: the best reachable, at the tightest bounds, is "
            f"{_amount(self.best, unit)}. "
            + (hint or "Loosen the target, or lower the lower bounds (allow tighter tolerances).")
        )


def _amount(value: float, unit: str) -> str:
    """An amount in SI (``unit`` ``"m"`` or ``"rad"``) as every output prints it, SI beside."""
    kind = {"m": "length", "rad": "angle"}.get(unit)
    if kind is None:
        return f"{value:.6g} {unit}".rstrip()
    return f"{format_quantity(value, kind, 6)} ({value:.6g} {unit})"


class OutputFileError(FileProblem):
    """An output file that cannot or must not be written (checked before any work is done).

    Attributes:
        path: The file.
        reason: What is wrong.
    """


class CatalogueError(FileProblem):
    """A catalogue of precision components (TOML) with bad content.

    Attributes:
        path: The catalogue file (the shipped one, or the user's).
        key: The offending entry (dotted, e.g. ``"ball_screw.C3.e_p"``), if any.
        reason: What is wrong and what would be valid.
    """

    def __init__(self, path: str, reason: str, key: str | None = None):
        self.key = key
        super().__init__(str(path), f"[{key}] {reason}" if key else reason)
        self.reason = reason


class ComponentError(SidecarError):
    """A precision component named in a sidecar's ``[components]`` that cannot be used.

    An unknown kind or grade, a component on a unit of the wrong kind (a linear guide on a
    rotary axis), a missing geometry key, or a grade whose figure the catalogue lacks.
    """


class VerificationError(UrdfAccuracyError):
    """A standard test, identification, plan or table that cannot be made as asked.

    Attributes:
        setting: What was asked (``"--axes"``, ``"radius"``, ``"poses"``, ...).
        reason: What is wrong and what would be valid.
    """

    def __init__(self, setting: str, reason: str):
        self.setting = setting
        self.reason = reason
        super().__init__(f"{setting}: {reason}")


class MeasurementFileError(FileProblem):
    """A measurement file (CSV) that cannot be used for identification.

    Attributes:
        path: The file.
        reason: What is wrong and what would be valid.
        line: The line number (1-based) of the problem, if any.
        column: The column (its header as written), if any.
    """

    def __init__(self, path: str, reason: str, line: int | None = None, column: str | None = None):
        self.line = line
        self.column = column
        where = ""
        if line is not None:
            where += f"line {line}"
        if column is not None:
            where += (", " if where else "") + f"column {column!r}"
        super().__init__(path, f"{where}: {reason}" if where else reason)
        self.reason = reason
