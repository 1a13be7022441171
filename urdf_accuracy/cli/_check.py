"""``urdf-accuracy check``: Monte Carlo check of a mapping result with the exact model."""

from __future__ import annotations

import argparse
import math

from .._units import parse_quantity
from ..exceptions import UrdfAccuracyError
from ..workspace import MonteCarloResult, cluster_client, metric_label, monte_carlo_check
from ._common import add_machine_arguments, machine_from_args, print_json, table
from ._workspace_args import (
    Progress,
    add_monte_carlo_arguments,
    add_pose_set_arguments,
    allocation_from_args,
    monte_carlo_options,
    poses_from_args,
    target_from_args,
)

UM = 1e-6


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    parser = subparsers.add_parser(
        "check",
        help="Monte Carlo check of an allocation with the exact model",
        description="Draw machines within the tolerances of a mapping result (one draw of "
        "every error parameter is one machine) and compute the exact nonlinear tool error of "
        "each at every pose: the yield of machines whose worst pose meets the target, with its "
        "Wilson interval and the out-of-spec rate in ppm; the per-pose distribution, "
        "percentiles, and the first-order worst case and RSS estimate beside them. With "
        "--errors instead: one machine whose errors are known (measured or identified) against "
        "the target at every pose, with the exact model.",
    )
    add_machine_arguments(parser)
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--result", metavar="MAP.json", help="a mapping result")
    source.add_argument(
        "--errors",
        metavar="FILE",
        help="an errors file (TOML or JSON, e.g. written by identify --out): check this one "
        "machine against --target at every pose",
    )
    add_monte_carlo_arguments(parser, default_machines=1000)
    add_pose_set_arguments(parser, default_samples=200)
    parser.add_argument(
        "--target", help="position target with a unit, e.g. 10um (default: the result's)"
    )
    cluster = parser.add_mutually_exclusive_group()
    cluster.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="run the chunks of machines on this Dask distributed scheduler (tcp://host:8786; "
        'needs pip install -e ".[distributed]", and urdf_accuracy on the workers)',
    )
    cluster.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="start a local Dask cluster of N worker processes for the chunks",
    )
    parser.add_argument(
        "--chunk",
        type=int,
        metavar="M",
        help="machines per chunk (default 8192, fewer with many poses)",
    )
    parser.add_argument(
        "--no-screening",
        dest="screening",
        action="store_false",
        help="evaluate every machine with the exact model (the same counts, slower)",
    )
    parser.add_argument("--json", action="store_true", help="print JSON (m, rad)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the subcommand."""
    machine = machine_from_args(args)
    if args.errors is not None:
        return _check_errors(machine, args)
    allocation = allocation_from_args(machine, args.result)
    options = monte_carlo_options(args, allocation)
    poses = poses_from_args(machine, args, allocation)
    target = target_from_args(args.target, allocation)
    if args.chunk is not None and args.chunk < 1:
        raise UrdfAccuracyError(f"--chunk must be at least 1 machine, got {args.chunk}")
    with cluster_client(args.scheduler, args.workers) as client:
        result = monte_carlo_check(
            machine,
            allocation.tolerances,
            poses,
            target,
            orientation_target=allocation.orientation_target,
            seed=args.seed,
            progress=Progress("Monte Carlo", not args.json),
            client=client,
            chunk=args.chunk,
            screening=args.screening,
            **options,
        )
    if args.json:
        print_json(result.to_dict())
        return 0
    print(monte_carlo_text(result, str(allocation.path), len(machine.parameters)))
    return 0


def _check_errors(machine, args: argparse.Namespace) -> int:
    """``check --errors``: the exact tool error of one known machine at every pose."""
    import numpy as np

    from ..error_model import load_errors
    from ..workspace import error_map

    if args.target is None:
        raise UrdfAccuracyError("--errors needs --target, the position target with a unit (10um)")
    given = [
        option
        for option, value in (
            ("--scheduler", args.scheduler),
            ("--workers", args.workers),
            ("--chunk", args.chunk),
            ("--no-screening", None if args.screening else True),
        )
        if value is not None
    ]
    if given:
        raise UrdfAccuracyError(
            f"{', '.join(given)}: options of the Monte Carlo of a --result; --errors checks one "
            "known machine at every pose, without drawing machines"
        )
    target = parse_quantity(args.target, "length", "--target")
    errors = load_errors(machine, args.errors)
    poses = poses_from_args(machine, args)
    emap = error_map(machine, poses, errors=errors)
    per_pose = emap.magnitude if args.metric == "distance" else np.abs(emap.errors).max(axis=1)
    worst = int(np.argmax(per_pose))
    passed = bool(per_pose[worst] <= target)
    if args.json:
        print_json(
            {
                "errors": str(args.errors),
                "metric": args.metric or "axis",
                "target": target,
                "poses": len(poses),
                "worst": float(per_pose[worst]),
                "worst_pose": emap.poses[worst],
                "within_target": float(np.mean(per_pose <= target)),
                "meets_target": passed,
            }
        )
        return 0
    print(
        f"Check of {args.errors} (one machine, exact model) at {len(poses)} poses: tool error = "
        f"{metric_label(args.metric or 'axis')}; target {target / UM:.4g} µm"
    )
    print(
        f"worst {per_pose[worst] / UM:.4g} µm at {machine.format_positions(emap.poses[worst])}; "
        f"{100 * np.mean(per_pose <= target):.1f} % of the poses within target: "
        + ("meets the target" if passed else "does NOT meet the target")
    )
    return 0


def _percent(share: float) -> str:
    """A share in %, with the decimals that show its distance from 100 % (2 figures)."""
    missing = 100.0 * (1.0 - share)
    decimals = 1 if missing <= 0 else min(8, max(1, 1 - math.floor(math.log10(missing))))
    return f"{100.0 * share:.{decimals}f}"


def decision_text(result: MonteCarloResult) -> str:
    """The decision block: target and metric, machines, yield, out-of-spec rate, exact model."""
    orientation = (
        f", orientation {result.orientation_target * 1e6:.4g} µrad"
        if result.orientation_target is not None
        else ""
    )
    failures, trials = result.n_failed, result.n_trials
    low, high = (1.0 - v / 1e6 for v in reversed(result.out_of_spec_interval_ppm))
    if failures == 0:
        low = 1.0 - result.out_of_spec_upper_ppm / 1e6
    what = "machines" if result.sampling == "machines" else "pose-samples"
    interval = f"{_percent(low)} .. {_percent(high)} %"
    if failures == 0:
        interval = f">= {_percent(low)} %"
    rows = [
        ("target", f"{result.target / UM:.4g} µm{orientation}; tool error = "
         f"{metric_label(result.metric)} (metric {result.metric})"),
        ("machines", f"{result.n_samples:,} ({result.describe_distribution()}; seed "
         f"{result.seed}) at {result.n_poses} poses"
         if result.sampling == "machines"
         else f"{result.n_poses} poses x {result.n_samples:,} draws, redrawn at every pose"),
        ("yield", f"{_percent(result.yield_)} % of {trials:,} {what} within target "
         f"(95 %: {interval})"),
        ("out of spec", result.out_of_spec_text),
    ]  # fmt: skip
    if result.sampling == "machines" and result.n_exact is not None:
        if result.screening:
            bound = result.largest_bound or 0.0
            exact = (
                f"{result.n_exact:,} of {result.n_samples:,} machines needed it; the others "
                f"certified by the first order (remainder bound <= {bound * 1e9:.3g} nm)"
            )
        else:
            exact = f"every machine ({result.n_samples:,}; no screening)"
        rows.append(("exact model", exact))
    width = max(len(name) for name, _ in rows)
    return "\n".join(["Decision"] + [f"  {name:<{width}}  {text}" for name, text in rows])


def monte_carlo_text(result: MonteCarloResult, source: str, n_parameters: int) -> str:
    """The text report of a Monte Carlo check."""
    low, high = result.confidence_interval
    drawn = result.describe_distribution()
    if result.sampling == "machines":
        head = (
            f"Monte Carlo check of {source}: {result.n_samples} machines, each one draw of all "
            f"{n_parameters} error parameters ({drawn}; seed {result.seed}), exact model at "
            f"{result.n_poses} poses"
        )
        trials = f"{result.n_samples} machines"
    else:
        head = (
            f"Monte Carlo check of {source}: {result.n_poses} poses x {result.n_samples} draws, "
            f"errors redrawn at every pose ({drawn}; seed {result.seed}), exact model"
        )
        trials = f"{result.n:,} pose-samples"
    lines = [
        decision_text(result),
        "",
        head,
        f"Tool error = {metric_label(result.metric)} (metric {result.metric}); target "
        f"{result.target / UM:.4g} µm"
        + (
            f", orientation {result.orientation_target * 1e6:.4g} µrad"
            if result.orientation_target is not None
            else ""
        ),
        f"Yield within target ({result.yield_meaning}): {100 * result.yield_:.3f} %  "
        f"(95 % Wilson CI {_interval_text(low, high)} %, over {trials})",
    ]
    if result.sampling == "machines":
        if result.n_kept < result.n_samples:
            lines.append(
                f"Percentiles below: of the first {result.n_kept:,} machines, evaluated exactly "
                "at every pose"
            )
        lines.append(
            f"Per-pose distribution (one machine at one pose, {result.n:,} pose-samples; "
            f"not independent, so no interval): {100 * result.pose_yield:.3f} % within target"
        )
    lines.append("")
    if result.sampling == "machines":
        headers = ["statistic", "machine at its worst pose (µm)", "per pose (µm)"]
        rows = [
            [name, f"{value / UM:.4g}", f"{result.pose_percentiles[name] / UM:.4g}"]
            for name, value in result.percentiles.items()
        ]
        blank = ["", ""]
    else:
        headers = ["statistic", "per pose (µm)"]
        rows = [[name, f"{value / UM:.4g}"] for name, value in result.percentiles.items()]
        blank = [""]
    bound = "" if result.metric == "axis" else " (upper bound)"
    rows += [
        [f"first-order worst case{bound}", f"{result.first_order_worst_case / UM:.4g}", *blank][
            : len(headers)
        ],
        ["RSS estimate (3 sigma)", f"{result.rss_estimate / UM:.4g}", *blank][: len(headers)],
    ]
    lines.append(table(headers, rows))
    return "\n".join(lines)


def _interval_text(low: float, high: float) -> str:
    """An interval of shares as percentages, with the decimals that tell its ends apart.

    Three decimals, more (up to eight) where three would print a wider interval as one value:
    ``99.99962 .. 100.00000`` rather than ``100.000 .. 100.000``.
    """
    decimals = 3
    while (
        decimals < 8 and low != high and f"{100 * low:.{decimals}f}" == f"{100 * high:.{decimals}f}"
    ):
        decimals += 1
    return f"{100 * low:.{decimals}f} .. {100 * high:.{decimals}f}"
