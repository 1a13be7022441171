"""The exact front's levels solved in one batched Newton method against each level solved alone
(the sweep warm-started level by level, the method before), on every bundled machine."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from urdf_accuracy import load_machine
from urdf_accuracy.mapping import ToleranceFormulation, _exact, _exact_batch
from urdf_accuracy.mapping._exact import ExactSolver

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
LEVELS = 60
CASES = [
    ("vmc_3axis", "60urad"),
    ("head_table_5axis", "60urad"),
    ("hmc_4axis", None),
    ("lathe_2axis", None),
    ("pallet_changer", None),
    ("table_table_5axis", None),
]


def _formulation(name: str, orientation: str | None) -> ToleranceFormulation:
    options = {"poses": 30, "target": "20um"}
    if orientation:
        options["orientation_target"] = orientation
    return ToleranceFormulation.from_options(load_machine(ROBOTS / f"{name}.urdf"), options)


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


@pytest.mark.parametrize(("name", "orientation"), CASES)
def test_the_batched_front_is_the_front_solved_level_by_level(name, orientation):
    f = _formulation(name, orientation)
    alone = ExactSolver(f).front(LEVELS, batched=False)
    batch = ExactSolver(f).front(LEVELS)
    assert batch.batched >= LEVELS - 1  # all but the tightest level (pinned) in the batch
    assert alone.batched == 0 and batch.fallbacks == alone.fallbacks == 0
    assert np.array_equal(batch.levels, alone.levels)
    assert _relative(batch.objectives, alone.objectives) < 1e-9  # cost and accuracy
    finite = np.isfinite(alone.slopes)
    assert np.array_equal(np.isfinite(batch.slopes), finite) and finite.sum() >= LEVELS - 1
    assert _relative(batch.slopes[finite], alone.slopes[finite]) < 1e-9
    # Each within its stopping test: a tolerance the cost hardly depends on may differ by
    # a few 1e-9 of itself (the level-by-level sweep's own error; see the next test).
    assert _relative(batch.designs, alone.designs) < 2e-8
    assert np.all(f.accuracy(batch.designs) <= batch.levels * (1 + 1e-9))
    if orientation:
        assert np.all(f.orientation(batch.designs) <= f.orientation_target * (1 + 1e-9))


def test_the_batched_designs_are_within_1e_9_of_the_converged_optimum(monkeypatch):
    """Against each level solved alone to a 1000 times tighter stopping test."""
    f = _formulation("hmc_4axis", "60urad")
    batch = ExactSolver(f).front(LEVELS)
    monkeypatch.setattr(_exact, "_TOLERANCE", 1e-13)
    tight = ExactSolver(f).front(LEVELS, batched=False)
    assert tight.fallbacks == 0
    assert _relative(batch.designs, tight.designs) < 1e-9
    assert _relative(batch.objectives, tight.objectives) < 1e-11


def test_levels_the_batch_does_not_finish_are_solved_alone(monkeypatch):
    f = _formulation("head_table_5axis", None)
    alone = ExactSolver(f).front(20, batched=False)
    monkeypatch.setattr(_exact_batch, "_INNER_ITERATIONS", 1)  # no level finishes in one step
    batch = ExactSolver(f).front(20)
    assert batch.batched == 0
    assert _relative(batch.objectives, alone.objectives) < 1e-9
    assert _relative(batch.designs, alone.designs) < 2e-8


def test_many_rows_solve_the_levels_in_batches_of_bounded_size(monkeypatch):
    """Levels x rows beyond BATCH_ENTRIES: consecutive batches, the same front as one batch."""
    f = _formulation("head_table_5axis", "60urad")
    whole = ExactSolver(f).front(LEVELS)
    sizes = []
    solve = _exact_batch.solve_levels

    def counted(solver, levels):
        sizes.append(len(levels))
        return solve(solver, levels)

    monkeypatch.setattr(_exact_batch, "solve_levels", counted)
    n_rows = len(ExactSolver(f).rows)
    monkeypatch.setattr(_exact, "BATCH_ENTRIES", 20 * n_rows)  # batches of 20 levels
    split = ExactSolver(f).front(LEVELS)
    assert sizes == [20, 20, 20]
    assert split.batched >= LEVELS - 3  # at most each batch's tightest level alone
    assert np.array_equal(split.levels, whole.levels)
    assert _relative(split.objectives, whole.objectives) < 1e-9
    assert _relative(split.designs, whole.designs) < 1e-8
    monkeypatch.setattr(_exact, "BATCH_ENTRIES", 1)  # never fewer levels than MIN_BATCH
    sizes.clear()
    ExactSolver(f).front(LEVELS)
    assert sizes == [16, 16, 16, 12]


def test_the_levels_rooms_and_feasible_scaling_at_once_equal_one_level_at_a_time():
    f = _formulation("vmc_3axis", "60urad")
    solver = ExactSolver(f)
    levels = solver.levels(7)
    C = solver.limits_at(levels)
    for level, room in zip(levels, C, strict=True):
        np.testing.assert_array_equal(room, solver.limits(float(level)))
    assert np.all(C[:, solver.n_position :] == C[0, solver.n_position :])  # orientation
    rng = np.random.default_rng(3)
    lo, up, R = solver.lo, solver.up, solver.rows
    T = lo + rng.uniform(0.0, 1.0, (len(levels), len(lo))) * (up - lo)
    T[0] = lo  # a design meeting every row: left as it is
    scaled = _exact_batch._feasible(T, lo, R, C)
    for t, c, out in zip(T, C, scaled, strict=True):
        load, load_lo = R @ t / c, R @ lo / c  # the scaling of one design, by hand
        over = load > 1.0
        s = (
            1.0
            if not over.any()
            else min(1.0, max(0.0, np.min((1 - load_lo[over]) / (load[over] - load_lo[over]))))
        )
        np.testing.assert_allclose(out, lo + s * (t - lo), rtol=1e-13, atol=0)
        assert np.all(R @ out <= c * (1 + 1e-12))
    np.testing.assert_array_equal(scaled[0], lo)
    designs = solver.designs(T)
    for t, design in zip(T, designs, strict=True):
        np.testing.assert_array_equal(design, solver.design(t))
