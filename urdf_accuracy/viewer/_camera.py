"""Framing: the camera, grid and axes set so that the machine fills the view on opening.

meshcat's orbit camera looks at the world origin from (3, 0, 1) m. The scene is drawn in a
group translated by ``-centre`` so that the machine's centre is at that origin; the camera is
moved to a distance that fits the machine's bounding sphere, the grid is put under the
machine with squares of a round size, and the axes marker on the machine's origin.
"""

from __future__ import annotations

import math

import numpy as np

#: Direction the camera looks from (machine coordinates): front right, above.
VIEW_FROM = np.array([1.1, 1.5, 0.9])
FOV_DEG = 40.0


def bounds(points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounds (low, high) of points (shape (N, 3), m); a 0.1 m box if empty."""
    points = np.asarray(points, float).reshape(-1, 3)
    if len(points) == 0:
        return -0.05 * np.ones(3), 0.05 * np.ones(3)
    return points.min(axis=0), points.max(axis=0)


def size_of(low: np.ndarray, high: np.ndarray) -> float:
    """The bounding box diagonal (m), at least 1 cm."""
    return max(float(np.linalg.norm(high - low)), 0.01)


def nice(value: float) -> float:
    """The 1, 2 or 5 times a power of ten nearest below ``value`` (> 0)."""
    power = 10.0 ** math.floor(math.log10(value))
    for step in (5.0, 2.0, 1.0):
        if step * power <= value * (1 + 1e-12):
            return step * power
    return power  # pragma: no cover


def view_direction(avoid: np.ndarray | None = None) -> np.ndarray:
    """The unit direction the camera looks from.

    It is :data:`VIEW_FROM`, turned away from a line direction ``avoid`` (the error screw
    axis) when it is nearly along it, so that the line is seen broadside rather than end-on.
    """
    d = VIEW_FROM / np.linalg.norm(VIEW_FROM)
    if avoid is not None and np.linalg.norm(avoid) > 0:
        s = np.asarray(avoid, float) / np.linalg.norm(avoid)
        along = float(np.dot(d, s))
        if abs(along) > 0.5:
            d = d - 0.9 * along * s
            if d[2] < 0.3 * np.linalg.norm(d):
                d[2] = 0.3 * np.linalg.norm(d)
            d /= np.linalg.norm(d)
    return d


def camera_position(
    radius: float, aspect: float = 16 / 9, avoid: np.ndarray | None = None
) -> np.ndarray:
    """Camera position relative to the centre (machine coordinates, m).

    It fits a sphere of the given radius in the view (vertical field of view
    :data:`FOV_DEG`), looking from :func:`view_direction`.
    """
    half = math.radians(FOV_DEG) / 2
    half = min(half, math.atan(math.tan(half) * aspect))
    distance = 1.08 * radius / math.sin(half)
    return distance * view_direction(avoid)


def frame_scene(
    vis, low: np.ndarray, high: np.ndarray, avoid: np.ndarray | None = None
) -> dict[str, object]:
    """Centre the scene, place the camera, grid and axes.

    Args:
        vis: The root Visualizer.
        low: The machine's lower bounds in machine coordinates (m), shape (3,).
        high: Its upper bounds (m), shape (3,).
        avoid: A direction not to look along (the error screw axis), or None.

    Returns:
        ``{"centre", "radius", "camera", "grid_cell"}`` (m).
    """
    centre = (low + high) / 2
    radius = 0.5 * size_of(low, high)
    offset = np.eye(4)
    offset[:3, 3] = -centre
    vis["urdf_accuracy"].set_transform(offset)
    camera = camera_position(radius, avoid=avoid)
    node = vis["/Cameras/default/rotated/<object>"]
    # The camera node's frame is three.js's (y up): machine (a, b, c) is (a, c, -b) there.
    node.set_property("position", [float(camera[0]), float(camera[2]), float(-camera[1])])
    node.set_property("fov", FOV_DEG)
    node.set_property("near", radius / 200)
    node.set_property("far", radius * 200)
    cell = nice(max(2 * radius / 5, 1e-3))
    grid = np.diag([cell / 0.5] * 3 + [1.0])  # meshcat's grid: 20 m, 0.5 m squares
    grid[:3, 3] = [0.0, 0.0, low[2] - centre[2]]
    vis["/Grid"].set_transform(grid)
    axes = np.diag([0.2 * radius / 0.5] * 3 + [1.0])  # meshcat's axes: 0.5 m long
    axes[:3, 3] = -centre
    vis["/Axes"].set_transform(axes)
    # No 3D background: the page's own (a light gradient) shows through.
    vis["/Background"].set_property("visible", False)
    return {"centre": centre, "radius": radius, "camera": camera, "grid_cell": cell}
