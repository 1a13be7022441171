"""``urdf-accuracy check``: Monte Carlo check of a mapping result with the exact model."""

from __future__ import annotations

import argparse

from ..exceptions import UrdfAccuracyError
from ..workspace import monte_carlo_check
from ._common import add_machine_arguments, machine_from_args, print_json, table
from ._workspace_args import (
    Progress,
    add_pose_set_arguments,
    allocation_from_args,
    poses_from_args,
    target_from_args,
)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    parser = subparsers.add_parser(
        "check",
        help="Monte Carlo check of an allocation with the exact model",
        description="Draw errors within the tolerances of a mapping result and compute the exact "
        "nonlinear tool error at sampled poses: the yield within target, percentiles, and the "
        "first-order worst case and RSS estimate beside them.",
    )
    add_machine_arguments(parser)
    parser.add_argument("--result", metavar="MAP.json", required=True, help="a mapping result")
    parser.add_argument(
        "--samples", type=int, default=1000, help="error draws per pose (default 1000)"
    )
    add_pose_set_arguments(parser, default_samples=200)
    parser.add_argument(
        "--dist",
        choices=("uniform", "normal"),
        default="uniform",
        help="distribution within the tolerances (default uniform)",
    )
    parser.add_argument(
        "--k",
        type=float,
        default=None,
        help="with --dist normal: the tolerance is k sigma (default 3)",
    )
    parser.add_argument(
        "--target", help="position target with a unit, e.g. 10um (default: the result's)"
    )
    parser.add_argument("--json", action="store_true", help="print JSON (m, rad)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the subcommand."""
    if args.samples < 1:
        raise UrdfAccuracyError(f"--samples must be at least 1, got {args.samples}")
    if args.k is not None and args.dist != "normal":
        raise UrdfAccuracyError("--k applies to --dist normal only (uniform draws fill [-t, t])")
    machine = machine_from_args(args)
    allocation = allocation_from_args(machine, args.result)
    poses = poses_from_args(machine, args, allocation)
    target = target_from_args(args.target, allocation)
    result = monte_carlo_check(
        machine,
        allocation.tolerances,
        poses,
        target,
        samples=args.samples,
        distribution=args.dist,
        k=3.0 if args.k is None else args.k,
        orientation_target=allocation.orientation_target,
        seed=args.seed,
        progress=Progress("Monte Carlo", not args.json),
    )
    if args.json:
        print_json(result.to_dict())
        return 0
    um = 1e-6
    low, high = result.confidence_interval
    shape = f", tolerance = {result.k:g} sigma" if result.distribution == "normal" else ""
    print(
        f"Monte Carlo check of {allocation.path}: {result.n_poses} poses x {result.n_samples} "
        f"draws ({result.distribution}{shape}; seed {result.seed})"
    )
    print(f"Tool error = max over workpiece axes of |dp_i|; target {target / um:.4g} um")
    print(
        f"Yield within target: {100 * result.yield_:.3f} %  "
        f"(95 % CI {100 * low:.3f} .. {100 * high:.3f} %)\n"
    )
    rows = [[name, f"{value / um:.4g}"] for name, value in result.percentiles.items()]
    rows += [
        ["first-order worst case", f"{result.first_order_worst_case / um:.4g}"],
        ["RSS estimate (3 sigma)", f"{result.rss_estimate / um:.4g}"],
    ]
    print(table(["statistic", "tool error (um)"], rows))
    return 0
