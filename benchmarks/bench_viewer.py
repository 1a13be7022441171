"""Viewer: time to build the scene and the static page, and the page's size.

Run: PYTHONPATH=. python benchmarks/bench_viewer.py
"""

from __future__ import annotations

import time
from pathlib import Path

import urdf_accuracy as ua

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def best_of(n, fn):
    times = []
    for _ in range(n):
        start = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - start)
    return min(times), out


def main() -> None:
    cases = [
        (
            "pallet_changer",
            ROBOTS / "pallet_changer.urdf",
            ROBOTS / "pallet_changer_errors.toml",
            None,
        ),
        (
            "vmc_3axis",
            ROBOTS / "vmc_3axis.urdf",
            ROBOTS / "vmc_3axis_errors.toml",
            {"X": "150mm", "Y": "-80mm", "Z": "200mm"},
        ),
    ]
    print(
        f"{'machine':16s} {'scene (ms)':>11s} {'page (ms)':>10s} {'commands':>9s} {'page (kB)':>10s}"
    )
    for name, urdf, errors_file, pose in cases:
        machine = ua.load_machine(urdf)
        errors = ua.load_errors(machine, errors_file)
        ua.show(machine, errors, pose, serve=False)  # warm up (imports)
        scene_time, view = best_of(5, lambda: ua.show(machine, errors, pose, serve=False))
        page_time, page = best_of(5, view.html)
        print(
            f"{name:16s} {scene_time * 1e3:11.1f} {page_time * 1e3:10.1f} "
            f"{len(view.window.packed):9d} {len(page.encode()) / 1e3:10.0f}"
        )


if __name__ == "__main__":
    main()
