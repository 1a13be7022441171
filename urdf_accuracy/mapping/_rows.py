"""Constraint rows of a worst case, and their pruning in array code.

A worst case over the tolerance box is a maximum of linear functions of the tolerances t
(shape (N,), SI): ``max_r rows[r] . t`` with every entry of ``rows`` >= 0. A row comes from
one pose and one direction: a workpiece axis (``|Jp_i(q)|``, the worst case of one component)
or a unit vector u (``|u . Jp(q)|``, see :mod:`._distance`). Rows that are duplicates of
another, or dominated entry-wise by another (``rows[s] >= rows[r]``), can never be the maximum
for t >= 0: dropping them is exact, and :func:`prune` drops every one of them (and nothing
else) at any number of rows; the maximum itself is taken through :mod:`._scan`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import _scan
from ._scan import RowScan

#: Rows of a block of the pruning (compared with the kept rows, then with each other).
BLOCK = 256
#: The heaviest kept rows each block is compared with entry by entry first.
DENSE = 32
#: Candidate dominators few enough to compare with a block entry by entry, without bitsets.
DIRECT = 512
#: Levels of the quantised ranks that filter the candidate dominators.
LEVELS = 128
#: Candidate pairs few enough to compare exactly rather than filter further.
EXACT_PAIRS = 4096


@dataclass(frozen=True, eq=False)
class Rows:
    """Rows ``value[r] . t`` of a worst case, with where each comes from.

    Attributes:
        matrix: The rows, shape (R, N), entries >= 0 (m per SI unit of each tolerance, or rad
            per unit for orientation rows).
        pose: The index of the pose each row comes from (for duplicates, the first), (R,).
        direction: The index of its direction at that pose (a workpiece axis 0, 1, 2, or a
            unit vector of the direction set), shape (R,).
    """

    matrix: np.ndarray
    pose: np.ndarray
    direction: np.ndarray

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Rows):
            return NotImplemented
        return all(
            np.array_equal(getattr(self, f), getattr(other, f)) for f in self.__dataclass_fields__
        )

    __hash__ = None  # type: ignore[assignment]

    def __len__(self) -> int:
        return len(self.matrix)

    def values(self, T: np.ndarray) -> np.ndarray:
        """``T @ rows.T``: every row's value for designs T (shape (..., N)) -> (..., R)."""
        return np.asarray(T) @ self.matrix.T

    @cached_property
    def scanner(self) -> RowScan:
        """The rows for exact maxima in single precision first (:mod:`._scan`), built once."""
        return RowScan(self.matrix)

    def worst(self, T: np.ndarray) -> np.ndarray:
        """The worst case ``max_r rows[r] . t`` of designs T, shape (...), over every row.

        Beyond :data:`._scan.DIRECT_ROWS` rows through :attr:`scanner` (the same maximum, with a
        single-precision product and no (pop, rows) double array).
        """
        if not len(self.matrix):
            return np.zeros(np.shape(T)[:-1])
        if len(self.matrix) > _scan.DIRECT_ROWS:
            return self.scanner.worst(T)
        return self.values(T).max(axis=-1)


def rows_from_blocks(blocks: np.ndarray) -> Rows:
    """Pruned rows of per-pose blocks.

    Args:
        blocks: Shape (P, D, N): for each pose, D rows (one per direction), entries >= 0.

    Returns:
        The rows that can be the maximum, with their pose and direction indices.
    """
    P, D, N = blocks.shape
    matrix = blocks.reshape(P * D, N)
    pose = np.repeat(np.arange(P), D)
    direction = np.tile(np.arange(D), P)
    keep = prune(matrix)
    return Rows(matrix[keep], pose[keep], direction[keep])


