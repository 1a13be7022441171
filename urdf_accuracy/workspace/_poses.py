"""Poses of the workspace: a grid over the joint limits, or a seeded sample with its corners."""

from __future__ import annotations

import itertools
import math

import numpy as np

from .._machine import Machine
from ..exceptions import UrdfAccuracyError


def _ranges(machine: Machine) -> dict[str, tuple[float, float]]:
    out = {}
    for unit in machine.units:
        if unit.mimic is None:
            if unit.lower is None or unit.upper is None:
                out[unit.name] = (-math.pi, math.pi)
            else:
                out[unit.name] = (unit.lower, unit.upper)
    return out


def grid_poses(machine: Machine, n: int) -> list[dict[str, float]]:
    """A grid of n positions per settable joint over its limits (n**d poses, d joints).

    Raises:
        UrdfAccuracyError: n below 2, or a grid of more than a million poses.
    """
    ranges = _ranges(machine)
    if n < 2:
        raise UrdfAccuracyError(f"a grid needs at least 2 positions per joint, got {n}")
    if n ** len(ranges) > 1_000_000:
        raise UrdfAccuracyError(
            f"a grid of {n} positions over {len(ranges)} joints is {n ** len(ranges)} poses; "
            "give a smaller --grid or use --samples"
        )
    axes = [np.linspace(low, high, n) for low, high in ranges.values()]
    return [
        dict(zip(ranges, map(float, values), strict=True)) for values in itertools.product(*axes)
    ]


def sample_poses(machine: Machine, n: int, seed: int = 0) -> list[dict[str, float]]:
    """N poses: the corners of the joint limits (up to n), then a seeded uniform sample."""
    ranges = _ranges(machine)
    corners = [
        dict(zip(ranges, values, strict=True))
        for values in itertools.product(*[(low, high) for low, high in ranges.values()])
    ]
    poses = corners[:n]
    rng = np.random.default_rng(seed)
    while len(poses) < n:
        poses.append({name: float(rng.uniform(low, high)) for name, (low, high) in ranges.items()})
    return poses
