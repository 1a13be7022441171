"""Exact solution of the tolerance formulation: a convex program per accuracy level.

For a level L: minimise ``sum_k a_k exp(-t_k / b_k)`` subject to ``|Jp| t <= L`` (every pose and
workpiece axis), ``|Jw| t <= orientation target`` and ``lower <= t <= upper``. The objective is
convex and smooth, the constraints linear: scipy's SLSQP finds the optimum. Only a few of the
thousands of rows are active, so rows are added as cuts: solve with a working set, add every
row the solution violates, repeat until none is violated (then the solution is optimal for the
full problem, since it is optimal for a relaxation and feasible for the whole).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from ._tolerance import ToleranceFormulation

_RELATIVE_TOLERANCE = 1e-9


@dataclass(frozen=True, eq=False)
class ExactFront:
    """The exact cost-accuracy front over a sweep of accuracy levels.

    Attributes:
        levels: The accuracy levels L (m), shape (L,).
        designs: The optimal tolerances at each level, shape (L, N), SI.
        objectives: ``(cost, accuracy)`` of each design, shape (L, 2).
    """

    levels: np.ndarray
    designs: np.ndarray
    objectives: np.ndarray

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ExactFront):
            return NotImplemented
        return all(
            np.array_equal(getattr(self, f), getattr(other, f)) for f in self.__dataclass_fields__
        )

    __hash__ = None  # type: ignore[assignment]


def solve_level(
    formulation: ToleranceFormulation,
    level: float,
    start: np.ndarray | None = None,
    rows_hint: set[int] | None = None,
) -> np.ndarray:
    """The cheapest tolerances (shape (N,), SI) whose worst-case accuracy is at most level.

    Args:
        formulation: The problem (bounds, cost, rows, orientation target).
        level: The position accuracy level (m), at least the accuracy at the tightest bounds.
        start: A starting design (SI), e.g. the solution of a nearby level.
        rows_hint: Rows to start the working set with (indices into the position rows, then
            the orientation rows), e.g. those of a nearby level; updated in place with the
            rows this solution needed.
    """
    f = formulation
    fixed = f.free | (f.upper <= f.lower)
    base = np.where(f.free, f.upper, f.lower)
    span = np.where(fixed, 0.0, f.upper - f.lower)
    k = ~fixed
    a, b = f.cost_model.a[k], f.cost_model.b[k]
    lo, sp = f.lower[k], span[k]

    blocks = [(f.position_rows, level)]
    if f.orientation_target is not None:
        blocks.append((f.orientation_rows, f.orientation_target))
    # Constraint rows in u (t = base + span u): R span u <= limit - R base.
    rows = np.vstack([R[:, k] * sp for R, _ in blocks])
    limits = np.concatenate([limit - R @ base for R, limit in blocks])
    scale = np.concatenate([np.full(len(R), max(limit, 1e-300)) for R, limit in blocks])
    rows, limits = rows / scale[:, None], limits / scale
    if not k.any():
        return base

    def cost(u: np.ndarray) -> tuple[float, np.ndarray]:
        e = a * np.exp(-(lo + sp * u) / b)
        return float(e.sum()), -(e / b) * sp

    u = np.clip((start[k] - lo) / sp, 0.0, 1.0) if start is not None else np.zeros(k.sum())
    # A row without room (the level is the accuracy of the tightest design) holds each of its
    # tolerances at the lower bound.
    pinned = (rows[limits <= 1e-12] > 0).any(axis=0)
    u[pinned] = 0.0
    box = [(0.0, 0.0) if p else (0.0, 1.0) for p in pinned]
    working = set(np.argsort(rows @ np.ones(k.sum()) - limits)[-3:].tolist())
    working |= set(np.argsort(rows @ u - limits)[-3:].tolist())
    working |= rows_hint or set()
    for _ in range(100):
        index = np.array(sorted(working))
        A, c = rows[index], limits[index]
        solution = minimize(
            cost,
            u,
            jac=True,
            method="SLSQP",
            bounds=box,
            constraints=[
                {"type": "ineq", "fun": lambda x, A=A, c=c: c - A @ x, "jac": lambda x, A=A: -A}
            ],
            options={"ftol": 1e-14, "maxiter": 1000},
        )
        u = np.clip(solution.x, 0.0, 1.0)
        violation = rows @ u - limits
        new = set(np.flatnonzero(violation > _RELATIVE_TOLERANCE).tolist()) - working
        if not new:
            break
        worst = sorted(new, key=lambda i: -violation[i])[:20]
        working |= set(worst)
    if rows_hint is not None:
        rows_hint.clear()
        rows_hint.update(int(i) for i in np.flatnonzero(rows @ u - limits > -1e-6))
    # SLSQP may end a hair outside: scale towards the tightest design (u = 0, feasible).
    load = rows @ u
    over = load > limits
    if over.any():
        u = u * float(np.min(limits[over] / load[over]))
    t = base.copy()
    t[k] = lo + sp * u
    return t


def exact_front(formulation: ToleranceFormulation, n_levels: int = 60) -> ExactFront:
    """The exact front over n_levels accuracy levels, from the tightest design to the target.

    The levels run from the accuracy at the tightest bounds to the smaller of the target and
    the accuracy at the loosest bounds (beyond it every design is dominated by the loosest).
    """
    f = formulation
    tight = f.anchor()
    loose = f.upper.copy()
    low = float(f.accuracy(tight))
    high = min(f.target, float(f.accuracy(loose)))
    feasible_loose = f.orientation_target is None or f.orientation(loose) <= f.orientation_target
    if high <= low:
        levels = np.array([low])
    else:
        levels = np.linspace(low, high, n_levels)
    designs = []
    start = tight
    hint: set[int] = set()
    for level in levels:
        if feasible_loose and level >= float(f.accuracy(loose)):
            t = loose.copy()
        else:
            t = solve_level(f, float(level), start, hint)
        designs.append(t)
        start = t
    designs = np.array(designs)
    F, _ = f.evaluate(designs)
    return ExactFront(levels=levels, designs=designs, objectives=F)
