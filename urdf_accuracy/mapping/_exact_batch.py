"""Every level of the exact front in one batched Newton method (see :mod:`._exact`).

The levels' duals are maximised side by side: arrays carry a leading axis of levels, one
working set W of rows serves them all (the union of the rows any level needs; a row of W that
a level does not need just holds no multiplier there), and each step is one batched linear
solve for all the levels still running. Per level the steps are those of
:meth:`._exact._Dual.maximise` (projected Newton with a Levenberg-Marquardt damping and a
backtracking line search), the cuts those of :func:`._exact._newton`, so a level converges to
the same optimum as when solved alone; the stopping test is the same (duality gap and largest
violation), tightened from 1e-10 to 1e-12 relative (:data:`_TOLERANCE`). A level the batch
cannot take (tolerances pinned at their lower bounds, a row without room, no constraint at
all) or does not finish is solved alone by :meth:`._exact.ExactSolver.solve`, warm-started
from its neighbour's multipliers.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._exact_level import _ADD, _INNER_ITERATIONS, MAX_ITERATIONS, DualMap, LevelSolution

if TYPE_CHECKING:
    from ._exact import ExactSolver


def solve_levels(solver: ExactSolver, levels: np.ndarray) -> tuple[list[LevelSolution], int]:
    """The cheapest design at every level (increasing), as :meth:`ExactSolver.solve` gives.

    Args:
        solver: The exact solver of a formulation.
        levels: Position accuracy levels (m), increasing, shape (L,).

    Returns:
        One :class:`LevelSolution` per level, in the order of ``levels``, and how many of
        them the batch solved (the others were solved alone).
    """
    levels = np.asarray(levels, dtype=float)
    C = solver.limits_at(levels)
    R = solver.rows
    batch = np.zeros(len(levels), dtype=bool)
    if solver.variable.any() and len(R):
        loose = np.all(solver.up @ R.T <= C, axis=1)  # every tolerance at its upper bound
        room = C - solver.lo @ R.T
        pinned_rows = room <= 1e-12 * np.maximum(np.abs(C), 1e-300)
        pinned = (pinned_rows.astype(float) @ (R > 0).astype(float) > 0).any(axis=1)
        live = np.all(C > 1e-12 * np.maximum(np.abs(C).max(axis=1, keepdims=True), 1e-300), 1)
        batch = ~loose & ~pinned & live
    out: list[LevelSolution | None] = [None] * len(levels)
    index = np.flatnonzero(batch)
    if index.size:
        results = _in_stages(solver, C[index])
        solved = [(i, r) for i, r in zip(index, results, strict=True) if r is not None]
        if solved:  # the designs, costs and slopes of the solved levels at once
            designs = solver.designs(np.array([r[0] for _, r in solved]))
            costs = solver.formulation.cost_model.cost(designs).tolist()
            slopes = (-np.array([r[1][: solver.n_position] for _, r in solved]).sum(1)).tolist()
            for j, (i, (_, mu)) in enumerate(solved):
                out[i] = LevelSolution(float(levels[i]), designs[j], costs[j], mu, slopes[j],
                                       "newton")  # fmt: skip
    batched = sum(s is not None for s in out)
    start = None
    for i in range(len(levels) - 1, -1, -1):  # the rest alone, from the loosest down
        if out[i] is None:
            out[i] = solver.solve(float(levels[i]), start)
        if out[i].method == "newton":
            start = out[i].multipliers
    return out, batched  # type: ignore[return-value]


#: The stopping test's tolerance (relative): tighter than a level's alone (1e-10), so that
#: the levels, started cold or from interpolated multipliers, end within 1e-9 of the converged
#: optimum (at 1e-10 a level started cold stopped up to 1e-8 away from it in a tolerance the
#: cost hardly depends on; the sweep, warm-started from the level beside, a few 1e-9).
_TOLERANCE = 1e-12
#: Every STRIDE-th level is solved first, from no multipliers; the others start from theirs.
STRIDE = 16


def _in_stages(solver: ExactSolver, C: np.ndarray) -> list[tuple | None]:
    """``(t, mu)`` per level of the limits C (shape (B, R)), or None where unfinished.

    First every :data:`STRIDE`-th level (and the last) from zero multipliers, then the others
    each warm-started from the multipliers interpolated between the two solved levels around
    it (a start only: every level is then solved to the full tolerance).
    """
    n_levels = len(C)
    # (masks rather than np.unique and the set functions: these import numpy.ma, 40 ms)
    first_stage = np.zeros(n_levels, dtype=bool)
    first_stage[::STRIDE] = first_stage[-1] = True
    coarse = np.flatnonzero(first_stage)
    if len(coarse) == n_levels:
        return _batched_newton(solver, C)
    results: list[tuple | None] = [None] * n_levels
    first = _batched_newton(solver, C[coarse])
    solved = [i for i, result in zip(coarse, first, strict=True) if result is not None]
    for i, result in zip(coarse, first, strict=True):
        results[i] = result
    rest = np.flatnonzero(~first_stage)
    if not solved:
        second = _batched_newton(solver, C[rest])
    else:
        mu = np.array([results[i][1] for i in solved])  # type: ignore[index]
        W = np.flatnonzero((mu > 0).any(axis=0))
        start = np.array([np.interp(rest, solved, mu[:, w]) for w in W]).T.reshape(len(rest), -1)
        second = _batched_newton(solver, C[rest], W, start)
    for i, result in zip(rest, second, strict=True):
        results[i] = result
    return results


def _batched_newton(
    solver: ExactSolver,
    C: np.ndarray,
    W: np.ndarray | None = None,
    start: np.ndarray | None = None,
) -> list[tuple | None]:
    """``(t, mu)`` per level of the limits C (shape (B, R)), or None where unfinished.

    Args:
        solver: The exact solver.
        C: The rows' room at each level, shape (B, R).
        W: Rows to start the working set with, shape (K,), increasing.
        start: Their multipliers (unscaled) at each level, shape (B, K).
    """
    R = solver.rows
    n_levels = len(C)
    dual = _BatchDual(solver.a, solver.b, solver.lo, solver.up)
    W = np.zeros(0, dtype=int) if W is None else W
    # multipliers of the rows of W scaled by their room
    M = np.zeros((n_levels, 0)) if start is None else start * C[:, W]
    damping = np.full(n_levels, solver.damping)
    iterations = np.zeros(n_levels, dtype=int)
    active = np.ones(n_levels, dtype=bool)
    results: list[tuple | None] = [None] * n_levels
    while active.any():
        T = dual.t((M / C[:, W]) @ R[W])
        r = T @ R.T / C - 1.0
        r[:, W] = -np.inf
        violated = r > _TOLERANCE
        done = active & ~violated.any(axis=1) & (iterations > 0)
        finished = np.flatnonzero(done)
        if finished.size:
            feasible = _feasible(T[finished], solver.lo, R, C[finished])
            mu = np.zeros((len(finished), R.shape[0]))
            mu[:, W] = M[finished] / C[finished][:, W]
            for j, i in enumerate(finished):
                results[i] = (feasible[j], mu[j])
        active &= ~done
        if not active.any():
            break
        worst = np.argsort(-np.where(violated[active], r[active], -np.inf), axis=1)[:, :_ADD]
        new = worst[np.take_along_axis(violated[active], worst, axis=1)]
        keep = (M[active] > 0).any(axis=0)
        member = np.zeros(R.shape[0], dtype=bool)
        member[W[keep]] = member[new] = True
        union = np.flatnonzero(member)
        M = _reindex(M, W, union)
        W = union
        used = dual.maximise(R[W], C[:, W], M, damping, active)
        iterations += np.where(active, used, 0)
        active &= (used > 0) & (iterations < MAX_ITERATIONS)
    solver.damping = float(np.sort(damping)[n_levels // 2])  # the median's
    return results


def _reindex(M: np.ndarray, old: np.ndarray, new: np.ndarray) -> np.ndarray:
    """The columns of M (rows ``old`` of the formulation) laid out as the rows ``new``."""
    out = np.zeros((len(M), len(new)))
    position = np.searchsorted(new, old)
    inside = (position < len(new)) & (new[np.minimum(position, len(new) - 1)] == old)
    out[:, position[inside]] = M[:, inside]
    return out


def _feasible(T: np.ndarray, lo: np.ndarray, R: np.ndarray, C: np.ndarray) -> np.ndarray:
    """Each design of T scaled towards the lower bounds just enough to meet every row exactly.

    Args:
        T: Designs of the searched tolerances, one per level, shape (K, n).
        lo: Their lower bounds, shape (n,).
        R: The rows, shape (R, n).
        C: The rows' room at each design's level, shape (K, R).
    """
    load_lo = (R @ lo) / C
    load = (T @ R.T) / C
    over = load > 1.0
    with np.errstate(divide="ignore", invalid="ignore"):
        share = np.where(over, (1.0 - load_lo) / (load - load_lo), np.inf)
    s = np.clip(share.min(axis=1, initial=np.inf), 0.0, 1.0)
    return np.where(over.any(axis=1)[:, None], lo + s[:, None] * (T - lo), T)


class _BatchDual(DualMap):
    """The duals of many levels over one working set: t(g), q(mu) and their maximisation."""

    def q(
        self, RW: np.ndarray, CW: np.ndarray, M: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per level: the dual's value (B,), g (B, n) and t (B, n)."""
        g = (M / CW) @ RW
        t = self.t(g)
        return (self.a * np.exp(-t / self.b)).sum(axis=1) + (g * t).sum(axis=1) - M.sum(1), g, t

    def maximise(
        self,
        RW: np.ndarray,
        CW: np.ndarray,
        M: np.ndarray,
        damping: np.ndarray,
        running: np.ndarray,
    ) -> np.ndarray:
        """Projected Newton on W for the running levels (M, damping updated in place).

        Each step works on the levels still running only (the others are set aside as they
        finish or fail).

        Returns:
            The iterations each level used (0: not running or not finished), shape (B,).
        """
        used = np.zeros(len(M), dtype=int)
        idx = np.flatnonzero(running)
        m, cw, d = M[idx], CW[idx], damping[idx]
        q, g, t = self.q(RW, cw, m)
        eye = np.eye(RW.shape[0], dtype=bool)
        for iteration in range(1, _INNER_ITERATIONS + 1):
            r = t @ RW.T / cw - 1.0
            kkt = np.where(m > 0, np.abs(r), np.maximum(r, 0.0)).max(axis=1, initial=0.0)
            fin = kkt <= _TOLERANCE
            M[idx[fin]], damping[idx[fin]], used[idx[fin]] = m[fin], d[fin], iteration
            keep = ~fin
            idx, m, cw, d, q, g, t, r, kkt = (x[keep] for x in (idx, m, cw, d, q, g, t, r, kkt))
            if not idx.size:
                break
            free = m > 0
            settled = np.abs(np.where(free, r, 0.0)).max(axis=1, initial=0.0) <= 0.1 * kkt
            candidate = np.where(~free & (r > _TOLERANCE), r, -np.inf)
            pick = np.flatnonzero(settled & np.isfinite(candidate).any(axis=1))
            if pick.size:
                free[pick, np.argmax(candidate[pick], axis=1)] = True
            tau = self.tau(g)
            inside = (self.lo < tau) & (tau < self.up)
            curvature = np.where(inside, self.b / np.maximum(g, 1e-300), 0.0)
            H = (RW[None] * curvature[:, None, :]) @ RW.T / (cw[:, :, None] * cw[:, None, :])
            diag = np.diagonal(H, axis1=1, axis2=2)
            top = np.where(free, diag, 0.0).max(axis=1, initial=0.0)
            flat = free & (diag <= 1e-12 * np.maximum(top, 1e-300)[:, None])
            solve = free & ~flat
            scale = np.where(solve, diag, 0.0).max(axis=1, initial=0.0)
            scale = np.where(scale > 0, scale, 1.0)
            Hs = np.where(solve[:, :, None] & solve[:, None, :], H, 0.0)
            Hs[:, eye] += np.where(solve, d[:, None] * scale[:, None], scale[:, None])
            step = _solve(Hs, np.where(solve, r, 0.0))
            if flat.any():
                level, row = np.nonzero(flat)
                step[level, row] = self._kinks(RW[row] / cw[level, row][:, None],
                                               r[level, row], g[level], m[level, row])  # fmt: skip
            alpha = np.ones(len(m))
            pending = np.ones(len(m), dtype=bool)
            new_m, new_q, new_g, new_t = m.copy(), q.copy(), g.copy(), t.copy()
            for _ in range(30):
                p = np.flatnonzero(pending)
                trial = np.maximum(m[p] + alpha[p, None] * step[p], 0.0)
                q_t, g_t, t_t = self.q(RW, cw[p], trial)
                gain = 1e-4 * (r[p] * (trial - m[p])).sum(axis=1)
                ok = q_t >= q[p] + gain - 1e-14 * np.abs(q[p])
                a = p[ok]
                new_m[a], new_q[a], new_g[a], new_t[a] = trial[ok], q_t[ok], g_t[ok], t_t[ok]
                pending[a] = False
                if ok.all():
                    break
                alpha[pending] *= 0.5
            # Levenberg-Marquardt: damp more after short steps, less after full ones
            # (no ascent along the Newton step: damp it towards the gradient)
            lm = np.where(alpha < 1e-2, d * 100.0, np.maximum(d * 0.1, 1e-12))
            d = np.where(pending, d * 1e3, lm)
            m, q, g, t = new_m, new_q, new_g, new_t  # unchanged where no step was taken
            alive = d <= 1e6  # else no ascent even damped towards the gradient: unfinished
            idx, m, cw, d, q, g, t = (x[alive] for x in (idx, m, cw, d, q, g, t))
            if not idx.size:
                break
        return used

    def _kinks(self, A: np.ndarray, r: np.ndarray, g: np.ndarray, m: np.ndarray) -> np.ndarray:
        """Rows with no tolerance between its bounds (one a line): their steps to the next kink.

        Args:
            A: The rows divided by their room, shape (P, n).
            r: Their residuals, shape (P,).
            g: Their levels' ``A^T mu``, shape (P, n).
            m: Their multipliers, shape (P,).
        """
        on = A > 0
        safe = np.where(on, A, 1.0)
        with np.errstate(invalid="ignore"):
            need = np.where(on, (self.g_up - g) / safe, -1.0)
            spare = np.where(on, (g - self.g_lo) / safe, -1.0)
        need = np.where(need > 0, need, np.inf).min(axis=1)
        spare = np.where(spare > 0, spare, np.inf).min(axis=1)
        up = np.where(np.isfinite(need), need, 1.0) * (1 + 1e-6) + 1e-12
        down = -np.minimum(m, np.where(np.isfinite(spare), spare, m))
        return np.where(r > 0, up, down)


def _solve(H: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Steps of the batched systems H x = rhs (least squares where one is singular)."""
    try:
        return np.linalg.solve(H, rhs[:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:
        return np.array([np.linalg.lstsq(h, v, rcond=None)[0] for h, v in zip(H, rhs, strict=True)])
