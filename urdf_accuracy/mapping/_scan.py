"""Exact maxima over many rows, fast: a single-precision product, then the near rows exactly.

A worst case ``max_r rows[r] . t`` (t >= 0, rows >= 0) over tens of thousands of rows (a
five-axis machine at 10,000 poses) is a (pop, R) product per evaluation. :class:`RowScan`
takes it in single precision (half the memory traffic of double, and no (pop, R) double
array), which is within :data:`SINGLE_ERROR` of the exact value (relative: the rounding of
the inputs and of a sum of N non-negative products, N times the single-precision unit,
far below it for N up to thousands); the rows whose single value is within that margin of
a design's maximum (or of its threshold) are evaluated again in double precision, and the
maximum of those is the exact maximum (every other row is provably below it). So the
answer is the double-precision maximum over every row, as ``(T @ rows.T).max(axis=1)``
gives it up to its own rounding.

The single-precision product runs over fewer columns than the rows have: columns that are
multiples of one another (``rows[:, k] = c_k rows[:, j]`` at every row, as the location
errors of the units along one axis are, within :data:`SAME_COLUMN` of the column's largest
entry) are one column of the product, whose tolerance is ``sum_k c_k t_k``. A row's value
changes by at most ``SAME_COLUMN sum_k max_r rows[r, k] t_k``, which is at most N
:data:`SAME_COLUMN` times the design's maximum (each term is at most the value of the row
where its column is largest): far inside :data:`SINGLE_ERROR`, so the near rows, evaluated
again with every column in double, are still every row that can be the maximum. On
head_table_5axis at 10,000 poses the 44 columns are 24.

:meth:`RowScan.scan` also returns every row above a threshold (each design its own): the
check of the active-set repair (:mod:`._loosen`).
"""

from __future__ import annotations

import numpy as np

#: Relative margin of the single-precision values (their error is below N * 6e-8 + 1e-7).
SINGLE_ERROR = 1e-4
#: Difference of two columns' entries (one a multiple of the other), relative to the
#: column's largest entry, below which the product takes them as one column.
SAME_COLUMN = 1e-9
#: Single-precision maxima below which a design is evaluated in double directly (the
#: product's values would be near the smallest normal single-precision number; a NaN
#: maximum too).
TINY = 1e-30
#: Rows up to which every value is taken in double directly.
DIRECT_ROWS = 2048
#: Designs x rows of one single-precision product at most (memory: 4 bytes each).
CHUNK = 8_000_000
#: Rows above its threshold returned per design at most (the largest): the repair adds them
#: and checks again, so it needs some of them each time, not all.
FOUND = 16


