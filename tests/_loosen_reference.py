"""The loosening as it reads, one design and one row at a time: the tests' reference."""

import numpy as np


def raise_one_by_one(T, rows, limits, orders, upper):
    """Each design's tolerances raised in its order as far as its rows and bound allow."""
    T = np.array(T, dtype=float)
    load = T @ rows.T  # the same starting loads as the kernels'
    for i in range(len(T)):
        for k in orders[i]:
            step = np.inf
            for r in range(len(rows)):
                if rows[r, k] > 0:
                    step = min(step, (limits[i, r] - load[i, r]) / rows[r, k])
            new = min(T[i, k] + max(step, 0.0), upper[k])
            load[i] += (new - T[i, k]) * rows[:, k]
            T[i, k] = new
    return T
