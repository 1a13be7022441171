"""Quantities with units: parsing what a user types, formatting what we print.

Inside the package every length is in metres and every angle in radians. A value typed by a
user may carry an explicit unit (``"5um"``, ``"0.005mm"``, ``"2arcsec"``, ``"1e-5rad"``); a bare
number (not a string) means SI.
"""

from __future__ import annotations

import math
import re
from typing import Literal

from .exceptions import QuantityError

Kind = Literal["length", "angle"]

LENGTH_UNITS: dict[str, float] = {
    "m": 1.0,
    "cm": 1e-2,
    "mm": 1e-3,
    "um": 1e-6,
    "µm": 1e-6,
    "μm": 1e-6,
    "micron": 1e-6,
    "nm": 1e-9,
    "in": 0.0254,
}
ANGLE_UNITS: dict[str, float] = {
    "rad": 1.0,
    "mrad": 1e-3,
    "urad": 1e-6,
    "µrad": 1e-6,
    "μrad": 1e-6,
    "deg": math.pi / 180.0,
    "°": math.pi / 180.0,
    "arcmin": math.pi / 10800.0,
    "arcsec": math.pi / 648000.0,
    "as": math.pi / 648000.0,
}
_UNITS = {"length": LENGTH_UNITS, "angle": ANGLE_UNITS}
_SI = {"length": "m", "angle": "rad"}
_QUANTITY = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(\S*)\s*$")


def _examples(kind: Kind) -> str:
    return "e.g. '5um', '0.005mm', '1e-6m'" if kind == "length" else "e.g. '2arcsec', '1e-5rad'"


def parse_quantity(value: object, kind: Kind, name: str | None = None) -> float:
    """Convert a user's value to SI (metres or radians).

    Args:
        value: A number (taken as SI) or a string of a number and a unit, ``"5um"``.
        kind: ``"length"`` or ``"angle"``: the units that are valid.
        name: What the value is for, named in error messages.

    Returns:
        The value in metres or radians.

    Raises:
        QuantityError: The value is not finite, its unit is missing or unknown, or it is a
            length given for an angle (or the other way round).
    """
    units = _UNITS[kind]
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise QuantityError(
            value, f"expected a number or a string with a unit, got {value!r}", name
        )
    if isinstance(value, (int, float)):
        number = float(value)
    else:
        match = _QUANTITY.match(value)
        if match is None:
            if value.strip().lower() in {"nan", "inf", "+inf", "-inf", "infinity"}:
                raise QuantityError(value, f"{value!r} is not a finite value", name)
            raise QuantityError(
                value,
                f"cannot read {value!r} as a {kind}; write a number and a unit, {_examples(kind)}",
                name,
            )
        number, unit = float(match.group(1)), match.group(2)
        if not unit:
            raise QuantityError(
                value,
                f"{value!r} has no unit; write it with one ({_examples(kind)}); only in a file "
                f"is a bare number (not a string) taken as {_SI[kind]}",
                name,
            )
        if unit not in units:
            other = "angle" if kind == "length" else "length"
            if unit in _UNITS[other]:
                article = {"length": "a length", "angle": "an angle"}
                raise QuantityError(
                    value,
                    f"{value!r} is {article[other]} but {article[kind]} is expected; "
                    f"valid units: {', '.join(units)}",
                    name,
                )
            raise QuantityError(
                value,
                f"unknown unit {unit!r} in {value!r}; valid {kind} units: {', '.join(units)}",
                name,
            )
        number *= units[unit]
    if not math.isfinite(number):
        raise QuantityError(value, f"{value!r} is not a finite value", name)
    return number


def format_length(value: float, unit: str = "um", digits: int = 4) -> str:
    """Format a length in metres in the given unit, e.g. ``'3.380 um'``."""
    return f"{value / LENGTH_UNITS[unit]:.{digits}g} {unit}"


def format_angle(value: float, unit: str = "urad", digits: int = 4) -> str:
    """Format an angle in radians in the given unit, e.g. ``'4583 urad'``."""
    return f"{value / ANGLE_UNITS[unit]:.{digits}g} {unit}"


def format_quantity(value: float, kind: Kind, digits: int = 4) -> str:
    """Format a value in SI with the unit that suits its size (um/mm/m, urad/mrad/rad)."""
    if not math.isfinite(value):
        return "inf" if value > 0 else str(value)
    magnitude = abs(value)
    if kind == "length":
        unit = "m" if magnitude >= 1.0 else "mm" if magnitude >= 1e-3 else "um"
        return format_length(value, unit, digits)
    unit = "rad" if magnitude >= 1.0 else "mrad" if magnitude >= 1e-3 else "urad"
    return format_angle(value, unit, digits)
