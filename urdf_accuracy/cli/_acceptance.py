"""``urdf-accuracy test``: a standard acceptance test predicted from the error model."""

from __future__ import annotations

import argparse
import json
import math

from .._outputs import check_output, write_text
from .._units import ZERO, format_number, parse_quantity
from ..error_model import load_errors
from ..exceptions import UrdfAccuracyError
from ..verification import (
    KINDS,
    ZERO_NOTE,
    PredictedTest,
    all_zero,
    circular_test,
    positioning_test,
    predict_errors,
    predict_tolerances,
    r_test,
)
from ._common import (
    add_machine_arguments,
    add_pose_argument,
    machine_from_args,
    pose_from_args,
    print_json,
    table,
    write_outputs,
)
from ._workspace_args import allocation_from_args

UM = 1e-6


def _um(value: float, digits: int = 4) -> str:
    """A length (m) in µm to ``digits`` figures; below 1 pm (rounding) 0; never an exponent."""
    return format_number(value / UM, digits, ZERO / UM, trim=True)


_POINTS = {"positioning": 11, "circular": 360, "rtest": 37}
_NAMES = {
    "positioning": "Positioning test (ISO 230-2 style, uni-directional)",
    "circular": "Circular test (ISO 230-4 style)",
    "rtest": "R-test of a rotary axis (ISO 10791-6 style)",
}


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the subcommand."""
    parser = subparsers.add_parser(
        "test",
        help="predict a standard acceptance test (positioning, circular, R-test)",
        description="Predict what a standard test shows, from given errors (exact) or from a "
        "mapping result's tolerances (first-order worst case and a Monte Carlo band): ISO 230-2 "
        "positioning of a linear axis, ISO 230-4 circular test in the plane of two linear axes, "
        "R-test of a rotary axis. Prints the figures and the trace with units.",
    )
    add_machine_arguments(parser)
    parser.add_argument("--kind", choices=KINDS, required=True, help="the test")
    parser.add_argument(
        "--axes",
        metavar="AXIS[,AXIS]",
        required=True,
        help="the axis (joint name or letter): one linear axis (positioning), two linear "
        "axes (circular, e.g. X,Y), one rotary axis (rtest)",
    )
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--errors", metavar="FILE", help="errors file (JSON or TOML, with units)")
    source.add_argument("--result", metavar="MAP.json", help="a mapping result (its tolerances)")
    parser.add_argument("--radius", help="circular: the ballbar's radius with a unit, e.g. 100mm")
    parser.add_argument(
        "--range",
        metavar="FIRST,LAST",
        help="positioning: the targets' span (e.g. --range=-200mm,200mm: with '=' where it "
        "starts with a minus); rtest: the angles (e.g. 0deg,360deg); default: the travel",
    )
    parser.add_argument(
        "--points",
        type=int,
        help="targets (positioning, default 11), points on the circle (default 360) or "
        "angles (rtest, default 37)",
    )
    add_pose_argument(parser)
    parser.add_argument(
        "--hold", action="store_true", help="rtest: hold the linear axes (default: they follow)"
    )
    parser.add_argument(
        "--frame",
        choices=("workpiece", "machine"),
        help="rtest: axes of the deviations (default workpiece: the sensor nest's)",
    )
    parser.add_argument(
        "--samples", type=int, default=1000, help="with --result: Monte Carlo draws (default 1000)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the draws (default 0)")
    parser.add_argument("--dist", choices=("uniform", "normal"), default="uniform")
    parser.add_argument("--k", type=float, help="with --dist normal: tolerance = k sigma (3)")
    parser.add_argument(
        "--level", type=float, default=0.95, help="share of the draws in the band (default 0.95)"
    )
    parser.add_argument("--plot", metavar="FILE.png", help="write the test's plot")
    parser.add_argument("--out", metavar="FILE.json", help="write the prediction as JSON (SI)")
    parser.add_argument("--json", action="store_true", help="print JSON (SI) instead of text")
    parser.set_defaults(func=run)


def _check_options(args: argparse.Namespace) -> None:
    only = {
        "--radius": (args.radius, ("circular",)),
        "--range": (args.range, ("positioning", "rtest")),
        "--hold": (args.hold or None, ("rtest",)),
        "--frame": (args.frame, ("rtest",)),
    }
    for option, (value, kinds) in only.items():
        if value is not None and args.kind not in kinds:
            raise UrdfAccuracyError(f"{option} applies to --kind {' or '.join(kinds)} only")
    if args.kind == "circular" and args.radius is None:
        raise UrdfAccuracyError("--kind circular needs --radius (e.g. --radius 100mm)")
    if args.k is not None and args.dist != "normal":
        raise UrdfAccuracyError("--k applies to --dist normal only")
    if args.errors and (
        args.samples != 1000 or args.seed or args.dist != "uniform" or args.level != 0.95
    ):
        raise UrdfAccuracyError("--samples, --seed, --dist and --level apply to --result only")


def _span(text: str | None, kind: str) -> tuple[float, float] | None:
    if text is None:
        return None
    parts = [p.strip() for p in text.split(",")]
    if len(parts) != 2:
        raise UrdfAccuracyError(
            f"--range {text!r}: write FIRST,LAST, e.g. -200mm,200mm or 0deg,90deg"
        )
    first, last = (parse_quantity(p, kind, "--range") for p in parts)  # type: ignore[arg-type]
    if not last > first:
        raise UrdfAccuracyError(f"--range {text!r}: the last value must be above the first")
    return first, last


def build_setup(machine, args: argparse.Namespace):
    """The test's setup from the arguments."""
    axes = [a.strip() for a in args.axes.split(",") if a.strip()]
    pose = pose_from_args(args.q, machine, args.q_convention)
    points = args.points if args.points is not None else _POINTS[args.kind]
    if args.kind == "positioning":
        if len(axes) != 1:
            raise UrdfAccuracyError(f"--kind positioning tests one axis, got --axes {args.axes}")
        return positioning_test(machine, axes[0], points, _span(args.range, "length"), pose)
    if args.kind == "circular":
        radius = parse_quantity(args.radius, "length", "--radius")
        return circular_test(machine, axes, radius, pose, points)
    if len(axes) != 1:
        raise UrdfAccuracyError(f"--kind rtest turns one axis, got --axes {args.axes}")
    return r_test(
        machine,
        axes[0],
        _span(args.range, "angle"),
        points,
        pose,
        synchronised=not args.hold,
        frame=args.frame or "workpiece",
    )


