"""The optimiser's loop against brute force: the loosening's kernel, one round of offspring,
survival and the archive."""

from __future__ import annotations

import numpy as np
import pytest

from urdf_accuracy.mapping._loosen import raise_tolerances


def _raise_one_by_one(T, rows, limits, orders, upper):
    """The loosening as it reads, one design and one row at a time (the reference)."""
    T = np.array(T, dtype=float)
    load = T @ rows.T  # the same starting loads as the kernel's
    for i in range(len(T)):
        for k in orders[i]:
            step = np.inf
            for r in range(len(rows)):
                if rows[r, k] > 0:
                    step = min(step, (limits[i, r] - load[i, r]) / rows[r, k])
            step = max(step, 0.0)
            new = min(T[i, k] + step, upper[k])
            load[i] += (new - T[i, k]) * rows[:, k]
            T[i, k] = new
    return T


@pytest.mark.parametrize("n_rows", [0, 1, 4, 40])
def test_raise_tolerances_is_the_loosening_one_row_at_a_time(n_rows):
    rng = np.random.default_rng(n_rows)
    n, pop = 7, 30
    rows = rng.random((n_rows, n)) ** 2
    rows[rng.random(rows.shape) < 0.3] = 0.0  # tolerances a row does not load
    rows[rng.random(rows.shape) < 0.05] = 1e-18  # and rounding noise
    upper = rng.uniform(0.5, 2.0, n)
    T = rng.uniform(0.0, 0.3, (pop, n))
    limits = (T @ rows.T) * rng.uniform(0.9, 1.6, (pop, n_rows))  # some rows over their limit
    limits[:, : min(2, n_rows)] = (T @ rows.T)[:, : min(2, n_rows)]  # some exactly at it
    orders = np.argsort(rng.random((pop, n)), axis=1)[:, :5]  # two tolerances not raised
    expected = _raise_one_by_one(T, rows, limits, orders, upper)
    got = raise_tolerances(T, rows, limits, orders, upper)
    assert np.array_equal(got, expected)
    untouched = np.ones((pop, n), bool)
    untouched[np.arange(pop)[:, None], orders] = False
    assert np.array_equal(got[untouched], T[untouched])
    # limits and orders as the repair passes them: read-only broadcasts
    own = np.broadcast_to((T @ rows.T).max(axis=1, initial=0.0)[:, None], (pop, n_rows))
    same = np.broadcast_to(np.arange(n), (pop, n))
    assert np.array_equal(raise_tolerances(T, rows, own, same, upper),
                          _raise_one_by_one(T, rows, own, same, upper))  # fmt: skip


def test_raise_tolerances_with_a_tolerance_listed_twice():
    rng = np.random.default_rng(7)
    rows = rng.random((9, 4))
    T = rng.uniform(0.0, 0.2, (12, 4))
    limits = (T @ rows.T) * rng.uniform(1.0, 1.5, (12, 9))
    orders = rng.integers(0, 4, (12, 6))  # repeats: a tolerance raised again after others
    upper = np.full(4, 3.0)
    expected = _raise_one_by_one(T, rows, limits, orders, upper)
    assert np.array_equal(raise_tolerances(T, rows, limits, orders, upper), expected)
