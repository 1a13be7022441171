"""The cost of accuracy and the bounds of the variables, from what a user configures.

Cost of accuracy (the paper's eq. 14, after Wilde and Prentice 1975): a tolerance t costs
``a exp(-t / b)``; tighter is dearer. ``a`` (cost units) and ``b`` (the variable's unit: m for
lengths, rad for angles) are given per kind of parameter and may be overridden per unit (joint)
and per parameter.
"""

from __future__ import annotations

import json
import math
import os
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .._units import parse_quantity
from ..error_model import ErrorParameter
from ..exceptions import MappingConfigError, ParameterNotFound, QuantityError

KINDS = ("length", "angle")


@dataclass(frozen=True, eq=False)
class CostModel:
    """Per-variable cost coefficients: ``cost(t) = sum_k a_k exp(-t_k / b_k)``.

    Attributes:
        a: Cost scale of each variable, shape (N,), positive.
        b: Cost length (m) or angle (rad) of each variable, shape (N,), positive.
    """

    a: np.ndarray
    b: np.ndarray

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, CostModel):
            return NotImplemented
        return bool(np.array_equal(self.a, other.a) and np.array_equal(self.b, other.b))

    __hash__ = None  # type: ignore[assignment]

    def cost(self, T: np.ndarray) -> np.ndarray:
        """Cost of designs T, shape (..., N) in SI -> shape (...)."""
        return (self.a * np.exp(-np.asarray(T) / self.b)).sum(axis=-1)

    def gradient(self, t: np.ndarray) -> np.ndarray:
        """Gradient of the cost of one design (shape (N,))."""
        return -(self.a / self.b) * np.exp(-t / self.b)


def check_positive(value: object, setting: str, kind: str | None, source: str | None) -> float:
    """A positive finite number: a bare number, or (for kind) a quantity with a unit."""
    try:
        number = (
            parse_quantity(value, kind)  # type: ignore[arg-type]
            if kind is not None
            else float(value)  # type: ignore[arg-type]
        )
    except (TypeError, ValueError) as exc:
        if isinstance(exc, QuantityError):
            raise MappingConfigError(setting, value, str(exc), source) from None
        raise MappingConfigError(
            setting, value, f"expected a positive number, got {value!r}", source
        ) from None
    if isinstance(value, bool) or not math.isfinite(number) or number <= 0.0:
        raise MappingConfigError(
            setting, value, f"must be a positive finite number, got {value!r}", source
        )
    return number


def bounds_from_config(
    bounds: Mapping[str, Sequence[object]] | None,
    defaults: Mapping[str, tuple[float, float]],
    source: str | None = None,
) -> dict[str, tuple[float, float]]:
    """Lower and upper bound per kind, in SI.

    Args:
        bounds: ``{"length": (lower, upper), "angle": (lower, upper)}``; values SI numbers or
            strings with units (``"1um"``, ``"2arcsec"``); kinds not given take the defaults.
        defaults: The default bounds per kind (SI).
        source: Where the values came from, named in errors.

    Raises:
        MappingConfigError: An unknown kind, a negative bound or a lower bound above the upper.
    """
    out = dict(defaults)
    for kind, pair in (bounds or {}).items():
        if kind not in KINDS:
            raise MappingConfigError(
                "bounds",
                kind,
                f"unknown kind {kind!r}; give bounds for 'length' or 'angle'",
                source,
            )
        if isinstance(pair, (str, bytes)) or not isinstance(pair, Sequence) or len(pair) != 2:
            raise MappingConfigError(
                f"{kind} bounds",
                pair,
                "give two values (lower, upper), e.g. ('1um', '50um')",
                source,
            )
        try:
            low, high = (parse_quantity(v, kind) for v in pair)
        except QuantityError as exc:
            raise MappingConfigError(f"{kind} bounds", pair, str(exc), source) from None
        if low < 0.0:
            raise MappingConfigError(
                f"{kind} bounds",
                pair,
                f"the lower bound {pair[0]!r} is negative; a tolerance is at least 0",
                source,
            )
        if low > high:
            raise MappingConfigError(
                f"{kind} bounds",
                pair,
                f"the lower bound {pair[0]!r} is above the upper bound {pair[1]!r}",
                source,
            )
        if high <= 0.0:
            raise MappingConfigError(
                f"{kind} bounds", pair, "the upper bound must be positive", source
            )
        out[kind] = (low, high)
    return out


