"""One level's exact solution, the Newton methods' settings and the dual's map t(g).

Shared by :mod:`._exact` (a level alone) and :mod:`._exact_batch` (every level at once).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Newton iterations of one level at most (over every working set), and of one working set.
MAX_ITERATIONS = 400
_INNER_ITERATIONS = 100
_TOLERANCE = 1e-10
#: Violated rows added to the working set per outer step.
_ADD = 4


@dataclass(frozen=True, eq=False)
class LevelSolution:
    """The cheapest design at one accuracy level.

    Attributes:
        level: The position accuracy level L (m).
        design: The tolerances, shape (N,), SI.
        cost: Its cost.
        multipliers: The rows' multipliers (cost units per m, or per rad for the orientation
            rows), position rows then orientation rows of the formulation, shape (R,).
        slope: ``dC*/dL`` at the level (cost units per m, <= 0); None where the level pins
            tolerances (the tightest) or SLSQP solved it.
        method: ``"newton"``, ``"slsqp"`` or ``"bounds"`` (no row constrains the design).
    """

    level: float
    design: np.ndarray
    cost: float
    multipliers: np.ndarray
    slope: float | None
    method: str


class DualMap:
    """The tolerances that minimise the Lagrangian for the row loads g: t(g) = clip(tau(g)).

    With the cost sum_k a_k exp(-t_k / b_k) and the loads g_k = sum_r mu_r rows[r, k], the
    unconstrained minimiser is tau_k = b_k log(a_k / (b_k g_k)) (infinite where g_k = 0),
    clipped to [lo_k, up_k]. Works on arrays of any leading shape (one level or a batch).

    Args:
        a: Cost coefficients, shape (n,).
        b: Cost scales (m or rad), shape (n,).
        lo: Lower bounds, shape (n,), SI.
        up: Upper bounds, shape (n,), SI.
    """

    def __init__(self, a: np.ndarray, b: np.ndarray, lo: np.ndarray, up: np.ndarray):
        self.a, self.b, self.lo, self.up = a, b, lo, up
        self.g_up = a / b * np.exp(-up / b)  # below: t at its upper bound
        self.g_lo = a / b * np.exp(-lo / b)  # above: t at its lower bound

    def tau(self, g: np.ndarray) -> np.ndarray:
        """The unclipped minimiser, shape of g."""
        with np.errstate(divide="ignore"):
            return np.where(
                g > 0, self.b * np.log(self.a / (self.b * np.maximum(g, 1e-300))), np.inf
            )

    def t(self, g: np.ndarray) -> np.ndarray:
        """The minimiser within the bounds, shape of g."""
        return np.clip(self.tau(g), self.lo, self.up)
