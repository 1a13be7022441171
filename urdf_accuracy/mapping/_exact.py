"""Exact solution of the tolerance formulation: a separable convex program per accuracy level.

For a level L: minimise ``C(t) = sum_k a_k exp(-t_k / b_k)`` subject to the position rows
``A_p t <= L``, the orientation rows ``A_w t <= orientation target`` and
``lower <= t <= upper`` (every row entry >= 0). The objective is separable and strictly
convex, the constraints linear, so the problem has a concave dual in the row multipliers
``mu >= 0``: with ``g = A^T mu``, the Lagrangian's minimiser is, tolerance by tolerance,

    t_k(g_k) = clip(b_k log(a_k / (b_k g_k)), lower_k, upper_k)    (upper_k where g_k = 0),

and the dual ``q(mu) = sum_k [a_k exp(-t_k / b_k) + g_k t_k] - mu . c`` has the gradient
``A t(mu) - c`` and the Hessian ``-A diag(dt/dg) A^T``. :class:`ExactSolver` maximises q by a
projected Newton method on the rows that carry a multiplier or are violated (a few dozen of
the thousands), with a backtracking line search; its stopping test is the duality gap
``C(t) - q(mu) = -mu . (A t - c)`` and the largest violation, both relative 1e-10. The front's
levels are solved together, in one batched Newton method (:mod:`._exact_batch`: the same
steps for every level at once; docs/benchmarks.md has its time beside the sweep's); the sweep
before it, from the loosest level to the tightest, each level warm-started from the
multipliers of the last, is ``front(..., batched=False)``. The multipliers give the
slope of the exact front: ``dC*/dL = -sum of the position rows' multipliers`` (cost units per
m).

A row with no room at the lower bounds (the level of the tightest design) pins its
tolerances to their lower bounds. A level the Newton method does not finish in
:data:`MAX_ITERATIONS` is solved by scipy's SLSQP on a growing working set of rows
(:func:`._slsqp.solve_level_slsqp`, the method used before, also the tests' reference).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ._exact_level import (
    _ADD,
    _INNER_ITERATIONS,
    _TOLERANCE,
    MAX_ITERATIONS,
    DualMap,
    LevelSolution,
)

if TYPE_CHECKING:
    from ._tolerance import ToleranceFormulation


@dataclass(frozen=True, eq=False)
class ExactFront:
    """The exact cost-accuracy front over a sweep of accuracy levels.

    Attributes:
        levels: The accuracy levels L (m), increasing, shape (L,).
        designs: The optimal tolerances at each level, shape (L, N), SI.
        objectives: ``(cost, accuracy)`` of each design, shape (L, 2).
        slopes: ``dC*/dL`` at each level (cost units per m; NaN where unknown), shape (L,).
        fallbacks: Levels that SLSQP solved (the Newton method did not finish).
        batched: Levels the batched Newton method solved (the others were solved alone).
    """

    levels: np.ndarray
    designs: np.ndarray
    objectives: np.ndarray
    slopes: np.ndarray
    fallbacks: int = 0
    batched: int = 0

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ExactFront):
            return NotImplemented
        return all(
            np.array_equal(getattr(self, f), getattr(other, f)) for f in self.__dataclass_fields__
        )

    __hash__ = None  # type: ignore[assignment]


#: The most (levels x rows) entries of one batch of levels (16 MB an array of them):
#: head_table_5axis at 10,000 poses (30,005 rows) solves its 200 levels in batches of 66,
#: 300 MiB at the reference's peak instead of 508 for one batch.
BATCH_ENTRIES = 2_000_000
#: The fewest levels of a batch (however many rows).
MIN_BATCH = 16


class ExactSolver:
    """Solves a tolerance formulation at any accuracy level (see the module docstring)."""

    def __init__(self, formulation: ToleranceFormulation):
        f = formulation
        self.formulation = f
        self.variable = ~f.fixed
        k = self.variable
        self.a, self.b = f.cost_model.a[k], f.cost_model.b[k]
        self.lo, self.up = f.lower[k], f.upper[k]
        blocks = [f.position_rows.matrix]
        if f.orientation_target is not None:
            blocks.append(f.orientation_rows.matrix)
        full = np.vstack(blocks) if blocks else np.zeros((0, len(k)))
        self.n_position = len(f.position_rows)
        self.rows = full[:, k]
        self.fixed_load = full[:, ~k] @ f.anchor()[~k]
        #: The Newton steps' damping, carried from level to level.
        self.damping = 1e-10

    def limits(self, level: float) -> np.ndarray:
        """The rows' room ``c`` at a level, after the held tolerances' share."""
        return self.limits_at(np.array([float(level)]))[0]

    def limits_at(self, levels: np.ndarray) -> np.ndarray:
        """The rows' room at each of the levels (m), shape (L, R)."""
        f = self.formulation
        levels = np.asarray(levels, dtype=float)
        limit = np.repeat(levels[:, None], len(self.rows), axis=1)
        if f.orientation_target is not None:
            limit[:, self.n_position :] = f.orientation_target
        return limit - self.fixed_load

    def design(self, t: np.ndarray) -> np.ndarray:
        """The full design (N,) of the searched tolerances t."""
        out = self.formulation.anchor().copy()
        out[self.variable] = t
        return out

    def designs(self, T: np.ndarray) -> np.ndarray:
        """The full designs (K, N) of the searched tolerances T, shape (K, n)."""
        out = np.repeat(self.formulation.anchor()[None], len(T), axis=0)
        out[:, self.variable] = T
        return out

    def solve(self, level: float, start: np.ndarray | None = None) -> LevelSolution:
        """The cheapest design at a level.

        Args:
            level: The position accuracy level (m), at least the accuracy of the tightest
                design.
            start: Multipliers to start from (those of a nearby level), shape (R,).
        """
        f = self.formulation
        c = self.limits(level)
        n_rows = len(c)
        mu = np.zeros(n_rows) if start is None else np.array(start, dtype=float)
        if not self.variable.any() or np.all(self.rows @ self.up <= c):
            t = self.up.copy() if self.variable.any() else self.up
            design = self.design(t)
            return LevelSolution(level, design, float(f.cost_model.cost(design)),
                                 np.zeros(n_rows), 0.0, "bounds")  # fmt: skip
        room = c - self.rows @ self.lo
        pinned_rows = room <= 1e-12 * np.maximum(np.abs(c), 1e-300)
        pinned = (self.rows[pinned_rows] > 0).any(axis=0)
        solved = _newton(self, c, mu, pinned)
        if solved is None:
            from ._slsqp import solve_level_slsqp

            t = solve_level_slsqp(f, level).copy()[self.variable]
            design = self.design(t)
            return LevelSolution(level, design, float(f.cost_model.cost(design)),
                                 np.zeros(n_rows), None, "slsqp")  # fmt: skip
        t, mu = solved
        design = self.design(t)
        slope = None if pinned.any() else -float(mu[: self.n_position].sum())
        return LevelSolution(level, design, float(f.cost_model.cost(design)), mu, slope, "newton")

    def levels(self, n_levels: int) -> np.ndarray:
        """The levels of the front (m, increasing): from the tightest design to the target.

        They run from the accuracy at the tightest bounds to the smaller of the target and the
        accuracy at the loosest bounds (beyond it every design is dominated by the loosest).
        """
        f = self.formulation
        low = float(f.accuracy(f.anchor()))
        high = min(f.target, float(f.accuracy(f.upper)))
        return np.array([low]) if high <= low else np.linspace(low, high, n_levels)

    def front(self, n_levels: int, batched: bool = True) -> ExactFront:
        """The exact front over n_levels :meth:`levels`.

        Args:
            n_levels: Levels of the front.
            batched: The levels in batched Newton methods (:mod:`._exact_batch`: all at once,
                or, where levels x rows exceeds :data:`BATCH_ENTRIES`, in consecutive batches
                of at least :data:`MIN_BATCH` levels, so that memory stays bounded); False:
                one :meth:`solve` after the other from the loosest level down, each
                warm-started from the last (the method before: the same costs to 1e-9; its
                designs stop a few 1e-9 of themselves from the optimum in a tolerance the
                cost hardly depends on, the batch's within 1e-10: at 200 levels on the
                bundled machines, both metrics, with and without an orientation target, at
                most 5.5e-9 and 8.7e-11 against the optimum solved to a 1000 times tighter
                stopping test).
        """
        f = self.formulation
        levels = self.levels(n_levels)
        if batched:
            from ._exact_batch import solve_levels

            # batches of levels whose (levels, rows) arrays stay within BATCH_ENTRIES
            size = max(MIN_BATCH, BATCH_ENTRIES // max(len(self.rows), 1))
            solutions, n_batched = [], 0
            for start in range(0, len(levels), size):
                batch, solved = solve_levels(self, levels[start : start + size])
                solutions += batch
                n_batched += solved
        else:
            solutions, n_batched = [], 0
            mu = None
            for level in levels[::-1]:
                solution = self.solve(float(level), mu)
                solutions.append(solution)
                if solution.method == "newton":
                    mu = solution.multipliers
            solutions.reverse()
        designs = np.array([s.design for s in solutions])
        F, _ = f.evaluate(designs)
        slopes = np.array([np.nan if s.slope is None else s.slope for s in solutions])
        fallbacks = sum(s.method == "slsqp" for s in solutions)
        return ExactFront(levels, designs, F, slopes, fallbacks, n_batched)


def _newton(solver: ExactSolver, c: np.ndarray, mu: np.ndarray, pinned: np.ndarray):
    """Maximise the dual; ``(t, mu)`` (mu unscaled, per row), or None if unfinished.

    An outer loop adds the most violated rows to a working set W (cuts); the inner loop
    maximises the dual of the rows of W by projected Newton steps with a line search.
    """
    k = ~pinned
    a, b, lo, up = solver.a[k], solver.b[k], solver.lo[k], solver.up[k]
    rows = solver.rows[:, k]
    fixed_t = solver.lo[pinned]
    c = c - solver.rows[:, pinned] @ fixed_t
    live = c > 1e-12 * max(float(np.abs(c).max()), 1e-300)  # pinned rows drop out
    scale = np.where(live, c, 1.0)
    A = np.where(live[:, None], rows / scale[:, None], 0.0)  # rows / room: limits 1
    m = np.where(live, mu * scale, 0.0)
    dual = _Dual(a, b, lo, up, solver.damping)
    working = np.flatnonzero(m > 0)
    iterations = 0
    while iterations < MAX_ITERATIONS:
        t = dual.t(A[working].T @ m[working])
        r = np.where(live, A @ t - 1.0, -np.inf)
        r[working] = -np.inf
        violated = np.flatnonzero(r > _TOLERANCE)
        if not violated.size and iterations:
            out = np.empty(len(solver.lo))
            out[pinned] = fixed_t
            out[k] = _feasible(t, lo, A, live)
            return out, np.where(live, m / scale, 0.0)
        worst = violated[np.argsort(-r[violated])][:_ADD]
        member = np.zeros(len(r), dtype=bool)  # the union (np.union1d imports numpy.ma)
        member[working[m[working] > 0]] = member[worst] = True
        working = np.flatnonzero(member)
        used = dual.maximise(A[working], m, working)
        if used is None:
            return None
        solver.damping = dual.damping
        iterations += used
    return None


class _Dual(DualMap):
    """The dual of the rows of a working set: t(g) (:class:`DualMap`), q(mu), its maximisation."""

    def __init__(self, a, b, lo, up, damping: float = 1e-10):
        super().__init__(a, b, lo, up)
        #: The Levenberg-Marquardt damping, relative to the largest curvature.
        self.damping = damping

    def q(self, AW: np.ndarray, mW: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        g = AW.T @ mW
        t = self.t(g)
        return float((self.a * np.exp(-t / self.b)).sum() + g @ t - mW.sum()), g, t

    def maximise(self, AW: np.ndarray, m: np.ndarray, working: np.ndarray) -> int | None:
        """Projected Newton on the rows of W (updates m in place); iterations, or None."""
        mW = m[working].copy()
        q, g, t = self.q(AW, mW)
        damping = self.damping
        for iteration in range(1, _INNER_ITERATIONS + 1):
            r = AW @ t - 1.0
            kkt = np.where(mW > 0, np.abs(r), np.maximum(r, 0.0))
            if kkt.max(initial=0.0) <= _TOLERANCE:
                m[working] = mW
                self.damping = damping
                return iteration
            # Newton on the rows with a multiplier; once they hold, with the most violated
            # of the others (a violated row is often met once the active ones are).
            free = mW > 0
            if np.abs(r[free]).max(initial=0.0) <= 0.1 * kkt.max():
                candidates = np.flatnonzero(~free & (r > _TOLERANCE))
                if candidates.size:
                    free[candidates[np.argmax(r[candidates])]] = True
            tau = self.tau(g)
            inside = (self.lo < tau) & (tau < self.up)
            curvature = np.where(inside, self.b / np.maximum(g, 1e-300), 0.0)
            step = np.zeros_like(mW)
            F = np.flatnonzero(free)
            AF = AW[F]
            H = (AF * curvature) @ AF.T
            diag = np.diag(H).copy()
            flat = diag <= 1e-12 * max(float(diag.max(initial=0.0)), 1e-300)
            solve = F[~flat]
            if solve.size:
                Hs = H[np.ix_(~flat, ~flat)]
                Hs[np.diag_indices_from(Hs)] += damping * diag[~flat].max()
                step[solve] = np.linalg.lstsq(Hs, r[solve], rcond=None)[0]
            for i in F[flat]:  # no tolerance of the row between its bounds: to the next kink
                on = AW[i] > 0
                if r[i] > 0:
                    need = (self.g_up[on] - g[on]) / AW[i, on]
                    need = need[need > 0]
                    step[i] = (need.min() if need.size else 1.0) * (1 + 1e-6) + 1e-12
                else:
                    spare = (g[on] - self.g_lo[on]) / AW[i, on]
                    spare = spare[spare > 0]
                    step[i] = -min(mW[i], spare.min() if spare.size else mW[i])
            alpha = 1.0
            for _ in range(30):
                trial = np.maximum(mW + alpha * step, 0.0)
                q_t, g_t, t_t = self.q(AW, trial)
                if q_t >= q + 1e-4 * float(r @ (trial - mW)) - 1e-14 * abs(q):
                    break
                alpha *= 0.5
            else:  # no ascent along the Newton step: damp it towards the gradient
                damping *= 1e3
                if damping > 1e6:
                    return None
                continue
            # Levenberg-Marquardt: damp more after short steps, less after full ones
            damping = damping * 100.0 if alpha < 1e-2 else max(damping * 0.1, 1e-12)
            mW, q, g, t = trial, q_t, g_t, t_t
        return None


def _feasible(t: np.ndarray, lo: np.ndarray, A: np.ndarray, live: np.ndarray) -> np.ndarray:
    """T scaled towards the lower bounds just enough to meet every row exactly."""
    load_lo = (A @ lo)[live]
    load = (A @ t)[live]
    over = load > 1.0
    if not over.any():
        return t
    s = float(np.min((1.0 - load_lo[over]) / (load[over] - load_lo[over])))
    return lo + max(0.0, min(1.0, s)) * (t - lo)


def exact_front(formulation: ToleranceFormulation, n_levels: int = 200) -> ExactFront:
    """The exact front over n_levels accuracy levels (see :meth:`ExactSolver.front`)."""
    return ExactSolver(formulation).front(n_levels)


def solve_level(formulation: ToleranceFormulation, level: float) -> np.ndarray:
    """The cheapest tolerances (shape (N,), SI) whose worst-case accuracy is at most level."""
    return ExactSolver(formulation).solve(level).design
