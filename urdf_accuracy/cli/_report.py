"""``urdf-accuracy report``: one self-contained HTML page on a mapping result."""

from __future__ import annotations

import argparse

from .._outputs import check_output_folder
from ..exceptions import UrdfAccuracyError
from ..workspace import write_report
from ._common import add_machine_arguments, machine_from_args
from ._workspace_args import (
    add_pose_set_arguments,
    allocation_from_args,
    poses_from_args,
    target_from_args,
)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    parser = subparsers.add_parser(
        "report",
        help="HTML report of a mapping result",
        description="Write one self-contained HTML page: machine summary, FMA tree, mapped "
        "accuracy table, Pareto front, error map, contributions, Monte Carlo check, error screw.",
    )
    add_machine_arguments(parser)
    parser.add_argument("--result", metavar="MAP.json", required=True, help="a mapping result")
    parser.add_argument("--out", metavar="DIR", required=True, help="folder of the report")
    parser.add_argument("--samples", type=int, default=500, help="Monte Carlo draws per pose")
    parser.add_argument("--target", help="position target with a unit (default: the result's)")
    add_pose_set_arguments(parser, default_samples=200)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the subcommand."""
    check_output_folder(args.out, "--out", "report.html")
    if args.samples < 1:
        raise UrdfAccuracyError(f"--samples must be at least 1, got {args.samples}")
    machine = machine_from_args(args)
    allocation = allocation_from_args(machine, args.result)
    poses = poses_from_args(machine, args, allocation)
    target = target_from_args(args.target, allocation)
    path = write_report(
        machine, allocation, args.out, poses, target, samples=args.samples, seed=args.seed
    )
    print(f"Report written to {path}")
    return 0
