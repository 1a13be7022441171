"""The loosening repair: every tolerance raised as far as the rows allow, for a population.

A design is loosened by raising its tolerances one at a time, in an order of its own, each as
far as every constraint row allows (``rows . t <= limit``) and its upper bound. The result is
never dearer and keeps the design's accuracy; Pareto-optimal designs are fixed points.

On machines with rotary axes thousands of rows can be the maximum, but only a few are near
each design's maximum. :func:`loosen_checked` raises the tolerances against an *active set*
of rows (those within :data:`BINDING` of a design's limit in the last call, and those that
bound the designs now), then checks the result against every row
(:meth:`._scan.RowScan.scan`, exact without a (pop, rows) product); a design that
exceeds a row is raised again from the start with that row added. Each step is then the
step of the full loosening (a step larger than the full one would leave its row exceeded at
the end, as later steps only add load), so the result is the same as with all rows, at the
cost of |active| instead of |rows| per step, and the memory of (pop, |active|).
:func:`loosen_active` is the same on a plain matrix of rows (with (pop, rows) limits). With
few rows, :class:`EveryRow` raises against all of them, unchecked, stacked once.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ._raise import raise_in_order, raise_moving, step_table
from ._scan import RowScan


def raise_tolerances(
    T: np.ndarray, rows: np.ndarray, limits: np.ndarray, orders: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """Raise each design's tolerances in its order as far as its rows and bounds allow.

    Args:
        T: Designs, shape (pop, N), SI.
        rows: Constraint rows, shape (R, N), entries >= 0.
        limits: Each design's limit of each row, shape (pop, R).
        orders: The order of the tolerances raised, per design, shape (pop, K) (indices into
            N; tolerances not listed stay).
        upper: Upper bounds, shape (N,).

    Returns:
        The raised designs, shape (pop, N) (a new array).
    """
    return raise_in_order(T, rows, limits, orders, upper)  # the kernel: see ._raise


def loosen_active(
    T: np.ndarray,
    rows: np.ndarray,
    limits: np.ndarray,
    orders: np.ndarray,
    upper: np.ndarray,
    active: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`raise_tolerances` against an active set of rows, checked against all rows.

    The designs are raised against the active rows (all rows where none are given); a
    design that ends over any other row is raised again from the start with the rows it
    exceeded added, until none is exceeded.

    Args:
        T: Designs, shape (pop, N), SI.
        rows: Constraint rows, shape (R, N), entries >= 0.
        limits: Each design's limit of each row, shape (pop, R).
        orders: The order of the tolerances raised, per design, shape (pop, K).
        upper: Upper bounds, shape (N,).
        active: Indices of the rows to start with, e.g. those that bound the designs of an
            earlier call.

    Returns:
        ``(designs, loads, binding)``: the designs (equal to :func:`raise_tolerances` on all
        rows), their row values ``designs @ rows.T`` (pop, R), and the rows within
        :data:`BINDING` of a design's limit (the active set for designs like these).
    """
    T = np.asarray(T, dtype=float)
    n_rows = len(rows)
    if n_rows == 0 or len(T) == 0:
        return raise_tolerances(T, rows, limits, orders, upper), T @ rows.T, np.zeros(0, int)
    near = np.zeros(n_rows, bool)
    near[np.arange(n_rows) if active is None else active] = True
    out, loads = np.empty_like(T), np.empty((len(T), n_rows))
    todo = np.arange(len(T))
    while True:
        index = np.flatnonzero(near)
        raised = raise_tolerances(T[todo], rows[index], limits[np.ix_(todo, index)],
                                  orders[todo], upper)  # fmt: skip
        after = raised @ rows.T
        out[todo], loads[todo] = raised, after
        missed = (after > limits[todo] * (1.0 + 1e-12)) & ~near  # rows it should have met
        bad = missed.any(axis=1)
        if not bad.any():
            binding = np.flatnonzero((loads >= (1.0 - BINDING) * limits).any(axis=0))
            return out, loads, binding
        near |= missed.any(axis=0)
        todo = todo[bad]


#: Rows within this fraction of a design's limit make the active set of the next call.
BINDING = 0.03


