"""One level's exact solution and the Newton methods' settings.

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
