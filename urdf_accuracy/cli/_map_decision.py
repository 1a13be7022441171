"""The decision block that leads the terminal output of ``urdf-accuracy map``.

The same facts, in the same words, as the first screen of the report: the target and its
metric, the selected design's cost and accuracy in that metric, its distance to the exact
optimum or the optimality bound, the tolerances at a bound (optimised ones only), the worst
pose with its ties and, for a catalogue allocation, the parts. The machine yield needs the
Monte Carlo check, which ``map`` does not run: the block names the command that does.
"""

from __future__ import annotations

from collections.abc import Mapping

from .._units import format_number, format_si
from ..machine import Machine
from ..mapping import MappingResult

#: The target's metric in a few words (as the report's decision).
METRIC_SHORT = {"axis": "per-axis", "distance": "|dp|"}
#: Binding constraints within this fraction of the largest tie with it.
TIE = 1e-6


def chain_pose(machine: Machine | None, pose: Mapping[str, float]) -> str:
    """A pose with units, only the joints on the tool and workpiece chains (others counted)."""
    if machine is None:
        return ", ".join(f"{k} = {format_number(v, 4)}" for k, v in pose.items()) + " (SI)"
    on = {u.name for u in machine.units if u.chain in ("tool", "workpiece")}
    shown = {k: v for k, v in pose.items() if k in on} if on else dict(pose)
    off = len(pose) - len(shown)
    return machine.format_positions(shown) + (
        f" ({off} joints off the chains not shown)" if off else ""
    )


def optimality_line(result: MappingResult) -> str | None:
    """How far the selected design can be from the cheapest meeting the target."""
    exact = result.exact_at_target
    if exact is not None and exact.get("gap_percent") is not None:
        return (
            f"{exact['gap_percent']:.2f} % above the exact optimum at the target "
            f"(cost {format_number(exact['cost'], 6)})"
        )
    reference = getattr(result.details, "reference", None) or {}
    if reference.get("method") == "milp" and reference.get("gap") is not None:
        return (
            f"at most {100 * reference['gap']:.2f} % above the optimum (mixed-integer bound: "
            f"no selection meeting the target costs less than "
            f"{format_number(reference['lower_bound'], 6)})"
        )
    if reference.get("method") == "enumeration" and reference.get("cheapest_objectives"):
        best = float(reference["cheapest_objectives"][0])
        cost = float(result.selected.objectives["cost"])
        return (
            f"{100 * (cost - best) / best:.2f} % above the optimum, the cheapest of all "
            f"{reference.get('n_combinations')} grade combinations ({format_number(best, 6)})"
        )
    return None


def status_counts(result: MappingResult) -> str:
    """Tolerances at a bound, over the optimised ones only (graded and left out apart)."""
    excluded = set(result.excluded.get("parameters") or ())
    parts = getattr(result.details, "parts", ()) or ()
    graded = {name for p in parts for name in getattr(p, "sets", ())}
    counts: dict[str, int] = {}
    for name, status in result.bound_status.items():
        if name in excluded or name in graded:
            continue
        counts[status] = counts.get(status, 0) + 1
    optimised = sum(counts.values())
    text = (
        f"{counts.get('lower', 0)} at their lower bound, {counts.get('upper', 0)} at their upper "
        f"bound, {counts.get('free', 0)} between, of {optimised} optimised"
    )
    if graded:
        text += f"; {len(graded)} set by the grades of {len(parts)} parts"
    if excluded:
        reasons: dict[str, int] = {}
        for name in excluded:
            why = (result.excluded.get("reasons") or {}).get(name, "no effect on the tool")
            reasons[why] = reasons.get(why, 0) + 1
        why = "; ".join(f"{n}: {r}" for r, n in reasons.items())
        text += f"; {len(excluded)} not optimised, held at their upper bound ({why})"
    return text


def worst_line(result: MappingResult, machine: Machine | None) -> str | None:
    """The worst binding constraint, and how many more tie with it."""
    binding = result.binding
    if not binding:
        return None
    first = binding[0]
    value = float(first["value"])
    ties = sum(1 for b in binding[1:] if float(b["value"]) >= value * (1 - TIE)) if value else 0
    axis = str(first["axis"])
    along = f" along {axis}" if axis in ("x", "y", "z") else f" ({axis})"
    more = f" (tied with {ties} more pose-axis constraints)" if ties else ""
    return chain_pose(machine, first["pose"]) + along + more  # type: ignore[arg-type]


def decision_lines(result: MappingResult, machine: Machine | None, out: str | None) -> list[str]:
    """The decision block, a few lines, every figure in the target's metric."""
    target = result.target
    metric = result.metric or "axis"
    short = METRIC_SHORT.get(metric, metric)
    value = float(target["value"])
    objectives = result.selected.objectives
    accuracy = float(objectives["accuracy"])
    met = "meets the target" if accuracy <= value * (1 + 1e-9) else "ABOVE the target"
    lines = [
        f"Decision: target {format_si(value, 'length')} {short} (metric {metric}) over "
        f"{result.settings.get('n_poses', len(result.poses or ()))} poses",
        f"  selected design: cost {format_number(objectives['cost'], 6)} cost units, accuracy "
        f"{format_si(accuracy, 'length')} {short} ({met})",
    ]
    optimum = optimality_line(result)
    if optimum:
        lines.append(f"  optimality: {optimum}")
    lines.append(f"  tolerances: {status_counts(result)}")
    worst = worst_line(result, machine)
    if worst:
        lines.append(f"  worst pose: {worst}")
    why = _zero_parts_why(result, machine)
    for p in getattr(result.details, "parts", ()) or ():
        sets = ", ".join(getattr(p, "sets", ())) or "-"
        label = f"{p.unit}.{p.part}"
        lines.append(
            f"  part {label}: {p.grade}, sets {sets}, price "
            f"{format_number(p.price, 4)} ({100 * p.cost_share:.1f} %), at the worst pose "
            f"{format_si(p.contribution, 'length')}" + (f" ({why[label]})" if label in why else "")
        )
    machine_file = result.settings.get("machine", "MACHINE")
    check = f"urdf-accuracy check {machine_file} --result {out}" if out else "urdf-accuracy check"
    lines.append(f"  machine yield: not computed by map; run {check} (or report)")
    return lines


def _zero_parts_why(result: MappingResult, machine: Machine | None) -> dict[str, str]:
    """Why each part that adds nothing at the worst pose is there, as the report says it.

    ``{"unit.part": reason}`` for a catalogue allocation's parts that add 0 at the worst
    pose (binds elsewhere, the loosest grade offered, ...:
    :func:`urdf_accuracy.workspace._report_facts.part_roles`); empty for other results.
    """
    parts = getattr(result.details, "parts", ()) or ()
    if machine is None or not result.binding or all(p.contribution > 1e-12 for p in parts):
        return {}
    from ..mapping import design_values
    from ..workspace import part_roles

    content = result.to_dict()
    values, _ = design_values(machine, content, force=True)
    worst, *others = result.binding
    roles = part_roles(machine, content, values, worst["pose"], worst["axis"], others)
    return {
        r.label: r.why.removeprefix("0 at the worst pose; ") for r in roles if r.at_worst <= 1e-12
    }
