"""The loosening's kernel: each design's tolerances raised in its order against its rows.

Step j raises tolerance ``k = orders[i, j]`` of design i by the least room over the rows that
it loads (entry ``rows[r, k] > 0``), ``(limit - load) / entry``, at least 0, and at most up to
``upper[k]``; the rows' loads follow. Every variant here gives the same numbers as that loop
written with the rows along the last axis (tests/test_mapping_loop.py checks them bitwise
against a loop over designs and rows):

- the slack is clipped at 0 and divided by every entry: a row at or over its limit stops a
  tolerance it loads (0 / entry = 0), and the rows the tolerance does not load give inf or
  0 / 0 = nan, which ``fmin`` passes over: no mask;
- few rows (:data:`FEW_ROWS`): the designs along the last axis, (R, pop), so that the least
  room is a few elementwise minima rather than a reduction over a handful per design;
- many rows: most steps cannot move (in a repair, about 9 of 10: a row that loads the
  tolerance is already at its limit), so the kernel keeps, per design and tolerance, the
  count of rows at or over their limit that load it (built from the few rows at their limit,
  updated by the rows that reach or leave it: exact), and takes each design straight to its
  next step that can move (neither so blocked nor at its bound): the steps in between
  change nothing in the loop as written (their step is 0, the loads stay, so does what
  blocks the design). One pass moves every design by one such step, so a call costs as many
  passes as the most moves of one design, not K; while most designs move, a pass works on
  the whole arrays (the others held at a step of 0) rather than gathering the movers.
"""

from __future__ import annotations

import numpy as np

#: Up to this many rows, the designs are laid along the last axis.
FEW_ROWS = 16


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


def _few(
    T: np.ndarray,
    rows: np.ndarray,
    limits: np.ndarray,
    steps: np.ndarray,
    values: np.ndarray,
    caps: np.ndarray,
) -> None:
    """The steps with the designs along the last axis (``values`` updated in place).

    Args:
        T: The designs before the steps, shape (pop, N) (the loads' start; not changed).
        rows: The rows, shape (R, N), entries >= 0.
        limits: Each design's limit of each row, shape (pop, R).
        steps: The tolerance of each step of each design, shape (K, pop).
        values: Those tolerances' values, shape (K, pop): raised in place.
        caps: Their upper bounds, shape (K, pop).
    """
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


def _many(
    T: np.ndarray,
    rows: np.ndarray,
    limits: np.ndarray,
    steps: np.ndarray,
    values: np.ndarray,
    caps: np.ndarray,
) -> None:
    """The moves of the designs only, each at its next step that can move (in place).

    The arguments are :func:`_few`'s.
    """
    pop, n = T.shape
    load = T @ rows.T
    columns = np.ascontiguousarray(rows.T)  # (N, R): a tolerance's entries, contiguous
    loads = (rows > 0).astype(float)  # (R, N): which tolerances a row loads
    tight = (limits - load) <= 0  # (pop, R): the rows at or over their limit
    blocked = np.zeros((pop, n))  # (pop, N): how many of them load each tolerance
    design, row = np.nonzero(tight)
    np.add.at(blocked, design, loads[row])
    orders, V, C = steps.T, values.T, caps.T  # (pop, K) each; V is a view of values
    at = np.arange(pop)[:, None] * n + orders  # (pop, K) into blocked
    above, below = V > C, V < C
    position = np.zeros(pop, dtype=np.intp)  # each design's next step
    later = np.arange(steps.shape[0])[None, :]
    everyone = live = np.arange(pop)
    while len(live):
        # A step moves when its tolerance is below its bound and no row at its limit loads
        # it, or above its bound (down to it); a design's steps between two that move
        # change nothing (its loads, hence what blocks it, stay), so each design goes to
        # its next step that moves, all designs at once.
        free = blocked.reshape(-1)[at[live]] == 0
        can = (above[live] | (free & below[live])) & (later >= position[live, None])
        some = can.any(axis=1)
        live = live[some]
        if not len(live):
            break
        j = can[some].argmax(axis=1)
        whole = 4 * len(live) >= 3 * pop  # most designs move: whole arrays, no gathers
        if whole:  # the others are held (a step of 0: the same loads)
            held = np.ones(pop, bool)
            held[live] = False
            at_step = np.zeros(pop, dtype=np.intp)
            at_step[live] = j
            k, was, cap = (a[everyone, at_step] for a in (orders, V, C))
            column, limit, now = columns[k], limits, load
        else:
            k, was, cap = orders[live, j], V[live, j], C[live, j]
            column, limit, now = columns[k], limits[live], load[live]
        room = np.maximum(limit - now, 0.0)
        room /= column
        step = np.fmin.reduce(room, axis=1, initial=np.inf)
        new = np.minimum(was + step, cap)
        if whole:
            new[held] = was[held]
        now += (new - was)[:, None] * column  # + 0 where it did not move: the same loads
        if not whole:
            load[live] = now
        at_limit = (limit - now) <= 0
        changed, row = np.nonzero(at_limit != (tight if whole else tight[live]))
        if len(changed):  # rows reaching (leaving) their limit
            index = changed if whole else live[changed]
            sign = np.where(at_limit[changed, row], 1.0, -1.0)
            np.add.at(blocked, index, sign[:, None] * loads[row])
            tight[index, row] = at_limit[changed, row]
        V[live, j] = new[live] if whole else new
        position[live] = j + 1


def _repeated(
    T: np.ndarray, rows: np.ndarray, limits: np.ndarray, orders: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """The steps where a design lists a tolerance twice (each read back from T)."""
    columns = np.ascontiguousarray(rows.T)
    load = T @ rows.T
    everyone = np.arange(len(T))
    room = np.empty(load.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        for j in range(orders.shape[1]):
            k = orders[:, j]
            column = columns[k]
            np.subtract(limits, load, out=room)
            np.maximum(room, 0.0, out=room)
            np.divide(room, column, out=room)
            step = np.fmin.reduce(room, axis=1, initial=np.inf)
            old = T[everyone, k]
            new = np.minimum(old + step, upper[k])
            column *= (new - old)[:, None]
            load += column
            T[everyone, k] = new
    return T
