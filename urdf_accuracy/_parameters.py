"""Error parameters: six per meta-action unit, their names, and vectors from named values.

A machine with n units has an error vector of shape (6n,): unit i's components
``(dx, dy, dz, da, db, dg)`` (metres, radians) at ``6i .. 6i+5``, a rigid displacement of the
unit's frame after its motion, expressed in that frame.

Names are ``<joint>.<component>`` (``X.dy``). Where a unit is a machine axis (its
``axis_letter``) and its frame is aligned with the machine axes up to a signed permutation,
its components also get their ISO 230-1 names ``E<direction><axis>`` (``EYX``: the error of
the X axis along Y; ``ECX``: about Z). An ISO value is along or about the machine's positive
direction; where the unit frame points the other way the component is its negative.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from ._units import parse_quantity
from .exceptions import ErrorsFileError, ParameterNotFound, QuantityError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

if TYPE_CHECKING:
    import pinocchio as pin

    from ._machine import Machine, MetaActionUnit

COMPONENTS = ("dx", "dy", "dz", "da", "db", "dg")


@dataclass(frozen=True)
class ErrorParameter:
    """One error component of one unit.

    Attributes:
        name: ``<joint>.<component>``, e.g. ``X.dy``.
        unit: The joint name.
        component: One of ``dx dy dz da db dg``.
        index: Position in the machine's error vector.
        kind: ``"length"`` (dx dy dz, metres) or ``"angle"`` (da db dg, radians).
        iso_name: The ISO 230-1 name (``EYX``), or None.
        iso_sign: +1 or -1: the component equals ``iso_sign`` times the ISO value.
    """

    name: str
    unit: str
    component: str
    index: int
    kind: Literal["length", "angle"]
    iso_name: str | None = None
    iso_sign: float = 1.0

    @property
    def si_unit(self) -> str:
        """``"m"`` or ``"rad"``."""
        return "m" if self.kind == "length" else "rad"


def parameters_for_units(
    units: Sequence[MetaActionUnit], model: pin.Model
) -> tuple[ErrorParameter, ...]:
    """The six parameters of every unit, in vector order, with ISO names where they apply."""
    import pinocchio as pin

    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    out = []
    for unit in units:
        permutation = _signed_permutation(data.oMi[unit.joint_id].rotation)
        for c, component in enumerate(COMPONENTS):
            iso_name, sign = None, 1.0
            if unit.axis_letter is not None and permutation is not None:
                direction, sign = permutation[c % 3]
                letters = "XYZ" if c < 3 else "ABC"
                iso_name = f"E{letters[direction]}{unit.axis_letter}"
            out.append(
                ErrorParameter(
                    name=f"{unit.name}.{component}",
                    unit=unit.name,
                    component=component,
                    index=6 * unit.index + c,
                    kind="length" if c < 3 else "angle",
                    iso_name=iso_name,
                    iso_sign=sign,
                )
            )
    return tuple(out)


def _signed_permutation(rotation: np.ndarray) -> list[tuple[int, float]] | None:
    """For a rotation that is a signed permutation: unit axis i -> (machine axis, sign)."""
    rounded = np.round(rotation)
    if not np.allclose(rotation, rounded, atol=1e-9):
        return None
    out = []
    for i in range(3):
        k = int(np.argmax(np.abs(rounded[:, i])))
        out.append((k, float(rounded[k, i])))
    return out


def error_vector(
    machine: Machine, errors: Mapping[str, object] | np.ndarray | None, source: str | None = None
) -> np.ndarray:
    """The machine's error vector (shape (6n,), SI) from named values or an array.

    Args:
        machine: The machine.
        errors: ``{name: value}`` with names ``<joint>.<component>`` or ISO 230-1 names, or
            nested ``{joint: {component: value}}``; a value is a number (SI) or a string with a
            unit (``"1.54um"``, ``"2arcsec"``). Parameters not named are zero. An array of
            shape (6n,) or (n, 6) is taken as SI. None means no error.
        source: Where the values came from (a file name), named in error messages.

    Raises:
        ParameterNotFound: A name that is not a parameter (the message lists the valid ones).
        QuantityError: A value that is not finite or has a missing, unknown or wrong unit.
    """
    n = 6 * machine.n_units
    if errors is None:
        return np.zeros(n)
    if isinstance(errors, np.ndarray) or (
        isinstance(errors, Sequence) and not isinstance(errors, str)
    ):
        array = np.asarray(errors, dtype=float)
        if array.size != n:
            raise QuantityError(
                errors,
                f"an error array must have {n} values (6 per unit), got shape {array.shape}",
                source,
            )
        if not np.all(np.isfinite(array)):
            raise QuantityError(errors, "the error array holds NaN or infinite values", source)
        return array.reshape(n).copy()
    if not isinstance(errors, Mapping):
        raise QuantityError(errors, "errors must be a mapping of parameter names to values", source)
    by_name = {p.name: (p, 1.0) for p in machine.parameters}
    by_name.update({p.iso_name: (p, p.iso_sign) for p in machine.parameters if p.iso_name})
    valid = [p.name for p in machine.parameters] + [
        p.iso_name for p in machine.parameters if p.iso_name
    ]
    out = np.zeros(n)
    seen: dict[int, str] = {}
    for name, value in _flatten(errors):
        if name not in by_name:
            raise ParameterNotFound(name, valid, source)
        parameter, sign = by_name[name]
        if parameter.index in seen:
            raise QuantityError(
                value,
                f"{name!r} and {seen[parameter.index]!r} are the same parameter; give it once",
                source,
            )
        seen[parameter.index] = name
        label = f"{source}: {name}" if source else name
        out[parameter.index] = sign * parse_quantity(value, parameter.kind, label)
    return out


def _flatten(errors: Mapping[str, object]) -> list[tuple[str, object]]:
    items = []
    for key, value in errors.items():
        if isinstance(value, Mapping):
            items += [(f"{key}.{inner}", v) for inner, v in value.items()]
        else:
            items.append((str(key), value))
    return items


def read_errors_file(path: str | os.PathLike) -> dict[str, object]:
    """Read an errors file: JSON or TOML (by its ending, else by trying both).

    Raises:
        ErrorsFileError: The file is missing or is neither JSON nor TOML of a table.
    """
    path = Path(path)
    if not path.is_file():
        raise ErrorsFileError(str(path), "no such file; give a JSON or TOML file of errors")
    text = path.read_text(encoding="utf-8")
    suffix = path.suffix.lower()
    readers = [("JSON", json.loads), ("TOML", tomllib.loads)]
    if suffix == ".toml":
        readers.reverse()
    problems = []
    for label, reader in readers:
        try:
            content = reader(text)
        except (ValueError, tomllib.TOMLDecodeError) as exc:
            problems.append(f"as {label}: {exc}")
            if suffix in (".json", ".toml"):
                break
            continue
        if not isinstance(content, dict):
            raise ErrorsFileError(str(path), "must hold a table mapping parameter names to values")
        return content
    raise ErrorsFileError(str(path), "cannot be read " + "; ".join(problems))


def load_errors(machine: Machine, path: str | os.PathLike) -> np.ndarray:
    """The error vector (shape (6n,), SI) of an errors file; see :func:`error_vector`."""
    return error_vector(machine, read_errors_file(path), source=str(path))


def errors_table(machine: Machine, errors: np.ndarray) -> dict[str, float]:
    """``{<joint>.<component>: value in SI}`` of an error vector."""
    values = np.asarray(errors, dtype=float).reshape(-1)
    return {p.name: float(values[p.index]) for p in machine.parameters}