class RowScan:
    """Rows, with their single-precision copy over merged columns for :meth:`scan`.

    Args:
        matrix: The rows, shape (R, N), entries >= 0.
    """

    def __init__(self, matrix: np.ndarray):
        self.matrix = np.asarray(matrix, dtype=float)
        #: Each column's share of the product's columns, shape (N, C): ``T @ merge`` is the
        #: designs in the product's columns.
        self.merge = merged_columns(self.matrix)
        lead = np.argmax(self.merge != 0, axis=0)  # a column of each merged group
        #: The rows in single precision over the merged columns, transposed, shape (C, R).
        self.single = np.ascontiguousarray(self.matrix[:, lead].T, dtype=np.float32)

    def __len__(self) -> int:
        return len(self.matrix)

    def scan(
        self, T: np.ndarray, threshold: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The exact maximum of every design, and the rows above each design's threshold.

        Args:
            T: Designs, shape (pop, N), entries >= 0.
            threshold: Each design's threshold, shape (pop,), or None (maxima only).

        Returns:
            ``(worst, design, row)``: ``max_r rows[r] . T[p]`` for each design (pop,), and
            pairs (design index, row index) with ``rows[r] . T[p] > threshold[p]``, each
            shape (K,) (empty without a threshold): every such row of a design, or its
            :data:`FOUND` largest at least (a design above its threshold has one at least).
        """
        T = np.atleast_2d(np.asarray(T, dtype=float))
        pop, n_rows = len(T), len(self.matrix)
        empty = np.zeros(0, dtype=np.intp)
        if pop == 0 or n_rows == 0:
            return np.zeros(pop), empty, empty
        if n_rows <= DIRECT_ROWS:  # few rows: every value in double, directly
            return _direct(T, self.matrix, threshold)
        step = max(1, CHUNK // n_rows)
        worst = np.empty(pop)
        designs, rows = [], []
        for start in range(0, pop, step):
            part = T[start : start + step]
            limit = None if threshold is None else threshold[start : start + step]
            value, p, r = self._part(part, limit)
            worst[start : start + step] = value
            designs.append(start + p)
            rows.append(r)
        if threshold is None:
            return worst, empty, empty
        return worst, np.concatenate(designs), np.concatenate(rows)

    def _part(
        self, part: np.ndarray, threshold: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`scan` of designs whose (designs, rows) product fits :data:`CHUNK`."""
        n_rows = len(self.matrix)
        values = (part @ self.merge).astype(np.float32) @ self.single  # (p, R), single
        top = values.max(axis=1)
        cut = top * np.float32(1.0 - SINGLE_ERROR)  # the rows near the maximum
        if threshold is not None:  # and those that may be above the threshold
            cut = np.minimum(cut, (threshold * (1.0 - SINGLE_ERROR)).astype(np.float32))
        tiny = ~(top >= TINY)  # (and NaN: its maximum is NaN, as in double)
        cut[tiny] = np.inf  # these designs: every row in double below
        flat = np.flatnonzero(values >= cut[:, None])  # row-major: by design, then row
        p, r = np.divmod(flat, n_rows)
        counts = np.bincount(p, minlength=len(part))
        if threshold is not None and np.any(counts > FOUND):  # the largest of many
            keep = _largest(p, values.ravel()[flat], counts, top * np.float32(1.0 - SINGLE_ERROR))
            p, r = p[keep], r[keep]
        exact = np.einsum("qn,qn->q", part[p], self.matrix[r])  # double, near rows only
        best = np.full(len(part), -np.inf)
        np.maximum.at(best, p, exact)
        out_p, out_r = p, r
        if np.any(tiny):
            small = np.flatnonzero(tiny)
            limit = None if threshold is None else threshold[small]
            best[small], q, s = _direct(part[small], self.matrix, limit)
            out_p, out_r = np.concatenate([p, small[q]]), np.concatenate([r, s])
            exact = np.concatenate([exact, np.einsum("qn,qn->q", part[small[q]], self.matrix[s])])
        if threshold is None:
            return best, out_p[:0], out_r[:0]
        above = exact > threshold[out_p]
        return best, out_p[above], out_r[above]

    def worst(self, T: np.ndarray) -> np.ndarray:
        """``max_r rows[r] . t`` of designs T (shape (..., N)) -> shape (...)."""
        T = np.asarray(T, dtype=float)
        flat = T.reshape(-1, T.shape[-1])
        return self.scan(flat)[0].reshape(T.shape[:-1])


def merged_columns(matrix: np.ndarray) -> np.ndarray:
    """Columns that are multiples of one another merged into one, shape (N, C).

    Column k joins the group of an earlier column j when ``matrix[:, k] = c matrix[:, j]``
    within :data:`SAME_COLUMN` times the largest entry of column k, at every row (c: the
    ratio of the two largest entries); its entry in the group's column is c. A column of
    zeros is in no group (its row of the result is zero).

    Args:
        matrix: Rows, shape (R, N), entries >= 0.

    Returns:
        The merge, shape (N, C): entry (k, g) is column k's multiple of group g's first column.
    """
    n_cols = matrix.shape[1]
    scale = matrix.max(axis=0, initial=0.0)
    unit = matrix / np.where(scale > 0, scale, 1.0)  # each column with its largest entry 1
    key = np.round(unit.mean(axis=0), 6)  # candidates: the same mean of the scaled column
    groups: list[list[int]] = []
    leads: dict[float, list[int]] = {}
    for k in np.flatnonzero(scale > 0):
        for g in leads.setdefault(float(key[k]), []):
            j = groups[g][0]
            c = scale[k] / scale[j]
            if np.all(np.abs(matrix[:, k] - c * matrix[:, j]) <= SAME_COLUMN * scale[k]):
                groups[g].append(int(k))
                break
        else:
            leads[float(key[k])].append(len(groups))
            groups.append([int(k)])
    merge = np.zeros((n_cols, len(groups)))
    for g, members in enumerate(groups):
        merge[members, g] = scale[members] / scale[members[0]]
    return merge


def _direct(
    T: np.ndarray, matrix: np.ndarray, threshold: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:meth:`RowScan.scan` with every value in double (few rows or tiny designs)."""
    values = T @ matrix.T
    worst = values.max(axis=1, initial=-np.inf)
    if threshold is None:
        empty = np.zeros(0, dtype=np.intp)
        return worst, empty, empty
    flat = np.flatnonzero(values > threshold[:, None])
    p, r = np.divmod(flat, matrix.shape[0])
    counts = np.bincount(p, minlength=len(T))
    if np.any(counts > FOUND):
        keep = _largest(p, values.ravel()[flat], counts, None)
        p, r = p[keep], r[keep]
    return worst, p, r


def _largest(
    p: np.ndarray, value: np.ndarray, counts: np.ndarray, top: np.ndarray | None
) -> np.ndarray:
    """Which pairs to keep: at most :data:`FOUND` per design, those of largest value.

    Args:
        p: The design of each pair, shape (K,), non-decreasing.
        value: The value of each pair, shape (K,).
        counts: The pairs of each design, shape (pop,).
        top: Per design, values at least this stay besides (the rows near its maximum), or
            None.

    Returns:
        A mask of the pairs kept, shape (K,).
    """
    keep = counts[p] <= FOUND
    many = np.flatnonzero(~keep)
    order = many[np.lexsort((-value[many], p[many]))]  # by design, largest first
    design = p[order]
    starts = np.flatnonzero(np.r_[True, design[1:] != design[:-1]]) if len(order) else many
    rank = np.arange(len(order)) - np.repeat(starts, np.diff(np.r_[starts, len(order)]))
    keep[order[rank < FOUND]] = True
    if top is not None:
        keep |= value >= top[p]
    return keep
