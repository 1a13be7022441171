"""Dense workspaces: exact row pruning, exact maxima over many rows, the checked repair.

Each against brute force: every pair of rows compared, every row evaluated in double.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from urdf_accuracy import load_machine
from urdf_accuracy.kinematics import pose_jacobians
from urdf_accuracy.machine import sample_poses
from urdf_accuracy.mapping import ToleranceFormulation, _rows, _scan, map_accuracy
from urdf_accuracy.mapping._loosen import loosen_checked, raise_tolerances
from urdf_accuracy.mapping._rows import prune
from urdf_accuracy.mapping._scan import RowScan

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def brute_force_kept(rows: np.ndarray) -> list[int]:
    """Rows no other row dominates (>= everywhere and different, or an earlier copy)."""
    index = np.arange(len(rows))
    kept = []
    for i, row in enumerate(rows):
        at_least = np.all(rows >= row, axis=1)
        differ = np.any(rows > row, axis=1) | (index < i)
        dominated = at_least & differ
        dominated[i] = False
        if not dominated.any():
            kept.append(i)
    return kept


def random_rows(rng: np.random.Generator, n: int, m: int) -> np.ndarray:
    rows = rng.random((n, m)) ** 3
    rows[rng.random(rows.shape) < 0.2] = 0.0  # zeros filter nothing
    rows[: n // 4] = np.round(rows[: n // 4], 1)  # ties in columns
    return np.vstack([rows, rows[:7], rows[7:15] * 0.6, rows[15:20] * 1.0])  # copies, dominated


@pytest.mark.parametrize("path", ["default", "bitsets only", "exact pairs only", "direct only"])
def test_pruning_is_brute_force_pairwise_dominance(path, monkeypatch):
    if path in ("bitsets only", "exact pairs only"):
        monkeypatch.setattr(_rows, "DIRECT", 0)  # never entry by entry without the bitsets
    if path == "direct only":
        monkeypatch.setattr(_rows, "DIRECT", 10**9)
    if path != "default":
        monkeypatch.setattr(_rows, "DENSE", 0)  # no comparison with the heaviest rows
        monkeypatch.setattr(_rows, "BLOCK", 37)
    if path == "exact pairs only":
        monkeypatch.setattr(_rows, "EXACT_PAIRS", 10**9)  # straight to the exact comparison
    rng = np.random.default_rng(11)
    for n, m in [(1, 3), (2, 1), (60, 1), (300, 4), (900, 6), (1500, 9)]:
        rows = random_rows(rng, n, m)
        kept = prune(rows)
        assert sorted(kept.tolist()) == brute_force_kept(rows)
        T = rng.random((200, m))
        assert np.array_equal((T @ rows[kept].T).max(axis=1), (T @ rows.T).max(axis=1))


@pytest.mark.parametrize(("name", "expected"), [("vmc_3axis", 3), ("head_table_5axis", None)])
def test_pruning_real_machines_keeps_the_rows_that_matter(name, expected):
    machine = load_machine(ROBOTS / f"{name}.urdf")
    Jp, _ = pose_jacobians(machine, sample_poses(machine, 400, 0, True))
    rows = np.abs(Jp).reshape(-1, Jp.shape[2])
    kept = prune(rows)
    assert sorted(kept.tolist()) == brute_force_kept(rows)
    if expected is not None:
        assert len(kept) == expected  # one row per workpiece axis
    rng = np.random.default_rng(2)
    T = rng.uniform(1e-6, 50e-6, (300, rows.shape[1]))
    assert np.array_equal((T @ rows[kept].T).max(axis=1), (T @ rows.T).max(axis=1))


@pytest.fixture(scope="module")
def head_rows():
    machine = load_machine(ROBOTS / "head_table_5axis.urdf")
    Jp, _ = pose_jacobians(machine, sample_poses(machine, 700, 1, True))
    rows = np.abs(Jp).reshape(-1, Jp.shape[2])
    return rows[prune(rows)]


def test_scan_is_the_double_maximum_and_finds_the_rows_above(head_rows, monkeypatch):
    rows = head_rows
    scan = RowScan(rows)
    rng = np.random.default_rng(5)
    T = rng.uniform(1e-6, 50e-6, (120, rows.shape[1]))
    T[:10] = rng.uniform(0.0, 1e-9, (10, rows.shape[1]))  # tiny designs
    values = T @ rows.T
    full = values.max(axis=1)
    assert np.allclose(scan.worst(T), full, rtol=1e-14, atol=0)
    threshold = full * rng.uniform(0.97, 1.01, len(T))
    worst, design, row = scan.scan(T, threshold)
    assert np.allclose(worst, full, rtol=1e-14, atol=0)
    assert np.all(values[design, row] > threshold[design])  # only rows above
    above = values > threshold[:, None]
    found = np.zeros_like(above)
    found[design, row] = True
    counts = above.sum(axis=1)
    few = counts <= _scan.FOUND
    assert np.array_equal(found[few], above[few])  # all of them where few
    assert np.all(found.sum(axis=1)[~few] >= _scan.FOUND)  # the largest ones otherwise
    monkeypatch.setattr(_scan, "CHUNK", 7 * len(rows))  # designs in chunks: the same
    assert np.array_equal(scan.worst(T), worst)
    monkeypatch.setattr(_scan, "DIRECT_ROWS", 10**6)  # every value in double: the same
    direct, design, row = scan.scan(T, threshold)
    assert np.allclose(direct, full, rtol=1e-14, atol=0)
    assert np.all(values[design, row] > threshold[design])
    assert len(design) == np.minimum(counts, _scan.FOUND).sum()


def test_checked_loosening_is_the_full_loosening(head_rows):
    # Entries of rounding noise (1e-17) would let a row at its limit block a step in one
    # method and not in the other, by nothing measurable: they are zero here.
    rows = np.where(head_rows > 1e-9 * head_rows.max(), head_rows, 0.0)
    rng = np.random.default_rng(4)
    upper = np.full(rows.shape[1], 50e-6)
    T = rng.uniform(1e-6, 20e-6, (60, rows.shape[1]))
    own = (T @ rows.T).max(axis=1)
    orders = np.argsort(rng.random(T.shape), axis=1)
    full = raise_tolerances(T, rows, np.broadcast_to(own[:, None], (60, len(rows))), orders, upper)
    # start from one row, the limits estimated on it only (below the worst cases)
    start = [np.array([0])]
    estimate = (T @ rows[:1].T)[:, 0]
    out, worst, binding = loosen_checked(T, [(RowScan(rows), estimate)], orders, upper, start)
    assert np.allclose(out, full, rtol=1e-12, atol=1e-18)
    assert np.allclose(worst[0], (out @ rows.T).max(axis=1), rtol=1e-14)
    assert np.all((out @ rows.T).max(axis=1) <= own * (1 + 1e-12))
    close = np.flatnonzero(((out @ rows.T) >= 0.999 * own[:, None]).any(axis=0))
    assert set(binding[0]) >= set(close)


@pytest.mark.parametrize("orientation", [None, "60urad"])
def test_a_design_judged_feasible_is_feasible_against_every_row(orientation, monkeypatch):
    # every worst case through the scan (as beyond 2048 rows), and a run of NSGA-II
    monkeypatch.setattr(_scan, "DIRECT_ROWS", 0)
    machine = load_machine(ROBOTS / "head_table_5axis.urdf")
    options = {"poses": 60, "target": "20um", "orientation_target": orientation}
    f = ToleranceFormulation.from_options(machine, options)
    result = map_accuracy(machine, f, pop=24, gen=12, seed=3, reference_levels=5)
    P, W = f.position_rows.matrix, f.orientation_rows.matrix
    front = result.pareto_set
    assert len(front)
    assert np.all((front @ P.T).max(axis=1) <= f.target * (1 + 1e-12))
    assert np.allclose(result.pareto_front[:, 1], (front @ P.T).max(axis=1), rtol=1e-12)
    if orientation is not None:
        assert np.all((front @ W.T).max(axis=1) <= f.orientation_target * (1 + 1e-12))
    # the repair's own figures are those of every row
    rng = np.random.default_rng(0)
    T = rng.uniform(f.lower, f.search_upper, (50, len(f.lower)))
    R = f.repair(T, rng)
    F, G = f.evaluate(R)
    assert np.allclose(F[:, 1], (R @ P.T).max(axis=1), rtol=1e-12)
    feasible = (G <= 0).all(axis=1)
    assert np.all((R[feasible] @ P.T).max(axis=1) <= f.target * (1 + 1e-12))
    if orientation is not None:
        assert np.allclose(G[:, 1], (R @ W.T).max(axis=1) - f.orientation_target, atol=1e-18)
    assert np.all(f.cost_model.cost(R) <= f.cost_model.cost(np.maximum(T, f.lower)) + 1e-12)
