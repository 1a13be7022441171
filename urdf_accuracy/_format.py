"""How quantities print: the units' scales and symbols, numbers and amounts in SI.

A leaf module (it imports nothing of the package), so that the exceptions, which come before
:mod:`urdf_accuracy._units` (it raises them), format the amounts of their messages with the
same :func:`format_quantity` as every output. :mod:`urdf_accuracy._units` re-exports these
names; import them from there.
"""

from __future__ import annotations

import math
from typing import Literal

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
    "format_quantity",
]

Kind = Literal["length", "angle"]

#: The units a user may type for a length, and their size in metres.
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
#: The units a user may type for an angle, and their size in radians.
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

#: The symbols every output prints (terminal, report, viewer): ISO 80000 with the micro sign.
SYMBOLS = {"um": "µm", "urad": "µrad", "arcsec": "″", "mm": "mm", "m": "m", "mrad": "mrad",
           "rad": "rad", "nm": "nm", "deg": "deg"}  # fmt: skip
#: Below this magnitude (SI: 1 pm, 1 prad) a length or an angle prints as 0: rounding noise.
ZERO = 1e-12
#: One arcsecond (rad).
ARCSEC = math.pi / 648000.0


def format_number(value: float, digits: int = 3, zero: float = 0.0, trim: bool = False) -> str:
    """A number to ``digits`` significant figures, never in exponent form, never ``-0``.

    ``20`` -> ``"20.0"``, ``1.0585`` -> ``"1.06"``, ``7620.4`` -> ``"7620"``, ``0`` and any
    ``|value| <= zero`` -> ``"0"`` (``5.551e-17`` with ``zero=1e-12`` -> ``"0"``); values below
    1e-4 keep their significant figures as decimals (``4.88e-06`` -> ``"0.00000488"``).

    Args:
        value: The number.
        digits: Significant figures (at least 1).
        zero: Magnitudes up to this print as ``"0"``.
        trim: Drop trailing zeros of the decimals (``1.000`` -> ``1``): for values a user
            typed, such as bounds.
    """
    value = float(value)
    if not math.isfinite(value):
        return "inf" if value > 0 else "-inf" if value < 0 else "nan"
    if value == 0 or abs(value) <= zero:
        return "0"
    digits = max(1, int(digits))
    exponent = int(f"{value:.{digits - 1}e}".split("e")[1])  # after rounding
    decimals = digits - 1 - exponent
    if decimals <= 0:
        text = f"{round(value, decimals):.0f}"
    else:
        text = f"{value:.{decimals}f}"
    if trim and "." in text:
        text = text.rstrip("0").rstrip(".")
    return "0" if float(text) == 0 else text


def format_length(value: float, unit: str = "um", digits: int = 3, trim: bool = False) -> str:
    """A length in metres in the given unit with its symbol: ``3.38e-6`` -> ``'3.38 µm'``."""
    scale = LENGTH_UNITS[unit]
    return f"{format_number(value / scale, digits, ZERO / scale, trim)} {SYMBOLS.get(unit, unit)}"


def format_angle(
    value: float, unit: str = "urad", digits: int = 3, arcsec: bool = True, trim: bool = False
) -> str:
    """An angle in radians in the unit, with arcseconds beside: ``'4.85 µrad (1.00″)'``.

    Args:
        value: The angle (rad).
        unit: ``"urad"``, ``"mrad"``, ``"rad"``, ``"arcsec"``, ``"deg"`` ...
        digits: Significant figures.
        arcsec: Give the value in arcseconds beside (not for ``unit="arcsec"`` or ``"deg"``).
        trim: Drop trailing zeros of the decimals.
    """
    text = f"{format_number(value / ANGLE_UNITS[unit], digits, ZERO / ANGLE_UNITS[unit], trim)}"
    if unit == "arcsec":
        return text + "″"
    text += f" {SYMBOLS.get(unit, unit)}"
    if arcsec and unit in ("urad", "mrad") and abs(value) > ZERO:
        text += f" ({format_number(value / ARCSEC, digits, trim=trim)}″)"
    return text


def format_quantity(value: float, kind: Kind, digits: int = 4, arcsec: bool = False) -> str:
    """A value in SI with the unit that suits its size (µm/mm/m, µrad/mrad/rad).

    Up to ``digits`` significant figures, trailing zeros dropped (a value in a message or a
    catalogue figure): ``3.38e-6, "length"`` -> ``'3.38 µm'``; ``0.0012`` -> ``'1.2 mm'``;
    zero -> ``'0 µm'``.
    """
    if not math.isfinite(value):
        return "inf" if value > 0 else str(value)
    magnitude = abs(value)
    if kind == "length":
        unit = "m" if magnitude >= 1.0 else "mm" if magnitude >= 1e-3 else "um"
        return format_length(value, unit, digits, trim=True)
    unit = "rad" if magnitude >= 1.0 else "mrad" if magnitude >= 1e-3 else "urad"
    return format_angle(value, unit, digits, arcsec=arcsec, trim=True)
