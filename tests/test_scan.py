"""The scan over merged columns and the repair's active set at few rows, against brute force.

Brute force: every row's value in double (``T @ rows.T``), and the loosening against every
row (:func:`raise_tolerances` on all rows).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from urdf_accuracy import load_machine
from urdf_accuracy.mapping import ToleranceFormulation, _scan, _tolerance, map_accuracy
from urdf_accuracy.mapping._loosen import raise_tolerances
from urdf_accuracy.mapping._scan import RowScan, merged_columns

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def planted_rows(rng: np.random.Generator, n: int) -> tuple[np.ndarray, list[list[int]]]:
    """Rows with columns that are multiples of others (and rounding noise), their groups."""
    base = rng.random((n, 6)) ** 2
    base[rng.random(base.shape) < 0.15] = 0.0
    # columns 0..5 base; 6 = 2.5 x col 0, 7 = 0.3 x col 2 (+ noise where col 2 is zero),
    # 8 = col 0 + col 1 (a sum, not a multiple), 9 = zeros, 10 = 1e-3 x col 5
    noise = np.where(base[:, 2] == 0, 1e-17, 0.0)
    extra = [2.5 * base[:, 0], 0.3 * base[:, 2] + noise, base[:, 0] + base[:, 1],
             np.zeros(n), 1e-3 * base[:, 5]]  # fmt: skip
    rows = np.column_stack([base, *extra])
    groups = [[0, 6], [1], [2, 7], [3], [4], [5, 10], [8]]
    return rows, groups


def test_merged_columns_are_the_multiples():
    rows, groups = planted_rows(np.random.default_rng(1), 500)
    merge = merged_columns(rows)
    found = sorted(np.flatnonzero(merge[:, g]).tolist() for g in range(merge.shape[1]))
    assert found == sorted(groups)
    assert np.allclose(merge[6].sum(), 2.5) and np.allclose(merge[10].sum(), 1e-3)
    assert not merge[9].any()  # the zero column is in no group
    lead = np.argmax(merge != 0, axis=0)
    T = np.random.default_rng(2).uniform(0, 1e-5, (40, rows.shape[1]))
    merged = (T @ merge) @ rows[:, lead].T
    exact = T @ rows.T
    # within SAME_COLUMN x N of each design's maximum (the bound of the module docstring)
    slack = _scan.SAME_COLUMN * rows.shape[1] * exact.max(axis=1, keepdims=True)
    assert np.all(np.abs(merged - exact) <= slack + 1e-30)


@pytest.fixture
def small_direct(monkeypatch):
    """Beyond 64 rows through the single-precision product (as beyond 2048 by default)."""
    monkeypatch.setattr(_scan, "DIRECT_ROWS", 64)


def check_scan(scan: RowScan, rows: np.ndarray, T: np.ndarray, threshold: np.ndarray):
    values = T @ rows.T
    full = values.max(axis=1)
    worst, design, row = scan.scan(T, threshold)
    assert np.allclose(worst, full, rtol=1e-14, atol=0)
    assert np.array_equal(scan.worst(T), worst)
    above = values > threshold[:, None]
    counts = above.sum(axis=1)
    assert np.array_equal(np.bincount(design, minlength=len(T)), np.minimum(counts, _scan.FOUND))
    for p in range(len(T)):  # every row above, or the FOUND largest of them
        expected = np.flatnonzero(above[p])
        expected = expected[np.argsort(-values[p, expected])][: _scan.FOUND]
        assert set(row[design == p].tolist()) == set(expected.tolist())
    return worst, design, row


def test_scan_over_merged_columns_is_brute_force(small_direct, monkeypatch):
    rng = np.random.default_rng(3)
    rows, _ = planted_rows(rng, 3000)
    scan = RowScan(rows)
    assert scan.single.shape == (7, 3000)  # 11 columns, 7 in the product
    T = rng.uniform(1e-6, 5e-5, (90, rows.shape[1]))
    T[:5] = 0.0  # zero designs
    T[5:10] = rng.uniform(0.0, 1e-36, (5, rows.shape[1]))  # below single precision: in double
    T[10:15] *= 1e-9
    full = (T @ rows.T).max(axis=1)
    for spread in [(0.9, 0.99), (0.999, 1.0001), (1 + 1e-12, 1 + 1e-12)]:  # the last: none
        threshold = full * rng.uniform(*spread, len(T))
        worst, design, row = check_scan(scan, rows, T, threshold)
        monkeypatch.setattr(_scan, "CHUNK", 7 * len(rows))  # designs in chunks: the same
        again = scan.scan(T, threshold)
        assert np.allclose(again[0], worst, rtol=1e-14, atol=0)
        assert set(zip(*again[1:], strict=True)) == set(zip(design, row, strict=True))
        monkeypatch.undo()
        monkeypatch.setattr(_scan, "DIRECT_ROWS", 64)
    assert np.all(full[:5] == 0) and np.all(scan.worst(T[:5]) == 0)
    monkeypatch.setattr(_scan, "SAME_COLUMN", -1.0)  # no column merged: the same maxima
    unmerged = RowScan(rows)
    assert unmerged.single.shape == (10, 3000)
    assert np.allclose(unmerged.worst(T), scan.worst(T), rtol=1e-14, atol=0)


def test_scan_of_a_machine_is_brute_force(small_direct):
    machine = load_machine(ROBOTS / "table_table_5axis.urdf")
    f = ToleranceFormulation.from_options(machine, {"poses": 150, "target": "20um"})
    for rows in (f.position_rows.matrix, f.orientation_rows.matrix):
        scan = RowScan(rows)
        assert scan.single.shape[0] < rows.shape[1]  # location errors merged
        rng = np.random.default_rng(4)
        T = rng.uniform(f.lower, f.upper, (60, rows.shape[1]))
        full = (T @ rows.T).max(axis=1)
        check_scan(scan, rows, T, full * rng.uniform(0.97, 1.001, len(T)))


@pytest.mark.parametrize("orientation", [None, "60urad"])
def test_active_set_at_few_rows_is_the_full_loosening(orientation, monkeypatch):
    machine = load_machine(ROBOTS / "head_table_5axis.urdf")
    options = {"poses": 30, "target": "20um", "orientation_target": orientation}
    every = ToleranceFormulation.from_options(machine, options)  # every row, unchecked
    active = ToleranceFormulation.from_options(machine, options)  # an active set, checked
    P, W = every.position_rows.matrix, every.orientation_rows.matrix
    assert len(P) > _tolerance.ALL_ACTIVE  # an active set by default
    rng = np.random.default_rng(5)
    for generation in range(3):  # the active set carried from call to call
        T = rng.uniform(every.lower, every.search_upper, (40, len(every.lower)))
        monkeypatch.setattr(_tolerance, "ALL_ACTIVE", 10**6)
        full = every.repair(T, np.random.default_rng(generation))
        monkeypatch.setattr(_tolerance, "ALL_ACTIVE", 0)
        checked = active.repair(T, np.random.default_rng(generation))
        assert np.allclose(checked, full, rtol=1e-12, atol=1e-18)
        F, G = active.evaluate(checked)
        assert np.allclose(F[:, 1], (checked @ P.T).max(axis=1), rtol=1e-14, atol=0)
        if orientation is not None:
            target = active.orientation_target
            assert np.allclose(G[:, 1] + target, (checked @ W.T).max(axis=1), rtol=1e-14)
    # brute force: raise_tolerances against every row, the limits of the loosening
    orders = np.argsort(rng.random(T.shape), axis=1)
    rows = P if orientation is None else np.vstack([P, W])
    limits = [np.repeat((T @ P.T).max(axis=1)[:, None], len(P), axis=1)]
    if orientation is not None:
        worst = np.maximum((T @ W.T).max(axis=1), active.orientation_target)
        limits.append(np.repeat(worst[:, None], len(W), axis=1))
    expected = raise_tolerances(T, rows, np.hstack(limits), orders, active.upper)
    assert np.allclose(active._raise(T, orders), expected, rtol=1e-12, atol=1e-18)


def test_active_set_at_few_rows_gives_the_same_front(monkeypatch):
    machine = load_machine(ROBOTS / "hmc_4axis.urdf")
    options = {"poses": 40, "target": "20um"}
    runs = []
    for everyone in (10**6, 0):
        monkeypatch.setattr(_tolerance, "ALL_ACTIVE", everyone)
        f = ToleranceFormulation.from_options(machine, options)
        runs.append(map_accuracy(machine, f, pop=40, gen=30, seed=2, reference_levels=5))
    assert np.allclose(runs[0].pareto_set, runs[1].pareto_set, rtol=1e-12, atol=1e-18)
    assert runs[0].hypervolume_ratio == pytest.approx(runs[1].hypervolume_ratio, rel=1e-12)


def test_a_design_with_nan_has_a_nan_maximum_as_in_double(small_direct):
    """Not -inf (which reads as a design of perfect accuracy): the same as ``T @ rows.T``."""
    rows, _ = planted_rows(np.random.default_rng(5), 3000)
    T = np.random.default_rng(6).uniform(1e-6, 5e-5, (4, rows.shape[1]))
    T[1, 3] = np.nan
    worst, design, row = RowScan(rows).scan(T, np.full(len(T), 1e-3))
    np.testing.assert_array_equal(np.isnan(worst), [False, True, False, False])
    np.testing.assert_allclose(worst[[0, 2, 3]], (T[[0, 2, 3]] @ rows.T).max(axis=1), rtol=1e-14)
    assert len(design) == len(row) == 0  # no row above 1e-3 (and none for the NaN design)