def loosen_checked(
    T: np.ndarray,
    blocks: Sequence[tuple[RowScan, np.ndarray]],
    orders: np.ndarray,
    upper: np.ndarray,
    active: Sequence[np.ndarray] | None = None,
) -> tuple[np.ndarray, list[np.ndarray], list[np.ndarray]]:
    """:func:`raise_tolerances` against active rows, checked against every row of each block.

    A design's limit of a block is the larger of the limit given and its own worst case
    over the block's rows: the limit given may be an estimate from the active rows only
    (below the worst case), which is exact for every design that the check finds within
    it (its rows were within it before they were raised), and the designs the check finds
    beyond it are redone with their own worst case computed over every row.

    Args:
        T: Designs, shape (pop, N), SI.
        blocks: ``(rows, limit)`` per block of rows (position, orientation): the rows as
            :class:`RowScan` and each design's limit of them, shape (pop,), at least the
            design's worst case over the active rows.
        orders: The order of the tolerances raised, per design, shape (pop, K).
        upper: Upper bounds, shape (N,).
        active: Indices of the rows of each block to start with (the binding rows of an
            earlier call).

    Returns:
        ``(designs, worst, binding)``: the designs (equal to :func:`raise_tolerances` on
        every row), each block's exact maximum of every design (pop,), and each block's rows
        within :data:`BINDING` of a design's limit (the active set for designs like these).
    """
    T = np.asarray(T, dtype=float)
    pop = len(T)
    near = [np.zeros(len(rows), bool) for rows, _ in blocks]
    for b, index in enumerate(active or ()):
        near[b][index] = True
    out = np.empty_like(T)
    worst = [np.zeros(pop) for _ in blocks]
    blocks = [(rows, np.array(limit, dtype=float)) for rows, limit in blocks]
    todo = np.arange(pop)
    while len(todo):
        index = [np.flatnonzero(n) for n in near]
        matrix, limits = _stacked(blocks, index, todo)
        raised = raise_tolerances(T[todo], matrix, limits, orders[todo], upper)
        out[todo] = raised
        bad = np.zeros(len(todo), bool)
        if all(n.all() for n in near):  # every row raised against: no row to check
            for b, (rows, _) in enumerate(blocks):
                worst[b][todo] = (raised @ rows.matrix.T).max(axis=1, initial=0.0)
            break
        for b, (rows, limit) in enumerate(blocks):
            value, design, row = rows.scan(raised, limit[todo] * (1.0 + 1e-12))
            worst[b][todo] = value
            missed = ~near[b][row]  # rows it should have met
            bad[design[missed]] = True
            near[b][row[missed]] = True
        todo = todo[bad]
        for rows, limit in blocks:  # the limits of the designs redone: their own worst cases
            limit[todo] = np.maximum(limit[todo], rows.worst(T[todo]))
    index = [np.flatnonzero(n) for n in near]
    matrix, limits = _stacked(blocks, index, np.arange(pop))
    close = (out @ matrix.T >= (1.0 - BINDING) * limits).any(axis=0)
    binding, start = [], 0
    for i in index:
        binding.append(i[close[start : start + len(i)]])
        start += len(i)
    return out, worst, binding


def _stacked(
    blocks: Sequence[tuple[RowScan, np.ndarray]], index: Sequence[np.ndarray], todo: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The active rows of every block stacked (A, N), and the designs' limits (todo, A)."""
    n_cols = blocks[0][0].matrix.shape[1] if blocks else 0
    matrix = np.vstack([rows.matrix[i] for (rows, _), i in zip(blocks, index, strict=True)]
                       + [np.zeros((0, n_cols))])  # fmt: skip
    limits = np.hstack(
        [np.repeat(limit[todo][:, None], len(i), axis=1)
         for (_, limit), i in zip(blocks, index, strict=True)]
        + [np.zeros((len(todo), 0))]
    )  # fmt: skip
    return matrix, limits


class EveryRow:
    """Every row of each block, stacked once: designs raised against all of them, unchecked.

    The same designs as :func:`loosen_checked` with every row active, and the same worst
    cases (the same products), without its bookkeeping: for the few rows of a machine
    without rotary axes, where that bookkeeping cost more than the loosening.

    Args:
        matrices: Each block's rows, shape (R_b, N), entries >= 0.
        upper: Upper bounds, shape (N,).
    """

    def __init__(self, matrices: Sequence[np.ndarray], upper: np.ndarray):
        self.matrices = list(matrices)
        self.blocks = [np.array(m, order="C") for m in self.matrices]  # C-contiguous copies
        self.matrix = np.vstack([*self.blocks, np.zeros((0, len(upper)))])
        self.upper = upper
        self.table = step_table(self.matrix, upper)

    def values(self, T: np.ndarray) -> list[np.ndarray]:
        """Each block's rows' values of designs T (pop, N): (pop, R_b) per block."""
        return [T @ block.T for block in self.blocks]

    def loosen(
        self, T: np.ndarray, values: Sequence[np.ndarray], limits: Sequence[np.ndarray],
        orders: np.ndarray,
    ) -> tuple[np.ndarray, list[np.ndarray]]:  # fmt: skip
        """Designs raised in their orders against every row, up to each block's limit.

        Args:
            T: Designs, shape (pop, N), SI.
            values: :meth:`values` of T.
            limits: Each block's limit of each design, shape (pop,) per block.
            orders: The order of the tolerances raised, shape (pop, K), distinct per design.

        Returns:
            ``(designs, worst)``: the designs and each block's maximum of each (pop,).
        """
        pop = len(T)
        if len(self.blocks) == 1:  # the loads are its values; one limit for every row
            load, bounds = values[0].T.copy(), limits[0][None, :]
        else:
            load, bounds = (T @ self.matrix.T).T.copy(), np.empty((len(self.matrix), pop))
            start = 0
            for block, limit in zip(self.blocks, limits, strict=True):
                bounds[start : start + len(block)] = limit
                start += len(block)
        out = None if self.table is None else raise_moving(T, *self.table, load, bounds, orders)
        if out is None:
            bounds = np.broadcast_to(bounds, (len(self.matrix), pop))
            out = raise_in_order(T, self.matrix, bounds.T, orders, self.upper)
        worst = [(out @ m.T).max(axis=1, initial=0.0) for m in self.matrices]
        return out, worst
