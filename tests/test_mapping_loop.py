"""The optimiser's loop against brute force: the loosening's kernel, tournaments, survival
and offspring."""

from __future__ import annotations

import numpy as np
import pytest
from _loosen_reference import raise_one_by_one

from urdf_accuracy.mapping import NsgaSettings
from urdf_accuracy.mapping._loosen import raise_tolerances
from urdf_accuracy.mapping._operators import (
    INFEASIBLE_RANK,
    crowding_distance,
    offspring,
    survival,
    tournament,
)


@pytest.mark.parametrize("n_rows", [0, 1, 4, 17, 40, 120])
def test_raise_tolerances_is_the_loosening_one_row_at_a_time(n_rows):
    rng = np.random.default_rng(n_rows)
    n, pop = 7, 30
    rows = rng.random((n_rows, n)) ** 2
    rows[rng.random(rows.shape) < 0.3] = 0.0  # tolerances a row does not load
    rows[rng.random(rows.shape) < 0.05] = 1e-18  # and rounding noise
    upper = rng.uniform(0.5, 2.0, n)
    T = rng.uniform(0.0, 0.3, (pop, n))
    limits = (T @ rows.T) * rng.uniform(0.9, 1.6, (pop, n_rows))  # some rows over their limit
    limits[:, : min(2, n_rows)] = (T @ rows.T)[:, : min(2, n_rows)]  # some exactly at it
    orders = np.argsort(rng.random((pop, n)), axis=1)[:, :5]  # two tolerances not raised
    expected = raise_one_by_one(T, rows, limits, orders, upper)
    got = raise_tolerances(T, rows, limits, orders, upper)
    assert np.array_equal(got, expected)
    untouched = np.ones((pop, n), bool)
    untouched[np.arange(pop)[:, None], orders] = False
    assert np.array_equal(got[untouched], T[untouched])
    # limits and orders as the repair passes them: read-only broadcasts
    own = np.broadcast_to((T @ rows.T).max(axis=1, initial=0.0)[:, None], (pop, n_rows))
    same = np.broadcast_to(np.arange(n), (pop, n))
    assert np.array_equal(raise_tolerances(T, rows, own, same, upper),
                          raise_one_by_one(T, rows, own, same, upper))  # fmt: skip


def test_raise_tolerances_with_a_tolerance_listed_twice():
    rng = np.random.default_rng(7)
    rows = rng.random((9, 4))
    T = rng.uniform(0.0, 0.2, (12, 4))
    limits = (T @ rows.T) * rng.uniform(1.0, 1.5, (12, 9))
    orders = rng.integers(0, 4, (12, 6))  # repeats: a tolerance raised again after others
    upper = np.full(4, 3.0)
    expected = raise_one_by_one(T, rows, limits, orders, upper)
    assert np.array_equal(raise_tolerances(T, rows, limits, orders, upper), expected)


def _dominates(f, g):
    return bool(np.all(f <= g) and np.any(f < g))


def test_tournament_against_each_pair_judged_by_hand():
    rng = np.random.default_rng(11)
    F = np.round(rng.random((30, 2)), 1)  # ties in each objective and equal points
    CV = np.where(rng.random(30) < 0.3, np.round(rng.random(30), 1), 0.0)
    crowd = np.round(rng.random(30), 1)
    crowd[:3] = np.inf
    won = tournament(F, CV, crowd, 500, np.random.default_rng(4))
    draws = np.random.default_rng(4)  # the same draws: two parents and a coin per match
    a, b = draws.integers(0, 30, 500), draws.integers(0, 30, 500)
    coin = draws.random(500) < 0.5
    for i in range(500):
        x, y = a[i], b[i]
        if CV[x] > 0 or CV[y] > 0:
            best = x if CV[x] < CV[y] else y if CV[y] < CV[x] else None
        elif _dominates(F[x], F[y]) or _dominates(F[y], F[x]):
            best = x if _dominates(F[x], F[y]) else y
        else:
            best = x if crowd[x] > crowd[y] else y if crowd[y] > crowd[x] else None
        assert won[i] == (best if best is not None else (x if coin[i] else y))


