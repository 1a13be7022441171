"""Reading a mapping result (``urdf-accuracy map --out result.json``): its selected design.

One reader for every command that takes ``--result`` (view, errormap, check, report).

The result's ``"selected"`` design holds ``"variables"``: ``{<joint>.<component>: value}``.

* Formulation ``tolerance``: the values are tolerances ``t_k >= 0`` in SI (m, rad). They are
  shown as the errors of the signs that give the worst tool position error at the pose: the
  workpiece axis i along which the first-order worst case ``sum_k |Jp_ik| t_k`` is largest
  (Jp the tool-point Jacobian), and ``eps_k = sign(Jp_ik) t_k``.
* Formulation ``paper``: the values are the paper's error values, lengths in mm and angles in
  rad; they are converted to SI and shown as they are (the paper evaluates them as signed
  errors, as ``robots/pallet_changer_errors.toml`` does).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from .._provenance import check_machine
from ..exceptions import ResultFileError
from ..kinematics import jacobian_and_tool_position, tool_point_jacobian
from ..machine import Machine
from ._result import MappingResult

FORMULATIONS = ("paper", "tolerance", "catalogue")


def read_result_file(path: str | os.PathLike) -> dict[str, object]:
    """Read a mapping result JSON file.

    Raises:
        ResultFileError: Missing, not JSON, or not a JSON object.
    """
    path = Path(path)
    if not path.is_file():
        raise ResultFileError(
            str(path), "no such file; give the JSON written by 'urdf-accuracy map --out FILE.json'"
        )
    try:
        content = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise ResultFileError(str(path), f"is not JSON: {exc}") from None
    if not isinstance(content, dict):
        raise ResultFileError(
            str(path), "must hold a JSON object with 'formulation' and 'selected'"
        )
    return content


def design_values(
    machine: Machine,
    result: Mapping[str, object],
    source: str = "the mapping result",
    force: bool | None = None,
) -> tuple[np.ndarray, str]:
    """The selected design's values in SI and the formulation.

    A result that records the fingerprint of another machine model is refused (see
    :func:`urdf_accuracy._provenance.check_machine`).

    Args:
        machine: The machine the result was computed for.
        result: The parsed JSON object.
        source: Where it came from, named in messages.
        force: Use a result made for another machine model, with a warning; None: as the
            command line's ``--force`` says.

    Returns:
        ``(values, formulation)``: values of shape (len(machine.parameters),), SI (the paper
        formulation's lengths converted from mm); tolerances for ``tolerance``.

    Raises:
        ResultFileError: No ``formulation`` or ``selected.variables``, an unknown
            formulation, a parameter the machine does not have, a value that is not a finite
            number or a negative tolerance.
        MachineMismatchError: The result was made for another machine model.
    """
    check_machine(result.get("provenance"), machine, source, "the result's", force)
    formulation = result.get("formulation")
    if formulation not in FORMULATIONS:
        raise ResultFileError(
            source, f"'formulation' is {formulation!r}; valid: {', '.join(FORMULATIONS)}"
        )
    selected = result.get("selected")
    variables = selected.get("variables") if isinstance(selected, Mapping) else None
    if not isinstance(variables, Mapping) or not variables:
        raise ResultFileError(
            source, "has no 'selected': {'variables': {parameter: value}} (the chosen design)"
        )
    by_name = {p.name: p for p in machine.parameters}
    values = np.zeros(len(machine.parameters))
    for name, value in variables.items():
        parameter = by_name.get(name)
        if parameter is None:
            valid = ", ".join(list(by_name)[:12])
            raise ResultFileError(
                source,
                f"parameter {name!r} of the selected design is not a parameter of "
                f"machine {machine.name!r} (was the result computed for another machine?); "
                f"valid: {valid}, ...",
            )
        number = isinstance(value, (int, float)) and not isinstance(value, bool)
        if not number or not math.isfinite(value):
            raise ResultFileError(source, f"{name}: {value!r} is not a finite number")
        if formulation == "paper" and parameter.kind == "length":
            value = value * 1e-3  # mm -> m
        values[parameter.index] = float(value)
    if formulation in ("tolerance", "catalogue"):  # catalogue: the grades' tolerances
        negative = [n for n, v in variables.items() if v < 0]
        if negative:
            raise ResultFileError(
                source, f"tolerances must be >= 0; negative: {', '.join(negative)}"
            )
    missing = [name for name in by_name if name not in variables]
    if missing:
        settings = result.get("settings")
        made_for = settings.get("machine") if isinstance(settings, Mapping) else None
        raise ResultFileError(
            source,
            f"the selected design has no value for {len(missing)} parameter(s) of machine "
            f"{machine.name!r} ({', '.join(missing[:6])}{', ...' if len(missing) > 6 else ''})"
            + (f"; the result was computed for {made_for}" if made_for else "")
            + ": map this machine (with the same error groups) first",
        )
    return values, formulation


def worst_case_vertex(
    machine: Machine, tolerances: np.ndarray, q: Mapping[str, object] | None = None
) -> np.ndarray:
    """The errors at the tolerance box's vertex that is worst for the tool at the pose.

    The workpiece axis i along which the first-order worst case ``sum_k |Jp_ik| t_k`` is
    largest (Jp the tool-point Jacobian), and ``eps_k = sign(Jp_ik) t_k``.
    """
    config = machine.configuration(q)
    J, p = jacobian_and_tool_position(machine, config)
    Jp = tool_point_jacobian(J, p)
    worst = np.abs(Jp) @ tolerances
    row = Jp[int(np.argmax(worst))]
    signs = np.where(row < 0, -1.0, 1.0)
    return signs * tolerances


def errors_from_result(
    machine: Machine,
    result: MappingResult | Mapping[str, object] | str | os.PathLike,
    q: Mapping[str, object] | None = None,
    force: bool | None = None,
) -> np.ndarray:
    """The errors to show for a mapping result's selected design, SI, shape (n,).

    Args:
        machine: The machine the result was computed for.
        result: The result (a :class:`MappingResult`, checked against its machine's
            fingerprint as its file is; a parsed JSON object) or the path of its JSON file.
        q: The pose (``{joint: value}``), for the worst-case signs of ``tolerance``.
        force: Use a result made for another machine model, with a warning; None: as the
            command line's ``--force`` says.

    Returns:
        The errors: see the module docstring for each formulation.

    Raises:
        ResultFileError: See :func:`design_values`.
        MachineMismatchError: The result was made for another machine model.
    """
    source = "the mapping result"
    if isinstance(result, MappingResult):
        known = result.machine_record
        result = {**result.to_dict(), **({"provenance": {"machine": known}} if known else {})}
    elif not isinstance(result, Mapping):
        source = str(result)
        result = read_result_file(result)
    values, formulation = design_values(machine, result, source, force)
    if formulation == "paper":
        return values
    return worst_case_vertex(machine, values, q)
