"""Quantities with units: parsing what a user types, formatting what we print.

The formatting's core (the units' scales and symbols, :func:`format_number`,
:func:`format_quantity`) lives in the leaf module :mod:`urdf_accuracy._format`, which the
exceptions use too; its names are re-exported here.

Inside the package every length is in metres and every angle in radians. A value typed by a
user may carry an explicit unit (``"5um"``, ``"0.005mm"``, ``"2arcsec"``, ``"1e-5rad"``); a bare
number (not a string) means SI.
"""

from __future__ import annotations

import math
import re

from ._format import (
    ANGLE_UNITS,
    ARCSEC,
    LENGTH_UNITS,
    SYMBOLS,
    ZERO,
    Kind,
    format_angle,
    format_length,
    format_number,
    format_quantity,
)
from .exceptions import QuantityError

__all__ = [
    "ANGLE_UNITS",
    "ARCSEC",
    "LENGTH_UNITS",
    "SYMBOLS",
    "ZERO",
    "Kind",
    "format_angle",
    "format_length",
    "format_number",
    "format_ppm",
    "format_quantity",
    "format_si",
    "parse_quantity",
]

_UNITS = {"length": LENGTH_UNITS, "angle": ANGLE_UNITS}
_ARTICLE = {"length": "a length", "angle": "an angle"}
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
                f"cannot read {value!r} as {_ARTICLE[kind]}; write a number and a unit, "
                f"{_examples(kind)}",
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
                raise QuantityError(
                    value,
                    f"{value!r} is {_ARTICLE[other]} but {_ARTICLE[kind]} is expected; "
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


def format_si(value: float, kind: Kind, digits: int = 3) -> str:
    """The designer's units: a length in µm, an angle in µrad with arcseconds beside.

    ``2e-5, "length"`` -> ``'20.0 µm'``; ``4.848e-6, "angle"`` -> ``'4.85 µrad (1.00″)'``.
    """
    if kind == "length":
        return format_length(value, "um", digits)
    return format_angle(value, "urad", digits)


def format_ppm(failures: int, trials: int, upper_share: float) -> str:
    """The out-of-spec rate of a Monte Carlo check: ``'1,200 ppm'`` or ``'< 7,620 ppm at 95 %'``.

    With no failure the rate is not 0: only its upper confidence limit is known.

    Args:
        failures: Trials out of spec.
        trials: Trials in all.
        upper_share: Upper 95 % confidence limit of the out-of-spec share (0..1).
    """
    if failures == 0:
        return f"< {_grouped(1e6 * upper_share)} ppm at 95 %"
    return f"{_grouped(1e6 * failures / trials)} ppm"


def _grouped(ppm: float) -> str:
    """Parts per million, 3 significant figures, thousands separated: ``7620.4`` -> ``7,620``."""
    text = format_number(ppm, 3)
    whole, _, decimals = text.partition(".")
    return f"{int(whole):,}" + (f".{decimals}" if decimals else "")
