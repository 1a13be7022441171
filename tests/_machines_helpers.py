"""Shared helpers of the machine tests: paths and finite differences."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import urdf_accuracy as ua

ROBOTS = Path(__file__).resolve().parent.parent / "robots"
FIVE_AXIS = ("table_table_5axis", "head_table_5axis")
NEW_MACHINES = (*FIVE_AXIS, "hmc_4axis", "lathe_2axis")


def urdf(name: str) -> Path:
    return ROBOTS / f"{name}.urdf"


def finite_difference_jacobian(machine: ua.Machine, q: np.ndarray, h: float = 1e-6) -> np.ndarray:
    """Central differences of the exact error twist, column by column (6 x N)."""
    n = len(machine.parameters)
    out = np.zeros((6, n))
    for k in range(n):
        e = np.zeros(n)
        e[k] = h
        out[:, k] = (ua.error_twist(machine, e, q) - ua.error_twist(machine, -e, q)) / (2 * h)
    return out