def prune(matrix: np.ndarray) -> np.ndarray:
    """Indices of the rows that no other row dominates (the first of duplicates), exactly.

    Row s dominates row r when ``s >= r`` entry-wise and s differs from r, or s is an
    earlier copy of r. Domination is transitive, so every dropped row is dominated by a
    kept one and the maximum over the kept rows is the maximum over all of them for every
    t >= 0; a kept row is dominated by no row (a brute-force comparison of every pair keeps
    the same rows, tests/test_mapping_dense.py).

    The first copies of the distinct rows (:func:`first_copies`) are taken in order of
    decreasing sum (a dominator's sum is at least the sum of the row it dominates), in
    blocks of :data:`BLOCK`. A block's rows are compared with the heaviest :data:`DENSE`
    rows kept so far, then the rest with every row kept so far (and the block's own): entry
    by entry while they are at most :data:`DIRECT`, else through bitsets of the rows whose
    quantised rank in a column is at least the row's (:data:`LEVELS` levels; a dominator's
    rank is at least the dominated row's in every column), intersected column by column,
    which leaves the few possible dominators that are then compared exactly. Where a row
    has no dominator the bitsets soon empty: the cost grows with the rows times the kept
    rows over 64 (words), not with the pairs.

    Args:
        matrix: Rows, shape (R, N), entries >= 0.

    Returns:
        Indices into ``matrix`` of the kept rows, in order of decreasing sum.
    """
    matrix = np.asarray(matrix, dtype=float)
    if len(matrix) == 0:
        return np.zeros(0, dtype=int)
    first = first_copies(matrix)
    rows = matrix[first]
    sums = rows.sum(axis=1)
    order = np.argsort(-sums, kind="stable")
    dead = _dominated(rows[order], sums[order])
    return first[order[~dead]]


def first_copies(matrix: np.ndarray) -> np.ndarray:
    """Indices of the first copy of every distinct row, in increasing order.

    The later copies are dominated by the first: dropped before the comparisons (a dense
    workspace of a machine whose orientation does not change repeats a few rows thousands
    of times, all of one sum). Rows are compared bit for bit, with -0.0 read as 0.0.

    Args:
        matrix: Rows, shape (R, N), finite.
    """
    rows = np.ascontiguousarray(np.asarray(matrix, dtype=float) + 0.0)
    if rows.shape[1] == 0:
        return np.zeros(min(1, len(rows)), dtype=np.intp)
    keys = rows.view(np.dtype((np.void, rows.dtype.itemsize * rows.shape[1]))).ravel()
    _, first = np.unique(keys, return_index=True)
    return np.sort(first)


def _dominated(rows: np.ndarray, sums: np.ndarray) -> np.ndarray:
    """Which rows (sorted by decreasing sum) another row dominates, shape (R,) bool."""
    n = len(rows)
    dead = np.zeros(n, bool)
    kept = np.zeros(0, dtype=np.intp)
    bits: _Bitsets | None = None
    for start in range(0, n, BLOCK):
        block = np.arange(start, min(n, start + BLOCK))
        rest = block
        heavy = kept[:DENSE]  # earlier rows: >= everywhere dominates
        if len(heavy):
            covered = np.all(rows[heavy][None, :, :] >= rows[rest][:, None, :], axis=2)
            rest = rest[~covered.any(axis=1)]
            dead[block] = True
            dead[rest] = False
        if len(rest):
            # every row as heavy as the block's lightest (and not dropped) is a candidate
            end = int(np.searchsorted(-sums, -sums[block[-1]] * (1.0 - 1e-12), side="right"))
            if end <= DIRECT:
                dead[rest] = _direct(rows, rest, end, dead)
            else:
                if bits is None:
                    bits = _Bitsets(rows)
                dead[rest] = bits.dominated(rows, rest, end, dead)
        kept = np.concatenate([kept, block[~dead[block]]])
    return dead


def _direct(rows: np.ndarray, index: np.ndarray, end: int, dead: np.ndarray) -> np.ndarray:
    """Which rows of ``index`` a live row among the first ``end`` dominates, entry by entry."""
    candidates = np.flatnonzero(~dead[:end])
    s, r = rows[candidates][None, :, :], rows[index][:, None, :]
    at_least = np.all(s >= r, axis=2)
    differ = np.any(s > r, axis=2) | (candidates[None, :] < index[:, None])
    return (at_least & differ).any(axis=1)


