"""The scan and checked repair as they were before the merged-column scan, frozen for the benchmark.

``benchmarks/bench_dense.py --scan`` runs :class:`PreviousScanTolerance` beside the shipped
formulation: the same rows and the same loop (the shipped ``raise_tolerances``), with the
previous :class:`RowScan` (single precision over every column, the near rows by
``np.nonzero`` of the (population, rows) mask), the previous ``loosen_checked`` and the
previous ``_raise``. Copied verbatim from urdf_accuracy/mapping/_scan.py, _loosen.py and
_tolerance.py at commit 6355228; nothing in the package calls it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from urdf_accuracy.mapping._loosen import raise_tolerances
from urdf_accuracy.mapping._tolerance import ToleranceFormulation

#: Relative margin of the single-precision values (their error is below N * 6e-8 + 1e-7).
SINGLE_ERROR = 1e-4
#: Rows up to which every value is taken in double directly.
DIRECT_ROWS = 2048
#: Designs x rows of one single-precision product at most (memory: 4 bytes each).
CHUNK = 8_000_000
#: Rows above its threshold returned per design at most (the largest): the repair adds them
#: and checks again, so it needs some of them each time, not all.
FOUND = 16


class RowScan:
    """Rows, with their single-precision copy for :meth:`scan`.

    Args:
        matrix: The rows, shape (R, N), entries >= 0.
    """

    def __init__(self, matrix: np.ndarray):
        self.matrix = np.asarray(matrix, dtype=float)
        #: The rows in single precision, transposed, shape (N, R).
        self.single = np.ascontiguousarray(self.matrix.T, dtype=np.float32)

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
            values = T @ self.matrix.T
            if threshold is None:
                return values.max(axis=1), empty, empty
            p, r = np.nonzero(_largest(values, values > threshold[:, None]))
            return values.max(axis=1), p, r
        step = max(1, CHUNK // n_rows)
        worst = np.empty(pop)
        designs, rows = [], []
        for start in range(0, pop, step):
            part = T[start : start + step]
            values = part.astype(np.float32) @ self.single  # (p, R), single precision
            top = values.max(axis=1) * np.float32(1.0 - SINGLE_ERROR)
            if threshold is None:
                near = values >= top[:, None]
            else:  # the rows near the maximum, and the largest above the threshold
                limit = (threshold[start : start + step] * (1.0 - SINGLE_ERROR)).astype(top.dtype)
                near = values >= np.minimum(top, limit)[:, None]
                near = _largest(values, near, top)
            p, r = np.nonzero(near)
            exact = np.einsum("qn,qn->q", part[p], self.matrix[r])  # double, near rows only
            best = np.full(len(part), -np.inf)
            np.maximum.at(best, p, exact)
            worst[start : start + step] = best
            if threshold is not None:
                above = exact > threshold[start + p]
                designs.append(start + p[above])
                rows.append(r[above])
        if threshold is None:
            return worst, empty, empty
        return worst, np.concatenate(designs), np.concatenate(rows)

    def worst(self, T: np.ndarray) -> np.ndarray:
        """``max_r rows[r] . t`` of designs T (shape (..., N)) -> shape (...)."""
        T = np.asarray(T, dtype=float)
        flat = T.reshape(-1, T.shape[-1])
        return self.scan(flat)[0].reshape(T.shape[:-1])


def _largest(values: np.ndarray, mask: np.ndarray, top: np.ndarray | None = None) -> np.ndarray:
    """``mask`` with at most :data:`FOUND` entries per row left, those of largest value.

    Entries at least ``top`` (per row, where given) stay besides.
    """
    many = np.flatnonzero(np.count_nonzero(mask, axis=1) > FOUND)
    if len(many):
        part = values[many]
        largest = np.argpartition(part, -FOUND, axis=1)[:, -FOUND:]
        keep = np.zeros(part.shape, bool) if top is None else part >= top[many][:, None]
        keep[np.arange(len(many))[:, None], largest] = True
        mask[many] &= keep
    return mask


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


class PreviousScanTolerance(ToleranceFormulation):
    """The shipped formulation with the previous scan, check and active set."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        for rows in (self.position_rows, self.orientation_rows):
            rows.__dict__["scanner"] = RowScan(rows.matrix)  # Rows.worst uses it

    @classmethod
    def from_options(cls, machine, options, seed=0, source=None):
        """Built as the shipped class is."""
        from urdf_accuracy.mapping._tolerance_options import tolerance_arguments

        return cls(**tolerance_arguments(machine, options, seed, source))

    def _raise(
        self, T: np.ndarray, orders: np.ndarray, to_target: np.ndarray | None = None
    ) -> np.ndarray:
        """Tolerances raised in each design's order up to its limits, checked on every row.

        The limits: the design's own accuracy (for the designs ``to_target``, at least the
        target) and the larger of its orientation and the orientation target, estimated
        on the active rows and corrected on every row (:func:`._loosen.loosen_checked`).
        """
        scanners = [self.position_rows.scanner]
        if self.orientation_target is not None:
            scanners.append(self.orientation_rows.scanner)
        active = self._active
        if all(len(rows) <= DIRECT_ROWS for rows in scanners):  # few: all of them
            active = [np.arange(len(rows)) for rows in scanners]
        elif active is None:  # the rows that bound these designs now
            active = [rows.scan(T, rows.worst(T) * (1.0 - BINDING))[2] for rows in scanners]
        # the worst case over the active rows: the limit, unless a row beyond them is
        # larger (the check finds it and redoes the design with its own worst case)
        limits = [
            (T @ rows.matrix[index].T).max(axis=1, initial=0.0)
            for rows, index in zip(scanners, active, strict=True)
        ]
        if to_target is not None:
            limits[0] = np.where(to_target, np.maximum(limits[0], self.target), limits[0])
        if self.orientation_target is not None:
            limits[1] = np.maximum(limits[1], self.orientation_target)
        blocks = list(zip(scanners, limits, strict=True))
        out, worst, self._active = loosen_checked(T, blocks, orders, self.upper, active)
        orientation_out = worst[1] if len(worst) > 1 else None
        self._memo = (out.copy(), worst[0], orientation_out)
        return out
