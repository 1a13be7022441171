"""``urdf-accuracy info``: the machine's meta-action units and error parameters."""

from __future__ import annotations

import argparse

from .._machine import Machine
from .._parameters import COMPONENTS
from ._common import add_machine_arguments, machine_from_args, print_json, table, vector


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    parser = subparsers.add_parser(
        "info",
        help="list the meta-action units and error parameters",
        description="List the machine's meta-action units (movable joints), their chains and "
        "their error parameters.",
    )
    add_machine_arguments(parser)
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.set_defaults(func=run)


def info_dict(machine: Machine) -> dict[str, object]:
    """The machine summary as JSON-ready values (SI)."""
    return {
        "name": machine.name,
        "urdf": str(machine.path),
        "tool": machine.tool,
        "workpiece": machine.workpiece,
        "root": machine.root,
        "units": [
            {
                "name": u.name,
                "kind": u.kind,
                "axis": [float(a) for a in u.axis],
                "parent": u.parent,
                "chain": u.chain,
                "link": u.link,
                "axis_letter": u.axis_letter,
                "mimic": u.mimic,
                "limits": None if u.lower is None else [u.lower, u.upper],
            }
            for u in machine.units
        ],
        "parameters": [
            {"name": p.name, "iso_name": p.iso_name, "unit": p.si_unit} for p in machine.parameters
        ],
    }


def _limits(unit) -> str:
    if unit.lower is None:
        return "unbounded" if unit.mimic is None else f"mimics {unit.mimic}"
    if unit.is_linear:
        return f"{unit.lower * 1e3:g} .. {unit.upper * 1e3:g} mm"
    return f"{unit.lower * 57.29577951308232:.4g} .. {unit.upper * 57.29577951308232:.4g} deg"


def run(args: argparse.Namespace) -> int:
    """Run the subcommand."""
    machine = machine_from_args(args)
    if args.json:
        print_json(info_dict(machine))
        return 0
    print(f"Machine {machine.name!r} ({machine.path})")
    print(
        f"  tool frame: {machine.tool}    workpiece frame: {machine.workpiece}    "
        f"root (bed): {machine.root}"
    )
    print(f"\nMeta-action units ({machine.n_units}):")
    rows = [
        [
            u.index + 1,
            u.name,
            u.kind,
            vector(u.axis, 1.0, 3),
            u.axis_letter or "-",
            u.parent or "-",
            u.chain,
            _limits(u),
        ]
        for u in machine.units
    ]
    print(
        table(
            ["#", "unit", "kind", "axis (unit frame)", "ISO axis", "parent", "chain", "travel"],
            rows,
        )
    )
    print(
        f"\nError parameters ({len(machine.parameters)}; each a displacement of the unit's "
        "frame after its motion, in that frame):"
    )
    rows = [
        [
            p.name,
            p.iso_name or "-",
            p.si_unit,
            ("translation along " if p.kind == "length" else "rotation about ")
            + "xyz"[COMPONENTS.index(p.component) % 3],
        ]
        for p in machine.parameters
    ]
    print(table(["parameter", "ISO 230-1", "unit", "meaning"], rows))
    return 0
