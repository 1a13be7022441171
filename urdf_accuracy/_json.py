"""JSON-ready values: numpy arrays and scalars to lists and floats, infinities and NaN to null."""

from __future__ import annotations

import math

import numpy as np


def json_ready(value: object) -> object:
    """A copy of value that ``json.dumps(..., allow_nan=False)`` accepts.

    Infinite and NaN floats become None (an infinite pitch is ``null`` in JSON); numpy arrays
    and scalars become lists and Python numbers; mapping keys become strings.
    """
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {str(k): json_ready(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [json_ready(v) for v in value]
    if isinstance(value, np.ndarray):
        return json_ready(value.tolist())
    if isinstance(value, np.generic):
        return json_ready(value.item())
    return value