def cost_model_from_config(
    parameters: Sequence[ErrorParameter],
    config: Mapping[str, object] | None,
    defaults: Mapping[str, tuple[float, float]],
    source: str | None = None,
    unit_defaults: Mapping[str, tuple[float, float, float]] | None = None,
) -> CostModel:
    """The cost coefficients of every parameter.

    Args:
        parameters: The variables, in order.
        config: ``{"length": {"a": 1, "b": "10um"}, "angle": {"a": 1, "b": "20urad"},
            "<joint>": {"length": {...}, "angle": {...}}, "<joint>.<component>": {"a": ...,
            "b": ...}}``; later (more specific) entries override. ``b`` is a length or an
            angle (a bare number is SI); ``a`` a positive number.
        defaults: ``{kind: (a, b)}`` (b in SI).
        source: Where the configuration came from, named in errors.
        unit_defaults: ``{unit: (a, b_length, b_angle)}`` (SI) over the kind defaults and
            under ``config``, e.g. from the machine's sidecar.

    Raises:
        MappingConfigError: A non-positive or non-finite a or b, an unknown key.
        ParameterNotFound: A name that is neither a kind, a unit nor a parameter.
    """
    config = dict(config or {})
    units = {p.unit for p in parameters}
    by_name = {p.name: p for p in parameters}
    a = np.array([defaults[p.kind][0] for p in parameters], dtype=float)
    b = np.array([defaults[p.kind][1] for p in parameters], dtype=float)

    def entry(table: object, where: str, kind: str) -> tuple[float | None, float | None]:
        if not isinstance(table, Mapping):
            raise MappingConfigError(where, table, "expected a table with 'a' and/or 'b'", source)
        unknown = set(table) - {"a", "b"}
        if unknown:
            raise MappingConfigError(
                where, table, f"unknown key(s) {sorted(unknown)}; valid keys: 'a', 'b'", source
            )
        value_a = (
            check_positive(table["a"], f"cost a of {where}", None, source) if "a" in table else None
        )
        value_b = (
            check_positive(table["b"], f"cost b of {where}", kind, source) if "b" in table else None
        )
        return value_a, value_b

    def apply(mask: np.ndarray, values: tuple[float | None, float | None]) -> None:
        if values[0] is not None:
            a[mask] = values[0]
        if values[1] is not None:
            b[mask] = values[1]

    kinds = np.array([p.kind for p in parameters])
    owners = np.array([p.unit for p in parameters])
    for name, (unit_a, b_length, b_angle) in (unit_defaults or {}).items():
        mask = owners == name
        a[mask] = unit_a
        b[mask & (kinds == "length")] = b_length
        b[mask & (kinds == "angle")] = b_angle
    for kind in KINDS:
        if kind in config:
            apply(kinds == kind, entry(config.pop(kind), f"{kind} parameters", kind))
    for name in [k for k in config if k in units]:
        table = config.pop(name)
        if not isinstance(table, Mapping) or set(table) - set(KINDS):
            raise MappingConfigError(
                f"unit {name}",
                table,
                "a unit's cost is a table of 'length' and/or 'angle' "
                "tables, e.g. {'length': {'a': 2, 'b': '5um'}}",
                source,
            )
        for kind, inner in table.items():
            apply(
                (owners == name) & (kinds == kind),
                entry(inner, f"{kind} parameters of {name}", kind),
            )
    for name, table in config.items():
        parameter = by_name.get(name)
        if parameter is None:
            raise ParameterNotFound(
                name,
                list(KINDS) + sorted(units) + list(by_name),
                f"{source}: cost configuration" if source else "cost configuration",
            )
        apply(
            np.arange(len(parameters)) == parameters.index(parameter),
            entry(table, name, parameter.kind),
        )
    return CostModel(a=a, b=b)


def read_mapping_config(path: str | os.PathLike) -> dict[str, object]:
    """A mapping configuration file (TOML or JSON) with ``cost`` and/or ``bounds`` tables.

    Raises:
        MappingConfigError: The file is missing, unreadable, or has other top-level keys.
    """
    path = Path(path)

    def fail(message: str) -> MappingConfigError:
        return MappingConfigError("configuration file", str(path), message, str(path))

    if not path.is_file():
        raise fail("no such file; give a TOML or JSON file with [cost] and/or [bounds] tables")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise fail(f"cannot be read as UTF-8 text: {exc}") from None
    if sys.version_info >= (3, 11):  # imported here: a run without a cost file needs none
        import tomllib
    else:  # pragma: no cover
        import tomli as tomllib
    try:
        content = json.loads(text) if path.suffix.lower() == ".json" else tomllib.loads(text)
    except (ValueError, tomllib.TOMLDecodeError) as exc:
        raise fail(f"cannot be read: {exc}") from None
    if not isinstance(content, dict):
        raise fail("must hold a table")
    unknown = set(content) - {"cost", "bounds"}
    if unknown:
        raise fail(f"unknown table(s) {sorted(unknown)}; valid: 'cost', 'bounds'")
    return content
