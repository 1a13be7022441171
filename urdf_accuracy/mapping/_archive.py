"""The archive of a run: every non-dominated feasible design evaluated, updated in place.

A run's last population holds only ``pop`` of the designs it finds on the front; the archive
keeps every non-dominated feasible design evaluated (distinct objectives), at most ``size``:
beyond that the most crowded are dropped. Two objectives make it a sorted list: by the first
objective rising, the second falls. A batch of new designs is merged in without sorting
what is already there: the batch's own non-dominated designs (one sort of the batch), a
binary search of each into the archive (the archive's design just before it dominates it or
nothing does), a binary search of each archive design into the batch (the same the other
way), and an insertion at the positions found.
"""

from __future__ import annotations

import numpy as np

from ._operators import _sorted_crowding


def nondominated_sorted(F: np.ndarray) -> np.ndarray:
    """Indices of the distinct non-dominated points of F (n, 2), by the first objective.

    Of equal points the first is kept.
    """
    order = np.lexsort((F[:, 1], F[:, 0]))
    f2 = F[order, 1]
    best_before = np.minimum.accumulate(np.concatenate([[np.inf], f2[:-1]]))
    return order[f2 < best_before]


class Archive:
    """Non-dominated feasible designs ``X, F, G``, sorted by the first objective.

    The three are kept side by side in one array (a design's row: X, then F, then G), so
    that each filtering or merge is one indexing; ``X``, ``F`` and ``G`` are copies. The
    designs added wait in a buffer until it holds ``size`` designs (or the archive is read):
    a merge costs about the same for 200 designs as for 1,000, so a run merges every few
    generations rather than every one. The thinning then sees the buffered designs together.

    Args:
        size: The most designs kept.
    """

    def __init__(self, size: int):
        self.size = size
        self._rows: np.ndarray | None = None  # (K, N + 2 + m)
        self._n = 0
        self._f0: np.ndarray | None = None  # the first objective, contiguous (K,)
        self._f1: np.ndarray | None = None
        self._pending: list[np.ndarray] = []  # feasible designs' rows not merged yet
        self._waiting = 0

    @property
    def X(self) -> np.ndarray | None:
        """The designs, shape (K, N) (None before the first batch)."""
        self._flush()
        return None if self._rows is None else self._rows[:, : self._n].copy()

    @property
    def F(self) -> np.ndarray | None:
        """The objectives, shape (K, 2)."""
        self._flush()
        return None if self._rows is None else self._rows[:, self._n : self._n + 2].copy()

    @property
    def G(self) -> np.ndarray | None:
        """The constraints, shape (K, m)."""
        self._flush()
        return None if self._rows is None else self._rows[:, self._n + 2 :].copy()

    def add(self, X: np.ndarray, F: np.ndarray, G: np.ndarray, CV: np.ndarray) -> None:
        """Add designs (the infeasible ones, CV > 0, are ignored); merged by :meth:`_flush`.

        The arrays are kept as given until the merge: the caller must not change them.
        """
        self._n = X.shape[1]
        self._pending.append((X, F, G, CV))
        self._waiting += len(X)
        if self._waiting >= self.size:
            self._flush()

    def _flush(self) -> None:
        """Merge the buffered designs in.

        The buffered objectives are first screened against the archive (a design that an
        archived one dominates or equals goes: that it might dominate another buffered one
        does not matter, as the archived one then dominates that one too), then the
        non-dominated ones among those left are merged; only they are gathered whole.
        """
        if not self._pending:
            return
        pending, self._pending, self._waiting = self._pending, [], 0
        parts = zip(*pending, strict=True)
        X, F, G, CV = (part[0] if len(pending) == 1 else np.concatenate(part) for part in parts)
        ok = np.flatnonzero(CV <= 0.0)
        if self._rows is not None and len(self._rows) and len(ok):
            a0, a1 = self._f0, self._f1
            # The archive's design with the largest first objective <= a new one's has the
            # smallest second among those: the new design is dominated (or equalled) iff by it.
            before = np.searchsorted(a0, F[ok, 0], side="right") - 1
            ok = ok[(before < 0) | (a1[np.maximum(before, 0)] > F[ok, 1])]
            if not len(ok):
                return
        new = ok[nondominated_sorted(F[ok])]
        batch = np.hstack([X[new], F[new], G[new]])
        if self._rows is None or not len(self._rows):
            self._set(batch)
            self._thin()
            return
        n = self._n
        f0, f1 = batch[:, n], batch[:, n + 1]
        a0, a1 = self._f0, self._f1
        # An archive design dominated by a new one goes.
        before = np.searchsorted(f0, a0, side="right") - 1
        stays = np.flatnonzero((before < 0) | (f1[np.maximum(before, 0)] > a1))
        # Merged in order of the first objective: a new design goes after the archive's
        # designs with a smaller first objective (none equal: those would dominate it).
        at = np.searchsorted(a0[stays], f0)
        place_new = at + np.arange(len(at))
        place_old = np.arange(len(stays)) + np.searchsorted(at, np.arange(len(stays)), "right")
        rows = np.empty((len(stays) + len(batch), self._rows.shape[1]))
        rows[place_old] = self._rows[stays]
        rows[place_new] = batch
        self._set(rows)
        self._thin()

    def _set(self, rows: np.ndarray) -> None:
        self._rows = rows
        self._f0 = np.ascontiguousarray(rows[:, self._n])
        self._f1 = np.ascontiguousarray(rows[:, self._n + 1])

    def _thin(self) -> None:
        """Drop the most crowded designs beyond ``size`` (crowding of the sorted front)."""
        excess = len(self._rows) - self.size
        if excess <= 0:
            return
        crowd = _sorted_crowding(np.column_stack([self._f0, self._f1]))
        keep = np.sort(np.argsort(-crowd, kind="stable")[: self.size])
        self._set(self._rows[keep])
