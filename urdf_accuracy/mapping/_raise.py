"""The loosening's kernel: each design's tolerances raised in its order against its rows.

Step j raises tolerance ``k = orders[i, j]`` of design i by the least room over the rows that
it loads (entry ``rows[r, k] > 0``), ``(limit - load) / entry``, at least 0, and at most up to
``upper[k]``; the rows' loads follow. Every variant here gives the same numbers as that loop
written with the rows along the last axis (tests/test_mapping_loop.py checks them bitwise
against a loop over designs and rows):

- the slack is clipped at 0 and divided by every entry: a row at or over its limit stops a
  tolerance it loads (0 / entry = 0), and the rows the tolerance does not load give inf or
  0 / 0 = nan, which ``fmin`` passes over: no mask;
- up to :data:`MOVE_ROWS` rows (a repair of a three-axis machine: 3), the steps that can
  move only (:func:`raise_moving`), each design at its next one, all designs at once;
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
#: Up to this many rows (one byte of flags per tolerance), :func:`raise_moving`.
MOVE_ROWS = 8


def raise_in_order(
    T: np.ndarray, rows: np.ndarray, limits: np.ndarray, orders: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """See :func:`._loosen.raise_tolerances` (the same arguments and result)."""
    T = np.array(T, dtype=float, order="C")
    orders = np.asarray(orders)
    limits = np.asarray(limits)
    if orders.shape[1] > 1:
        ordered = np.sort(orders, axis=1)
        if np.any(ordered[:, 1:] == ordered[:, :-1]):
            return _repeated(T, rows, limits, orders, upper)
    table = step_table(rows, upper) if len(rows) <= MOVE_ROWS else None
    if table is not None:
        load = np.ascontiguousarray((T @ rows.T).T)  # the same products as _few's
        raised = raise_moving(T, *table, load, limits.T, orders)
        if raised is not None:
            return raised
    with np.errstate(divide="ignore", invalid="ignore"):
        pop, n = T.shape
        at = np.ascontiguousarray((np.arange(pop)[:, None] * n + orders).T)  # (K, pop) into T
        steps = np.ascontiguousarray(orders.T)
        values = T.reshape(-1)[at]  # (K, pop): each step's tolerance of each design
        kernel = _few if len(rows) <= FEW_ROWS else _many
        kernel(T, rows, limits, steps, values, upper[steps])
    T.reshape(-1)[at] = values  # each design's tolerances are distinct: one write each
    return T


def step_table(rows: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """What :func:`raise_moving` reads of each tolerance, or None where it does not apply.

    Args:
        rows: The rows, shape (R, N).
        upper: Upper bounds, shape (N,).

    Returns:
        ``(table, flags)``: each tolerance's entries in the rows, again with nan for 0 (a
        row it does not load: x / nan = nan, which ``fmin`` passes over, whatever the sign of
        x), and its upper bound, shape (2 R + 1, N + 1); the rows it loads, a byte each in a
        uint64, shape (N + 1, 1). The last column is a step that changes nothing (no entry,
        a bound of 0). None: no row, more than :data:`MOVE_ROWS`, an entry negative or not
        finite, or a bound not finite.
    """
    n_rows, n = rows.shape
    if not 0 < n_rows <= MOVE_ROWS or not (
        np.isfinite(rows).all() and (rows >= 0).all() and np.isfinite(upper).all()
    ):
        return None
    table = np.zeros((2 * n_rows + 1, n + 1))
    table[:n_rows, :n], table[2 * n_rows, :n] = rows, upper
    loads = table[:n_rows] > 0
    table[n_rows : 2 * n_rows] = np.where(loads, table[:n_rows], np.nan)
    flags = np.zeros((n + 1, 8), bool)
    flags[:, :n_rows] = loads.T
    return table, flags.view(np.uint64)


def raise_moving(
    T: np.ndarray,
    table: np.ndarray,
    flags: np.ndarray,
    load: np.ndarray,
    limits: np.ndarray,
    orders: np.ndarray,
) -> np.ndarray | None:
    """The steps that can move only: each design at its next one, all designs at once.

    A step cannot move when its tolerance is at its bound or a row it loads is at or over
    its limit: its step is 0 and nothing changes. Where every tolerance starts at or below
    its bound, each step raises one, so the loads only grow: a row at its limit stays
    there, and a step that cannot move now cannot move at its turn. Each pass moves every
    design at its next step that can (the rows at their limit a byte each of a uint64 per
    design), with the loads of the loop at that step (the steps skipped changed nothing):
    the same numbers as the loop over every step, in as many passes as the most moves of
    one design (about 4 for the 16 steps of a repair of vmc_3axis). A step that moves has
    every row it loads below its limit: its room needs no clipping at 0.

    Args:
        T: The designs, shape (pop, N).
        table: :func:`step_table`'s table of the rows and upper bounds.
        flags: :func:`step_table`'s flags.
        load: The rows' values of the designs, shape (R, pop): updated in place.
        limits: Each row's limit of each design, shape (R, pop), or (1, pop): one for all.
        orders: The order of the tolerances raised, shape (pop, K), distinct in each row.

    Returns:
        The raised designs (a new array, C-contiguous), or None where it does not apply
        (nothing changed): a tolerance raised above its bound, a load or limit not finite.
    """
    pop, n = T.shape
    n_rows, n_steps = len(load), orders.shape[1]
    index = np.empty((pop, n_steps + 1), dtype=np.intp)  # the tolerance of each step after
    index[:, 0], index[:, 1:] = n, orders  # one that changes nothing: argmax's pick for none
    at = orders + np.arange(0, pop * n, n)[:, None]  # (pop, K) into T
    values = np.empty(index.shape)  # of each step's tolerance
    values[:, 0], values[:, 1:] = 0.0, T.reshape(-1).take(at)
    rise = table[2 * n_rows].take(index) - values  # to the bound
    slack = limits - load
    if not (rise.min() >= 0.0 and np.isfinite(rise.sum() + slack.sum())):
        return None
    below = (rise > 0).astype(np.uint64)  # 1: the tolerance can rise (not the first step)
    loads = flags.take(index.reshape(-1)).reshape(index.shape)  # the rows each step loads
    at_limit = np.zeros((pop, 8), bool)  # the rows at or over their limit, a byte each
    np.less_equal(slack, 0.0, out=at_limit[:, :n_rows].T)
    tight = at_limit.view(np.uint64)  # (pop, 1)
    first = np.arange(0, pop * (n_steps + 1), n_steps + 1)  # each design's first step
    flat_index, flat_values, flat_below = index.reshape(-1), values.reshape(-1), below.reshape(-1)
    blocked, live = np.empty(loads.shape, np.uint64), np.empty(loads.shape, bool)
    room = np.empty(load.shape)
    while True:
        np.bitwise_and(loads, tight, out=blocked)
        np.greater(below, blocked, out=live)  # below its bound, no row it loads at its limit
        if not np.count_nonzero(live):
            break
        at_step = live.argmax(axis=1)
        at_step += first
        entries = table.take(flat_index.take(at_step), axis=1)  # (2 R + 1, pop)
        column = entries[:n_rows]
        np.subtract(limits, load, out=room)
        np.divide(room, entries[n_rows : 2 * n_rows], out=room)
        old = flat_values.take(at_step)
        new = np.minimum(old + np.fmin.reduce(room, axis=0, initial=np.inf), entries[-1])
        column *= new - old
        load += column
        flat_values.put(at_step, new)
        flat_below.put(at_step, 0)
        np.less_equal(limits, load, out=at_limit[:, :n_rows].T)  # limit - load <= 0
    out = np.array(T, dtype=float, order="C")
    out.reshape(-1)[at] = values[:, 1:]
    return out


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
    columns = rows.take(steps, axis=1)  # (R, K, pop): every step's entries
    room, step, new = np.empty(load.shape), np.empty(len(T)), np.empty(values.shape)
    for j in range(len(steps)):
        column, old = columns[:, j], values[j]
        np.subtract(limits, load, out=room)
        np.maximum(room, 0.0, out=room)
        np.divide(room, column, out=room)
        np.fmin.reduce(room, axis=0, initial=np.inf, out=step)
        np.add(old, step, out=step)
        np.minimum(step, caps[j], out=new[j])
        np.subtract(new[j], old, out=step)
        np.multiply(column, step, out=room)
        load += room
    values[...] = new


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