def run(args: argparse.Namespace) -> int:
    """Run the subcommand."""
    _check_options(args)
    inputs = [args.urdf, args.errors, args.result]
    if args.plot:
        check_output(args.plot, (".png",), "--plot", inputs)
    if args.out:
        check_output(args.out, (".json",), "--out", inputs)
    machine = machine_from_args(args)
    setup = build_setup(machine, args)
    if args.errors:
        result = predict_errors(machine, setup, load_errors(machine, args.errors))
        source = f"given errors {args.errors}"
    else:
        allocation = allocation_from_args(machine, args.result)
        result = predict_tolerances(
            machine,
            setup,
            allocation.tolerances,
            samples=args.samples,
            seed=args.seed,
            distribution=args.dist,
            k=3.0 if args.k is None else args.k,
            level=args.level,
        )
        source = f"tolerances of {args.result}"
    outputs = [
        ("Plot", args.plot, result.plot),
        ("JSON", args.out, lambda p: write_text(p, json.dumps(result.to_dict(), indent=2) + "\n")),
    ]
    if args.json:
        print_json(result.to_dict())
        return write_outputs(outputs, quiet=True)
    print(report(machine, result, source))
    return write_outputs(outputs)


def _position(value: float, kind: str) -> str:
    return f"{value * 1e3:.4g}" if kind == "length" else f"{math.degrees(value):.4g}"


