"""``urdf-accuracy errormap``: the tool position error over the workspace."""

from __future__ import annotations

import argparse

import numpy as np

from .._parameters import error_vector, read_errors_file
from ..workspace import error_map
from ._common import add_machine_arguments, machine_from_args, print_json, table, vector
from ._workspace_args import add_pose_set_arguments, allocation_from_args, poses_from_args


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    parser = subparsers.add_parser(
        "errormap",
        help="tool position error over the workspace",
        description="The tool position error over a grid or a seeded sample of the workspace: "
        "exact for given errors, or the first-order worst case of a mapping result's tolerances.",
    )
    add_machine_arguments(parser)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--errors", metavar="FILE", help="errors file (JSON or TOML, with units)")
    source.add_argument(
        "--result", metavar="MAP.json", help="a mapping result (its selected design)"
    )
    add_pose_set_arguments(parser)
    parser.add_argument("--plot", metavar="FILE.png", help="write a PNG of the error map")
    parser.add_argument("--json", action="store_true", help="print JSON (m)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the subcommand."""
    machine = machine_from_args(args)
    allocation = None
    if args.errors:
        errors = error_vector(machine, read_errors_file(args.errors), source=args.errors)
        poses = poses_from_args(machine, args)
        result = error_map(machine, poses, errors=errors)
    else:
        allocation = allocation_from_args(machine, args.result)
        poses = poses_from_args(machine, args, allocation)
        result = error_map(machine, poses, tolerances=allocation.tolerances)
    if args.plot:
        result.plot(args.plot)
    if args.json:
        print_json(result.to_dict())
        return 0
    what = (
        "exact error of the given errors"
        if result.kind == "errors"
        else (f"first-order worst case of the tolerances of {allocation.path}")
    )
    print(f"Tool position error over {len(poses)} poses ({what}), workpiece coordinates:")
    um = 1e-6
    rows = [
        [
            "max |dp_i| (um)",
            *[f"{v / um:.4g}" for v in result.max_per_axis],
            f"{result.max_magnitude / um:.4g}",
        ],
        [
            "RMS (um)",
            *[f"{v / um:.4g}" for v in result.rms_per_axis],
            f"{result.rms_magnitude / um:.4g}",
        ],
    ]
    print(table(["", "x", "y", "z", "|dp|" if result.kind == "errors" else "|dp| bound"], rows))
    worst = result.worst_pose
    print(
        f"Worst pose: {', '.join(f'{k}={v:.4g}' for k, v in worst.items())} (m, rad); tool at "
        f"{vector(result.tool_positions[result.worst_index], 1e-3)} mm, error "
        f"{vector(result.errors[result.worst_index], um)} um"
    )
    if result.kind == "worst_case":
        print(f"Accuracy (max over poses and axes): {np.max(result.worst_axis) / um:.4g} um")
    if args.plot:
        print(f"Plot written to {args.plot}")
    return 0
