import math

import pytest

from urdf_accuracy import format_quantity, parse_quantity
from urdf_accuracy.exceptions import QuantityError


@pytest.mark.parametrize(
    ("text", "kind", "si"),
    [
        ("5um", "length", 5e-6),
        ("5 µm", "length", 5e-6),
        ("0.005mm", "length", 5e-6),
        ("1e-6m", "length", 1e-6),
        ("-3nm", "length", -3e-9),
        ("2arcsec", "angle", 2 * math.pi / 648000),
        ("1e-5rad", "angle", 1e-5),
        ("0.5deg", "angle", math.radians(0.5)),
        ("3urad", "angle", 3e-6),
        ("1arcmin", "angle", math.pi / 10800),
        (2.5e-6, "length", 2.5e-6),
        (7, "angle", 7.0),
    ],
)
def test_parse(text, kind, si):
    assert parse_quantity(text, kind) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize(
    ("value", "kind", "match"),
    [
        ("0.005", "length", "has no unit"),
        ("5uu", "length", "unknown unit 'uu'.*valid length units: m, cm, mm"),
        ("5um", "angle", "is a length but an angle is expected"),
        ("2arcsec", "length", "is an angle but a length is expected"),
        ("nan", "length", "not a finite value"),
        ("inf", "angle", "not a finite value"),
        (float("nan"), "length", "not a finite value"),
        (float("inf"), "angle", "not a finite value"),
        ("five um", "length", "cannot read 'five um' as a length"),
        ("two deg", "angle", "cannot read 'two deg' as an angle; write"),
        (True, "length", "expected a number"),
        (None, "angle", "expected a number"),
    ],
)
def test_bad_values(value, kind, match):
    with pytest.raises(QuantityError, match=match):
        parse_quantity(value, kind, name="X.dx")


def test_error_names_the_parameter():
    with pytest.raises(QuantityError, match=r"^X\.dx: "):
        parse_quantity("1", "length", name="X.dx")


def test_format():
    assert format_quantity(3.38e-6, "length") == "3.38 µm"
    assert format_quantity(0.0, "length") == "0 µm"
    assert format_quantity(0.0012, "length") == "1.2 mm"
    assert format_quantity(4.583e-3, "angle") == "4.583 mrad"
    assert format_quantity(math.inf, "length") == "inf"


@pytest.mark.parametrize("unit", ["m", "rad"])
def test_messages_format_amounts_as_format_quantity(unit):
    # The exceptions format their amounts with the leaf module _format's format_quantity.
    from urdf_accuracy._units import format_quantity
    from urdf_accuracy.exceptions import InfeasibleTarget

    kind = "length" if unit == "m" else "angle"
    values = [0.0, 3.2e-9, 1e-6, 4.5e-5, 9.99e-4, 1e-3, 0.25, 1.0, 12.5, -2e-5, float("inf")]
    for value in values:
        message = str(InfeasibleTarget("accuracy", value, value, unit))
        assert f"{format_quantity(value, kind, 6)} ({value:.6g} {unit})" in message


def test_the_formatting_is_a_leaf_the_exceptions_share():
    # _format imports nothing of the package, so exceptions -> _format and _units ->
    # exceptions make no circle; the exceptions keep no table of units of their own.
    from pathlib import Path

    from test_layout import _imports

    import urdf_accuracy

    root = Path(urdf_accuracy.__file__).parent
    assert _imports(root / "_format.py") == set()
    work = root / "exceptions" / "_work.py"
    assert "urdf_accuracy._format" in _imports(work)
    assert "1e-6" not in work.read_text(encoding="utf-8")
