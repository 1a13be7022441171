"""The mapping's parts against independent computations: row pruning, the active-set repair,
the exact solver (against SLSQP and finite differences), hypervolumes, NSGA-II's operators."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from urdf_accuracy import load_machine
from urdf_accuracy.mapping import NsgaSettings, ToleranceFormulation
from urdf_accuracy.mapping._exact import ExactSolver
from urdf_accuracy.mapping._hypervolume import curve_area, staircase_area
from urdf_accuracy.mapping._loosen import loosen_active, raise_tolerances
from urdf_accuracy.mapping._operators import crossover, crowding_distance, mutate, pareto_ranks
from urdf_accuracy.mapping._rows import prune
from urdf_accuracy.mapping._slsqp import solve_level_slsqp

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


@pytest.fixture(scope="module")
def head():
    machine = load_machine(ROBOTS / "head_table_5axis.urdf")
    return ToleranceFormulation.from_options(machine, {"poses": 12, "target": "20um"})


@pytest.fixture(scope="module")
def vmc_oriented():
    machine = load_machine(ROBOTS / "vmc_3axis.urdf")
    options = {"poses": 6, "target": "20um", "orientation_target": "60urad"}
    return ToleranceFormulation.from_options(machine, options)


def test_pruning_keeps_exactly_the_rows_no_other_row_dominates():
    rng = np.random.default_rng(3)
    rows = rng.random((120, 5)) ** 3
    rows = np.vstack([rows, rows[:10], rows[10:20] * 0.5])  # duplicates and dominated rows
    kept = prune(rows)
    distinct = np.unique(rows, axis=0)
    dominated = [
        any(np.all(other >= row) and np.any(other > row) for other in distinct) for row in distinct
    ]
    expected = {tuple(r) for r, d in zip(distinct, dominated, strict=True) if not d}
    assert {tuple(r) for r in rows[kept]} == expected
    T = rng.random((50, 5))
    assert np.array_equal((T @ rows[kept].T).max(axis=1), (T @ rows.T).max(axis=1))


def test_active_set_loosening_is_the_full_loosening(head):
    f = head
    rng = np.random.default_rng(0)
    T = rng.uniform(f.lower, f.search_upper, (40, len(f.lower)))
    rows = f.position_rows.matrix
    limits = np.broadcast_to(f.accuracy(T)[:, None], (len(T), len(rows)))
    orders = np.argsort(rng.random(T.shape), axis=1)
    full = raise_tolerances(T, rows, limits, orders, f.upper)
    # start from two rows only: every missed row is found and the designs redone
    active, loads, binding = loosen_active(T, rows, limits, orders, f.upper, np.array([0, 1]))
    assert np.allclose(active, full, rtol=1e-12, atol=1e-18)
    assert np.allclose(loads, active @ rows.T, rtol=1e-12)
    assert np.all(loads <= limits * (1 + 1e-12))
    assert set(binding) >= set(np.flatnonzero((loads >= 0.999 * limits).any(axis=0)))
    assert np.all(f.cost_model.cost(active) <= f.cost_model.cost(T))


@pytest.mark.parametrize("which", ["head", "vmc_oriented"])
def test_exact_solver_agrees_with_slsqp(which, request):
    f = request.getfixturevalue(which)
    solver = ExactSolver(f)
    low, high = float(f.accuracy(f.anchor())), f.loosest_level()
    for level in np.linspace(low, high, 6)[1:]:
        newton = solver.solve(float(level))
        reference = solve_level_slsqp(f, float(level))
        assert newton.method == "newton"
        assert f.accuracy(newton.design) <= level * (1 + 1e-9)
        if f.orientation_target is not None:
            assert f.orientation(newton.design) <= f.orientation_target * (1 + 1e-9)
        assert newton.cost == pytest.approx(float(f.cost_model.cost(reference)), rel=1e-7)
        assert newton.cost <= float(f.cost_model.cost(reference)) * (1 + 1e-9)


def test_the_exact_fronts_slope_is_the_derivative_of_its_cost(head):
    solver = ExactSolver(head)
    low, high = float(head.accuracy(head.anchor())), head.loosest_level()
    for level in (low + 0.4 * (high - low), low + 0.8 * (high - low)):
        h = 1e-4 * level
        slope = solver.solve(level).slope
        difference = (solver.solve(level + h).cost - solver.solve(level - h).cost) / (2 * h)
        assert slope < 0 and slope == pytest.approx(difference, rel=1e-4)


def test_staircase_area_is_pymoos_hypervolume():
    from pymoo.indicators.hv import HV

    rng = np.random.default_rng(1)
    F = rng.random((40, 2))
    assert staircase_area(F, np.ones(2)) == pytest.approx(HV(ref_point=np.ones(2))(F), rel=1e-12)


def test_curve_area_integrates_a_convex_front():
    # C(L) = exp(-3 L) on [0, 1], reference (1, 1): area = 1 - (1 - exp(-3)) / 3.
    L = np.linspace(0, 1, 21)
    C = np.exp(-3 * L)
    exact = 1 - (1 - math.exp(-3)) / 3
    assert curve_area(L, C, -3 * C, np.ones(2)) == pytest.approx(exact, rel=1e-6)
    trapezoid = curve_area(L, C, np.full_like(L, np.nan), np.ones(2))
    assert trapezoid < exact and trapezoid == pytest.approx(exact, rel=1e-3)
    # the staircase of the same 21 points is below the curve
    assert staircase_area(np.column_stack([C, L]), np.ones(2)) < exact


def test_pareto_ranks_against_brute_force():
    rng = np.random.default_rng(2)
    F = np.round(rng.random((80, 2)), 1)  # many ties and duplicates
    rank = pareto_ranks(F)
    remaining, r = set(range(len(F))), 0
    while remaining:
        front = {
            i
            for i in remaining
            if not any(np.all(F[j] <= F[i]) and np.any(F[j] < F[i]) for j in remaining)
        }
        assert {int(i) for i in np.flatnonzero(rank == r)} == front
        remaining -= front
        r += 1
    crowd = crowding_distance(F[rank == 0])
    assert np.isinf(crowd).sum() >= 2 and np.all(crowd >= 0)


def test_operators_stay_in_the_unit_box():
    rng = np.random.default_rng(4)
    settings = NsgaSettings(crossover_prob=1.0, mutation_prob=0.5)
    P1, P2 = rng.random((200, 7)), rng.random((200, 7))
    P1[:, 0] = P2[:, 0] = 0.0  # on a bound
    P2[:, 1] = P1[:, 1]  # equal parents: nothing to cross
    C1, C2 = crossover(np.stack([P1, P2]), settings, rng)
    M = mutate(C1, settings, rng)
    for X in (C1, C2, M):
        assert X.shape == P1.shape and np.all((X >= 0) & (X <= 1))
    assert np.array_equal(C1[:, :2], P1[:, :2]) and np.array_equal(C2[:, :2], P2[:, :2])
    # about half the variables cross (probability 1/2 each), a half of them mutate
    assert 0.35 < np.mean(C1[:, 2:] != P1[:, 2:]) < 0.65
    assert 0.35 < np.mean(M != C1) < 0.65