def report(machine, result: PredictedTest, source: str) -> str:
    """The readable report: setup, figures, a sample of the trace, notes; units everywhere."""
    s = result.setup
    d = s.description
    lines = [f"{_NAMES[s.kind]} on machine {machine.name!r}, {source}"]
    if s.kind == "positioning":
        lines.append(
            f"Axis {d['axis']}: {d['targets']} targets from {d['span'][0] * 1e3:.4g} to "
            f"{d['span'][1] * 1e3:.4g} mm; other joints at {machine.format_positions(d['pose'])}"
        )
    elif s.kind == "circular":
        lines.append(
            f"Plane {d['axes'][0]}-{d['axes'][1]}, radius {d['radius'] * 1e3:.4g} mm, centre "
            f"at the tool point ({', '.join(f'{v * 1e3:.4g}' for v in d['centre'])}) mm of the "
            f"workpiece frame (pose {machine.format_positions(d['centre_pose'])}); "
            f"{d['points']} points, {d['direction']}"
        )
    else:
        follow = (
            f"linear axes {', '.join(d['linear_axes'])} follow the ball"
            if d["linear_axes"]
            else "other axes held"
        )
        lines.append(
            f"Axis {d['axis']} from {math.degrees(d['span'][0]):.4g} to "
            f"{math.degrees(d['span'][1]):.4g} deg in {d['points']} steps; ball at "
            f"({', '.join(f'{v * 1e3:.4g}' for v in d['ball'])}) mm of the workpiece frame "
            f"(pose {machine.format_positions(d['ball_pose'])}); {follow}; deviations in "
            f"{d['frame']} axes, zero at the first angle"
        )
    lines.append("")
    if result.source == "errors":
        rows = [[f.name, _um(f.value), f.description] for f in result.figures]
        lines.append(table(["figure", "value (µm)", "meaning"], rows))
    else:
        mc = result.monte_carlo
        rows = []
        for f in result.figures:
            p = f.percentiles or {}
            values = list(p.values())
            rows.append(
                [f.name, _um(f.worst_case)]
                + [_um(v) for v in values]
                + ([] if p else ["-"] * 4)
                + [f.description]
            )
        tails = (
            list((result.figures[0].percentiles or {}).keys())
            if result.figures[0].percentiles
            else ["p50", "p95", "p99", "extreme"]
        )
        lines.append(
            table(
                ["figure", "worst case (µm)"] + [f"MC {t} (µm)" for t in tails] + ["meaning"],
                rows,
            )
        )
        if mc:
            shape = f", tolerance = {mc['k']:g} sigma" if mc["distribution"] == "normal" else ""
            lines.append(
                f"Worst case: first order over the tolerance box (exact for these figures to "
                f"first order). Monte Carlo: {mc['samples']} draws ({mc['distribution']}"
                f"{shape}; seed {mc['seed']}), exact model; a minimum's tail is the low one."
            )
    lines += ["", _trace_table(result), ""]
    lines += [f"Note: {n}" for n in s.notes]
    if all_zero(result):
        lines.append("Note: " + ZERO_NOTE)
    return "\n".join(lines)


def _trace_table(result: PredictedTest) -> str:
    s = result.setup
    unit = "mm" if s.abscissa_kind == "length" else "deg"
    count = len(s.abscissa)
    step = max(1, math.ceil(count / 13))
    if s.kind == "circular" and count % 12 == 0:
        step = count // 12
    picks = list(range(0, count, step))
    if s.kind != "circular" and picks[-1] != count - 1:
        picks.append(count - 1)
    headers = [f"{s.abscissa_label} ({unit})"]
    if result.trace is not None:
        headers += [f"{c} (µm)" for c in s.columns]
    else:
        for c in s.columns:
            headers.append(f"{c}: worst case +- (µm)")
            if result.band is not None:
                headers.append(f"{c}: MC band (µm)")
    rows = []
    for i in picks:
        row = [_position(s.abscissa[i], s.abscissa_kind)]
        for c in range(len(s.columns)):
            if result.trace is not None:
                row.append(_um(result.trace[i, c]))
            else:
                row.append(_um(result.envelope[i, c]))
                if result.band is not None:
                    low, high = result.band[0, i, c], result.band[1, i, c]
                    row.append(f"{_um(low, 3)} .. {_um(high, 3)}")
        rows.append(row)
    shown = "" if step == 1 else f" (1 in {step} of {count} points)"
    return f"Trace{shown}:\n" + table(headers, rows)
