"""The fingerprint of a machine model: a SHA-256 over a canonical description of it.

The description (:func:`machine_model`) holds what the numbers of an analysis depend on: the
joint tree (each joint's type, parent and child links, placement, axis, limits and mimic), the
tool, workpiece and root frames, the units' axis letters, and the error parameters with their
groups. It is made from the machine as read, not from the file's bytes, so a file that only
changes in whitespace, comments or attribute order keeps its fingerprint; numbers are rounded
to 12 significant digits. :func:`model_difference` names, in one line, what differs between two
descriptions ("joint z: upper limit 0.5 m in the result's machine, 0.3 m here").

The machine is read through its attributes (``tree.specs``, ``units``, ``parameters``, ...), so
this module imports none of the stages and can be used by every one of them.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping

__all__ = ["fingerprint", "machine_model", "model_difference"]

#: The fields of a joint, in the order their differences are named.
_JOINT_FIELDS = ("type", "parent", "child", "xyz", "rotation", "axis", "lower", "upper", "mimic")
_LABELS = {
    "type": "type",
    "parent": "parent link",
    "child": "child link",
    "xyz": "origin position",
    "rotation": "origin orientation (rotation matrix)",
    "axis": "axis",
    "lower": "lower limit",
    "upper": "upper limit",
    "mimic": "mimic",
}


def _number(value: float) -> float:
    """A float rounded to 12 significant digits (no -0), so that the fingerprint is stable."""
    value = float(value)
    if not math.isfinite(value):
        return value
    return float(f"{value:.12g}") + 0.0


def _numbers(values) -> list[float]:
    return [_number(v) for v in values]


def machine_model(machine) -> dict[str, object]:
    """The canonical description of a machine model (JSON- and TOML-ready, no None).

    Args:
        machine: A :class:`urdf_accuracy.Machine`.

    Returns:
        ``{"name", "root", "tool", "workpiece", "joints": [...], "units": {joint: letter},
        "parameters": {name: group}}``; each joint ``{"name", "type", "parent", "child",
        "xyz" (m), "rotation" (row-major 3x3), "axis", "lower"/"upper" (m or rad, where the
        URDF has limits), "mimic" (where it mimics: ``[joint, multiplier, offset]``)}``.
    """
    joints = []
    for name in sorted(machine.tree.specs):
        spec = machine.tree.specs[name]
        origin = spec.origin
        joint: dict[str, object] = {
            "name": name,
            "type": spec.kind,
            "parent": spec.parent,
            "child": spec.child,
            "xyz": _numbers(origin[i][3] for i in range(3)),
            "rotation": _numbers(origin[i][j] for i in range(3) for j in range(3)),
        }
        if spec.kind != "fixed":
            joint["axis"] = _numbers(spec.axis)
        if spec.lower is not None:
            joint["lower"] = _number(spec.lower)
        if spec.upper is not None:
            joint["upper"] = _number(spec.upper)
        if spec.mimic is not None:
            joint["mimic"] = [spec.mimic, _number(spec.multiplier), _number(spec.offset)]
        joints.append(joint)
    return {
        "name": str(machine.name),
        "root": str(machine.root),
        "tool": str(machine.tool),
        "workpiece": str(machine.workpiece),
        "joints": joints,
        "units": {u.name: u.axis_letter or "" for u in machine.units},
        "parameters": {p.name: p.group for p in machine.parameters},
    }


def fingerprint(model: Mapping[str, object]) -> str:
    """The SHA-256 (hex) of a description's canonical JSON (sorted keys, no spaces)."""
    text = json.dumps(model, sort_keys=True, separators=(",", ":"), ensure_ascii=False)
    import hashlib  # (here: only a command that writes a file needs it)

    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def _shown(value: object, kind: str) -> str:
    if isinstance(value, list) and all(isinstance(v, (int, float)) for v in value):
        return "(" + ", ".join(f"{v:g}" for v in value) + ")"
    if isinstance(value, float):
        unit = {"prismatic": " m", "revolute": " rad", "continuous": " rad"}.get(kind, "")
        return f"{value:g}{unit}"
    return "none" if value is None else str(value)


def _names(values: object) -> list[str]:
    return list(values) if isinstance(values, (Mapping, list)) else []


def model_difference(
    theirs: Mapping[str, object], ours: Mapping[str, object], whose: str = "the result's"
) -> str | None:
    """What differs between two descriptions, in one line; None when they are the same.

    Args:
        theirs: The description recorded in a file.
        ours: The description of the machine at hand.
        whose: Names the file's machine: ``"the result's"``, ``"the errors file's"``.

    Returns:
        The first difference, e.g. ``"joint z: upper limit 0.5 m in the result's machine,
        0.3 m here"``, with ``"(and N more differences)"`` when there are more.
    """
    found: list[str] = []
    there = f"in {whose} machine"
    for key in ("name", "root", "tool", "workpiece"):
        if theirs.get(key) != ours.get(key):
            found.append(f"{key} {theirs.get(key)!r} {there}, {ours.get(key)!r} here")
    mine = {j["name"]: j for j in ours.get("joints", []) if isinstance(j, Mapping)}
    other = {j["name"]: j for j in theirs.get("joints", []) if isinstance(j, Mapping)}
    for name in other:
        if name not in mine:
            found.append(f"joint {name!r} is {there}, not here")
    for name in mine:
        if name not in other:
            found.append(f"joint {name!r} is here, not {there}")
    for name, joint in other.items():
        if name not in mine:
            continue
        here = mine[name]
        for key in _JOINT_FIELDS:
            if joint.get(key) != here.get(key):
                kind = str(here.get("type", ""))
                found.append(
                    f"joint {name}: {_LABELS[key]} {_shown(joint.get(key), kind)} {there}, "
                    f"{_shown(here.get(key), kind)} here"
                )
    for key, label in (("units", "axis letter"), ("parameters", "error parameter")):
        a, b = theirs.get(key) or {}, ours.get(key) or {}
        if not isinstance(a, Mapping) or not isinstance(b, Mapping):
            continue
        only_there = [n for n in a if n not in b]
        only_here = [n for n in b if n not in a]
        if only_there:
            found.append(f"{label}s {', '.join(only_there[:4])} {there}, not here")
        if only_here:
            found.append(f"{label}s {', '.join(only_here[:4])} here, not {there}")
        for n in a:
            if n in b and a[n] != b[n]:
                found.append(f"{label} {n}: {a[n]!r} {there}, {b[n]!r} here")
    if not found:
        return None
    more = len(found) - 1
    return found[0] + (f" (and {more} more difference{'s' * (more > 1)})" if more else "")
