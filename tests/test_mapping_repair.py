"""The repair for few rows against the repair before it, bit for bit, and its kernel's edges.

``benchmarks/_previous_repair.py`` is a frozen copy of the repair before issue 18 item 5's
repair work (every row through ``loosen_checked``, the loop over every step); the shipped
one stacks the rows once and moves each design only at its steps that can move
(:func:`urdf_accuracy.mapping._raise.raise_moving`). Same random draws, same designs.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from urdf_accuracy import load_machine, map_accuracy
from urdf_accuracy.mapping import ToleranceFormulation, _raise
from urdf_accuracy.mapping._loosen import raise_tolerances

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from _loosen_reference import raise_one_by_one
from _previous_repair import previous_repair

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def _same(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


@pytest.mark.parametrize(
    ("name", "options"),
    [
        ("vmc_3axis", {"target": "20um"}),  # 3 rows: every row, the moves
        ("vmc_3axis", {"target": "20um", "orientation_target": "40urad"}),  # two blocks
        ("head_table_5axis", {"target": "20um"}),  # hundreds of rows: the active set
    ],
)
def test_the_front_is_the_previous_repairs_bit_for_bit(name, options):
    machine = load_machine(ROBOTS / f"{name}.urdf")
    runs = []
    for swap in (previous_repair, None):
        f = ToleranceFormulation.from_options(machine, options)
        if swap is None:
            runs.append(map_accuracy(machine, f, gen=20, seed=3, reference_levels=5))
        else:
            with swap():
                runs.append(map_accuracy(machine, f, gen=20, seed=3, reference_levels=5))
    before, now = runs
    assert len(now.pareto_set) > 5
    assert _same(now.pareto_set, before.pareto_set)
    assert _same(now.pareto_front, before.pareto_front)
    assert now.evaluations == before.evaluations


def test_the_repair_and_its_figures_are_the_previous_ones_call_by_call():
    machine = load_machine(ROBOTS / "vmc_3axis.urdf")
    shipped = ToleranceFormulation.from_options(machine, {"target": "20um"})
    previous = ToleranceFormulation.from_options(machine, {"target": "20um"})
    rng = np.random.default_rng(9)
    for _ in range(4):
        T = rng.uniform(shipped.lower, shipped.search_upper, (150, len(shipped.lower)))
        T[:20] = shipped.upper  # every tolerance at its bound
        state = rng.bit_generator.state
        out = shipped.repair(T, np.random.default_rng(4))
        with previous_repair():
            expected = previous.repair(T, np.random.default_rng(4))
        assert _same(out, expected)
        for mine, theirs in zip(shipped.evaluate(out), previous.evaluate(expected), strict=True):
            assert _same(mine, theirs)
        assert rng.bit_generator.state == state  # the draws are the generator's given


def _case(seed: int, n_rows: int, pop: int = 40, n: int = 9):
    rng = np.random.default_rng(seed)
    rows = rng.random((n_rows, n)) ** 2
    rows[rng.random(rows.shape) < 0.35] = 0.0
    rows[:, 0] = 0.0  # a tolerance no row loads: straight to its bound
    upper = rng.uniform(0.5, 2.0, n)
    T = rng.uniform(0.0, 0.4, (pop, n))
    T = np.where(rng.random(T.shape) < 0.2, upper, T)  # some at their bound
    load = T @ rows.T
    limits = load * rng.uniform(0.95, 1.5, (pop, n_rows))
    limits[: pop // 3] = load.max(axis=1, initial=0.0)[: pop // 3, None]  # own worst case
    orders = np.argsort(rng.random((pop, n)), axis=1)[:, : n - 1]
    return T, rows, limits, orders, upper


@pytest.mark.parametrize("n_rows", [1, 3, 8])
def test_the_moves_are_the_loop_at_every_edge(n_rows):
    for seed in range(4):
        T, rows, limits, orders, upper = _case(seed, n_rows)
        table = _raise.step_table(rows, upper)
        assert table is not None
        moved = _raise.raise_moving(T, *table, (T @ rows.T).T.copy(), limits.T, orders)
        assert _same(moved, raise_one_by_one(T, rows, limits, orders, upper))
        assert _same(raise_tolerances(T, rows, limits, orders, upper), moved)
    empty = _raise.raise_moving(T, *table, (T @ rows.T).T.copy(), limits.T, orders[:, :0])
    assert _same(empty, T)  # no step: nothing moves


def test_the_moves_decline_where_they_would_not_be_the_loop():
    T, rows, limits, orders, upper = _case(5, 3)
    table = _raise.step_table(rows, upper)
    above = T.copy()
    above[3, orders[3, 0]] = upper[orders[3, 0]] * 1.5  # above its bound: it would come down
    unbounded = limits.copy()
    unbounded[2, 1] = np.inf
    for designs, bounds in ((above, limits), (T, unbounded)):
        load = (designs @ rows.T).T.copy()
        assert _raise.raise_moving(designs, *table, load, bounds.T, orders) is None
        assert np.array_equal(load, (designs @ rows.T).T)  # untouched
        expected = raise_one_by_one(designs, rows, bounds, orders, upper)
        assert _same(raise_tolerances(designs, rows, bounds, orders, upper), expected)
    assert _raise.step_table(rows[:0], upper) is None
    assert _raise.step_table(np.vstack([rows] * 3), upper) is None  # 9 rows
    assert _raise.step_table(-rows, upper) is None
    assert _raise.step_table(rows, np.full_like(upper, np.inf)) is None
