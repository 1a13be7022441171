"""Cost of the extra error groups: Jacobian and exact model, with and without them.

Prints, for each five-axis machine: the number of parameters, the time of one analytic error
Jacobian, of one exact perturbed placement, of a finite-difference Jacobian (for scale), and
the ratios. Run: PYTHONPATH=. python benchmarks/bench_error_groups.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import urdf_accuracy as ua

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def _time(fn, repeat: int) -> float:
    start = time.perf_counter()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - start) / repeat


def main() -> None:
    print(
        f"{'machine':<20} {'groups':<28} {'N':>4} {'J (us)':>9} {'exact (us)':>11} "
        f"{'FD J (ms)':>10} {'FD/J':>7}"
    )
    for name in ("table_table_5axis", "head_table_5axis"):
        path = ROBOTS / f"{name}.urdf"
        plain = ua.load_machine(path, sidecar=False)
        full = ua.load_machine(
            path,
            sidecar=False,
            location_errors=True,
            assembly_errors=True,
            motions={u.name: {"dx": 2, "dy": 2, "dz": 2} for u in plain.units if u.name != "X"},
            tables={"X": ROBOTS / "table_table_5axis_X.csv"}
            if name == "table_table_5axis"
            else None,
        )
        label_full = "all groups" + (" (+table on X)" if name == "table_table_5axis" else "")
        for label, machine in (("motion only", plain), (label_full, full)):
            rng = np.random.default_rng(0)
            q = machine.configuration(machine.random_positions(rng, 1)[0])
            errors = rng.normal(size=len(machine.parameters)) * 1e-6
            t_j = _time(lambda m=machine, q=q: ua.error_jacobian(m, q), 300)
            t_x = _time(lambda m=machine, q=q, e=errors: ua.perturbed_tool_placement(m, e, q), 300)
            n = len(machine.parameters)
            t_fd = 2 * n * _time(lambda m=machine, q=q, e=errors: ua.error_twist(m, e, q), 30)
            print(
                f"{name:<20} {label:<28} {n:>4} {t_j * 1e6:>9.1f} {t_x * 1e6:>11.1f} "
                f"{t_fd * 1e3:>10.2f} {t_fd / t_j:>7.0f}"
            )


if __name__ == "__main__":
    main()
