"""The repair for few rows as it was before issue 18 item 5's repair work, frozen.

Copied verbatim from urdf_accuracy/mapping/_tolerance.py (``repair``, ``_raise``),
_loosen.py (``loosen_checked``, ``_stacked``) and _raise.py (``raise_in_order``, ``_few``) at
commit c0a634d; the kernel for many rows and for a tolerance listed twice (``_many``,
``_repeated``) are the package's (unchanged by that work). :func:`previous_repair` swaps
them into :class:`ToleranceFormulation` for a ``with`` block; ``benchmarks/_bench_repair.py``
times them beside the shipped repair and tests/test_mapping_repair.py compares their fronts
bit for bit. Nothing in the package calls it.
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence

import numpy as np

from urdf_accuracy.mapping._loosen import BINDING
from urdf_accuracy.mapping._raise import _many, _repeated
from urdf_accuracy.mapping._tolerance import ALL_ACTIVE, TARGET_SHARE, ToleranceFormulation

#: Up to this many rows, the designs are laid along the last axis.
FEW_ROWS = 16


@contextlib.contextmanager
def previous_repair(kernel=None):
    """The previous repair in :class:`ToleranceFormulation` for the block (then restored).

    Args:
        kernel: The loosening's kernel it calls (``raise_tolerances``'s signature); by
            default the frozen one of this module.
    """
    global KERNEL
    saved = ToleranceFormulation.repair, ToleranceFormulation._raise, KERNEL
    ToleranceFormulation.repair, ToleranceFormulation._raise = repair, _raise
    KERNEL = kernel or raise_in_order
    try:
        yield
    finally:
        ToleranceFormulation.repair, ToleranceFormulation._raise, KERNEL = saved


def raise_in_order(
    T: np.ndarray, rows: np.ndarray, limits: np.ndarray, orders: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """See :func:`._loosen.raise_tolerances` (the same arguments and result)."""
    T = np.array(T, dtype=float)
    orders = np.asarray(orders)
    limits = np.asarray(limits)
    if orders.shape[1] > 1 and np.any(np.diff(np.sort(orders, axis=1), axis=1) == 0):
        return _repeated(T, rows, limits, orders, upper)
    pop, n = T.shape
    at = np.ascontiguousarray((np.arange(pop)[:, None] * n + orders).T)  # (K, pop) into T
    steps = np.ascontiguousarray(orders.T)
    values = T.reshape(-1)[at]  # (K, pop): each step's tolerance of each design
    kernel = _few if len(rows) <= FEW_ROWS else _many
    with np.errstate(divide="ignore", invalid="ignore"):
        kernel(T, rows, limits, steps, values, upper[steps])
    T.reshape(-1)[at] = values  # each design's tolerances are distinct: one write each
    return T


KERNEL = raise_in_order


def _few(
    T: np.ndarray,
    rows: np.ndarray,
    limits: np.ndarray,
    steps: np.ndarray,
    values: np.ndarray,
    caps: np.ndarray,
) -> None:
    """The steps with the designs along the last axis (``values`` updated in place)."""
    load = np.ascontiguousarray((T @ rows.T).T)  # the same products as (pop, R)'s
    limits = np.ascontiguousarray(limits.T)
    columns = np.ascontiguousarray(rows)
    room = np.empty(load.shape)
    for j in range(len(steps)):
        column = columns.take(steps[j], axis=1)  # (R, pop), a new array
        np.subtract(limits, load, out=room)
        np.maximum(room, 0.0, out=room)
        np.divide(room, column, out=room)
        step = np.fmin.reduce(room, axis=0, initial=np.inf)
        old = values[j]
        new = np.minimum(old + step, caps[j])
        column *= new - old
        load += column
        values[j] = new


def loosen_checked(T, blocks, orders, upper, active=None):
    """``_loosen.loosen_checked`` at commit c0a634d (on :data:`KERNEL`)."""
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
        raised = KERNEL(T[todo], matrix, limits, orders[todo], upper)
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
    blocks: Sequence[tuple[object, np.ndarray]], index: Sequence[np.ndarray], todo: np.ndarray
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


def _raise(self, T, orders, to_target=None):
    """``ToleranceFormulation._raise`` at commit c0a634d."""
    scanners = [self.position_rows.scanner]
    if self.orientation_target is not None:
        scanners.append(self.orientation_rows.scanner)
    active = self._active
    if all(len(rows) <= ALL_ACTIVE for rows in scanners):  # few: all of them
        active = [np.arange(len(rows)) for rows in scanners]
    elif active is None:  # the rows that bound these designs now
        active = [rows.scan(T, rows.worst(T) * (1.0 - BINDING))[2] for rows in scanners]
    # the worst case over the active rows (a row beyond them larger: the check redoes it)
    limits = [(T @ rows.matrix[index].T).max(axis=1, initial=0.0)
              for rows, index in zip(scanners, active, strict=True)]  # fmt: skip
    if to_target is not None:
        limits[0] = np.where(to_target, np.maximum(limits[0], self.target), limits[0])
    if self.orientation_target is not None:
        limits[1] = np.maximum(limits[1], self.orientation_target)
    blocks = list(zip(scanners, limits, strict=True))
    out, worst, self._active = loosen_checked(T, blocks, orders, self.upper, active)
    self._memo = (out.copy(), worst[0], worst[1] if len(worst) > 1 else None)
    return out


def repair(self, T, rng):
    """``ToleranceFormulation.repair`` at commit c0a634d."""
    T = np.array(np.atleast_2d(T), dtype=float)
    T[:, self.fixed] = self.upper[self.fixed]
    searched = np.flatnonzero(~self.fixed)
    to_target = rng.random(len(T)) < TARGET_SHARE
    a, b = self.cost_model.a[searched], self.cost_model.b[searched]
    use = self._column_max[searched]
    with np.errstate(divide="ignore"):
        key = np.log(use) - np.log(a / b) + T[:, searched] / b
    key -= rng.random(key.shape)
    orders = searched[np.argsort(key, axis=1)]
    return self._raise(T, orders, to_target)