def test_survival_against_brute_force_fronts():
    # crowding_distance is pymoo's on distinct points (tests/test_mapping_pymoo.py); here
    # equal points too, which it keeps as points (pymoo's filters them out)
    rng = np.random.default_rng(8)
    for trial in range(6):
        F = np.round(rng.random((80, 2)), 2)
        CV = np.where(rng.random(80) < 0.25, rng.random(80), 0.0)
        pop = 30 + 5 * trial
        kept, rank, crowd = survival(F, CV, pop)
        assert len(kept) == pop and len(set(kept.tolist())) == pop
        # brute-force fronts of the feasible designs
        left, fronts = set(np.flatnonzero(CV <= 0).tolist()), []
        while left:
            front = {i for i in left if not any(_dominates(F[j], F[i]) for j in left)}
            fronts.append(sorted(front))
            left -= front
        count = 0
        for r, front in enumerate(fronts):
            mine = kept[rank == r]
            if count + len(front) <= pop:  # whole: every member, pymoo's crowding
                assert sorted(mine.tolist()) == front
                expected = crowding_distance(F[mine])
                np.testing.assert_allclose(crowd[rank == r], expected, rtol=1e-12)
            else:  # cut: the most crowded of the front, their crowding among themselves
                whole = crowding_distance(F[front])
                chosen = np.isin(front, mine)
                assert whole[chosen].min() >= whole[~chosen].max()
                assert len(mine) == pop - count
                expected = crowding_distance(F[mine])
                np.testing.assert_allclose(crowd[rank == r], expected, rtol=1e-12)
            count += len(mine)
            if count >= pop:
                break
        infeasible = kept[rank == INFEASIBLE_RANK]
        assert count + len(infeasible) == pop
        others = np.setdiff1d(np.flatnonzero(CV > 0), infeasible)
        assert not len(infeasible) or not len(others) or CV[infeasible].max() <= CV[others].min()


def test_offspring_are_distinct_new_designs(monkeypatch):
    from urdf_accuracy.mapping import _operators

    rng = np.random.default_rng(2)
    settings = NsgaSettings(pop=200)
    U = rng.random((200, 16))
    U[100:] = U[:100]  # equal parents: matings that neither cross nor mutate copy them
    F = rng.random((200, 2))
    calls = []
    crossover = _operators.crossover
    monkeypatch.setattr(_operators, "crossover", lambda *a: calls.append(1) or crossover(*a))
    children = offspring(U, F, np.zeros(200), np.ones(200), settings, rng, 16)
    assert children.shape == (200, 16) and np.all((children >= 0) & (children <= 1))
    keys = {c.tobytes() for c in np.round(np.vstack([U, children]), 14) + 0.0}
    assert len(keys) == 100 + 200  # no child repeats a parent or another child
    assert 1 <= len(calls) <= 3
    # nothing new to breed (no crossover, no mutation): every round fails, parents mutated
    frozen = NsgaSettings(pop=20, crossover_prob=0.0, mutation_prob=0.0)
    calls.clear()
    same = offspring(U[:20], F[:20], np.zeros(20), np.ones(20), frozen, rng, 16)
    assert same.shape == (20, 16) and len(calls) == 3


def test_offspring_breed_spares_in_one_round(monkeypatch):
    from urdf_accuracy.mapping import _operators

    settings = NsgaSettings(pop=200)
    calls, mated = [], []
    crossover = _operators.crossover

    def counted(P, *a):
        calls.append(1)
        mated.append(P.shape[1])
        return crossover(P, *a)

    monkeypatch.setattr(_operators, "crossover", counted)
    rng = np.random.default_rng(3)
    for _ in range(20):  # distinct parents: the ~2 % of children that copy one are covered
        U, F = rng.random((200, 16)), rng.random((200, 2))
        calls.clear()
        children = offspring(U, F, np.zeros(200), np.ones(200), settings, rng, 16)
        assert len(children) == 200 and len(calls) == 1
    assert mated[-1] == (200 + _operators.spare(200)) // 2 == 110  # a tenth more children
    assert _operators.spare(16) == 2 and _operators.spare(1) == 2


def test_fresh_designs_against_a_set_of_byte_keys():
    from urdf_accuracy.mapping._operators import _fresh

    rng = np.random.default_rng(9)
    known = np.round(rng.random((40, 3)), 1)
    new = np.vstack([known[:5], np.round(rng.random((30, 3)), 1), -0.0 * known[:1]])
    new[-2] = new[-3] + 1e-16  # equal once rounded to 1e-14
    new = np.vstack([new, np.zeros((1, 3))])  # 0 and -0 are one design
    seen = {(np.round(k, 14) + 0.0).tobytes() for k in known}
    expected = []
    for row in new:
        key = (np.round(row, 14) + 0.0).tobytes()
        expected.append(key not in seen)
        seen.add(key)
    assert np.array_equal(_fresh(known, new), expected)
    assert not all(expected) and any(expected)