class _Bitsets:
    """Per column and level, the bitset of the rows whose quantised rank is at least it."""

    def __init__(self, rows: np.ndarray):
        n, n_cols = rows.shape
        self.words = (n + 63) // 64
        self.columns = _filter_order(rows)
        self.levels = np.empty((n, n_cols), dtype=np.intp)
        self.sets = np.zeros((n_cols, LEVELS, self.words), dtype=np.uint64)
        word, bit = np.arange(n) // 64, np.uint64(1) << (np.arange(n) % 64).astype(np.uint64)
        for c, j in enumerate(self.columns):
            column = rows[:, j]
            # the rank of a value (ties share the lowest): never less for a larger value
            rank = np.searchsorted(np.sort(column), column, side="left")
            level = rank * LEVELS // n
            self.levels[:, c] = level
            exactly = np.zeros((LEVELS, self.words), dtype=np.uint64)
            np.add.at(exactly, (level, word), bit)  # distinct bits: add is or
            self.sets[c] = np.bitwise_or.accumulate(exactly[::-1], axis=0)[::-1]

    def dominated(
        self, rows: np.ndarray, index: np.ndarray, end: np.ndarray | int, dead: np.ndarray
    ) -> np.ndarray:
        """Which rows of ``index`` a live row among the first ``end`` dominates, exactly."""
        words = (int(end) + 63) // 64
        live = np.zeros(words * 64, bool)
        live[:end] = ~dead[:end]
        candidates = np.repeat(
            np.packbits(live, bitorder="little").view(np.uint64)[None], len(index), axis=0
        )
        own = (index // 64 < words).nonzero()[0]
        candidates[own, index[own] // 64] &= ~(np.uint64(1) << (index[own] % 64).astype(np.uint64))
        out = np.zeros(len(index), bool)
        open_ = np.arange(len(index))
        for c in range(len(self.columns)):
            candidates &= self.sets[c][self.levels[index[open_], c], :words]
            if c >= 1:
                some = candidates.any(axis=1)
                if not some.all():
                    open_, candidates = open_[some], candidates[some]
                if not len(open_):
                    return out
                if _count_bits(candidates) <= EXACT_PAIRS:
                    break  # few candidates left: compared exactly below
        # the candidates left, compared exactly (s >= r, and s != r or s is earlier), a few
        # words at a time, the heaviest first: a row found dominated is not compared again
        row_at, word_at = np.nonzero(candidates)
        shifts = np.arange(64, dtype=np.uint64)
        step = max(1, EXACT_PAIRS // 8)
        for start in range(0, len(row_at), step):
            at, word = row_at[start : start + step], word_at[start : start + step]
            pending = ~out[open_[at]]
            at, word = at[pending], word[pending]
            hit = ((candidates[at, word][:, None] >> shifts) & np.uint64(1)).astype(bool)
            pair, bit_at = np.nonzero(hit)
            r = index[open_[at[pair]]]
            s = word[pair] * 64 + bit_at
            at_least = np.all(rows[s] >= rows[r], axis=1)
            differ = np.any(rows[s] > rows[r], axis=1) | (s < r)
            out[open_[at[pair[at_least & differ]]]] = True
        return out


def _filter_order(rows: np.ndarray, sample: int = 300) -> np.ndarray:
    """The columns in the order that separates the most pairs of rows first.

    Greedy on a sample of the rows (pairs of a heavier and a lighter row): each next column
    is the one under which the fewest pairs still compare ``>=`` in every chosen column;
    the columns left then follow, those with the fewest zeros first (a zero filters
    nothing).
    """
    n = len(rows)
    pick = np.linspace(0, n - 1, min(n, sample)).astype(int)
    part = rows[pick]
    a, b = np.triu_indices(len(part), 1)
    ge = (part[a] >= part[b]).astype(np.float32)  # (pairs, N): heavier >= lighter
    order: list[int] = []
    left = np.ones(len(a), np.float32)
    rest = list(np.argsort(-(rows > 0).sum(axis=0), kind="stable"))
    while rest:
        counts = left @ ge[:, rest]  # pairs still >= in every chosen column, and this one
        pick = int(np.argmin(counts))
        if counts[pick] >= left.sum():  # separates no further pair (dominated ones stay)
            break
        order.append(int(rest.pop(pick)))
        left *= ge[:, order[-1]]
    return np.array(order + [int(j) for j in rest], dtype=np.intp)


def _count_bits(words: np.ndarray) -> int:
    """The number of set bits of an array of uint64."""
    count = getattr(np, "bitwise_count", None)  # numpy >= 2.0
    if count is not None:
        return int(count(words).sum())
    return int(np.unpackbits(words.view(np.uint8)).sum())
