"""Jacobians at many poses in one batch against Pinocchio pose by pose, and the configurations.

``pose_jacobians`` and ``error_jacobians`` take the batched forward kinematics of
``kinematics/_vectorized.py``; each is compared with ``jacobian_at`` of a Pinocchio forward
pass per pose (to 1e-12) on every bundled machine with every error group, the third-party
URDFs, a mimic joint on an oblique axis, a machine cut out of a file of several trees and
measured tables; the pose-by-pose fallback gives the same.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from _machines_helpers import ROBOTS, urdf
from conftest import load_shared, shared_urdfs
from test_jacobian_groups import MIMIC, _everything

import urdf_accuracy as ua
from urdf_accuracy.exceptions import QuantityError
from urdf_accuracy.kinematics import (
    _vectorized,
    configurations,
    error_jacobians,
    jacobian_at,
    pose_jacobians,
    pose_state,
    tool_point_jacobian,
)
from urdf_accuracy.machine import sample_poses

CELL = Path(__file__).resolve().parent / "data" / "three_root_cell.urdf"
BUNDLED = sorted(p.stem for p in ROBOTS.glob("*.urdf"))


def _per_pose(machine, poses):
    """The Jacobians the way they were computed before: one Pinocchio pass per pose."""
    Jp, Jw, J = [], [], []
    for pose in poses:
        state = pose_state(machine, pose)
        full = jacobian_at(state)
        J.append(full)
        Jp.append(tool_point_jacobian(full, state.tool_position))
        Jw.append(full[3:])
    return np.array(Jp), np.array(Jw), np.array(J)


def _check(machine, n=25, seed=0):
    poses = sample_poses(machine, n, seed, corners=True)
    Jp, Jw = pose_jacobians(machine, poses)
    Jp0, Jw0, J0 = _per_pose(machine, poses)
    assert Jp.shape == Jp0.shape == (len(poses), 3, len(machine.parameters))
    np.testing.assert_allclose(Jp, Jp0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(Jw, Jw0, rtol=0, atol=1e-12)
    np.testing.assert_allclose(error_jacobians(machine, poses), J0, rtol=0, atol=1e-12)
    assert np.abs(J0).max() > 0.1  # not all zero
    return Jp


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_machines_with_every_group(name):
    _check(ua.load_machine(urdf(name)))
    machine = _everything(urdf(name))
    assert {p.group for p in machine.parameters} >= {"location"}
    _check(machine, seed=1)
    assert _vectorized._plan(machine) is not None  # batched, not the fallback


@pytest.mark.parametrize("path", shared_urdfs(), ids=lambda p: p.name)
def test_third_party_urdfs(path):
    _check(load_shared(path))


def test_mimic_several_trees_and_measured_tables(tmp_path):
    mimic = tmp_path / "mimic.urdf"
    mimic.write_text(MIMIC)
    machine = ua.load_machine(
        mimic, location_errors=True, assembly_errors=True, motions={"J2": {"dx": 2, "dg": 1}}
    )
    _check(machine, seed=5)
    with pytest.warns(ua.exceptions.TreesLeftOutWarning):
        cell = ua.load_machine(CELL, location_errors=True, assembly_errors=True)
    _check(cell, seed=6)  # prismatic and continuous joints, the other trees left out
    measured = ua.load_machine(
        urdf("table_table_5axis"), sidecar=ROBOTS / "table_table_5axis_measured.accuracy.toml"
    )
    _check(measured, seed=7)


def test_fallback_pose_by_pose_gives_the_same(monkeypatch):
    machine = _everything(urdf("head_table_5axis"))
    poses = sample_poses(machine, 9, 2, corners=True)
    batched = pose_jacobians(machine, poses)
    monkeypatch.setitem(_vectorized._PLANS, machine, None)  # as for a joint the batch lacks
    slow = pose_jacobians(machine, poses)
    for a, b in zip(batched, slow, strict=True):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)


def test_batches_of_any_size(monkeypatch):
    machine = ua.load_machine(urdf("hmc_4axis"))
    poses = sample_poses(machine, 30, 3, corners=True)
    whole = pose_jacobians(machine, poses)
    monkeypatch.setattr(_vectorized, "CHUNK", 7)
    monkeypatch.setattr(ua.kinematics._poses, "CHUNK", 5)
    parts = pose_jacobians(machine, poses)
    for a, b in zip(whole, parts, strict=True):
        np.testing.assert_array_equal(a, b)
    empty = pose_jacobians(machine, [])
    assert empty[0].shape == empty[1].shape == (0, 3, len(machine.parameters))


def test_configurations_are_as_configuration_pose_by_pose():
    machine = ua.load_machine(urdf("head_table_5axis"))  # a continuous joint: (cos, sin)
    poses = sample_poses(machine, 40, 4, corners=True)
    one_by_one = np.array([machine.as_configuration(p) for p in poses])
    assert np.array_equal(configurations(machine, poses), one_by_one)
    name = machine.settable_joints[0]
    mixed = [
        {name: "100mm"},
        None,
        one_by_one[3],
        {name: 0},  # an int
        {name: np.float64(0.1)},
        {},
    ]
    expected = np.array([machine.as_configuration(p) for p in mixed])
    assert np.array_equal(configurations(machine, mixed), expected)
    assert configurations(machine, []).shape == (0, machine.model.nq)


@pytest.mark.parametrize(
    "bad", [{"X": 99.0}, {"X": float("nan")}, {"X": True}, {"nope": 0.0}, {"X": "5deg"}]
)
def test_bad_pose_the_same_error_as_one_pose(bad):
    machine = ua.load_machine(urdf("vmc_3axis"))
    poses = [{"X": 0.0}, bad]
    with pytest.raises(ua.exceptions.UrdfAccuracyError) as one:
        machine.as_configuration(bad)
    with pytest.raises(type(one.value)) as many:
        configurations(machine, poses)
    assert str(many.value) == str(one.value)
    assert "\n" not in str(many.value)
    if bad == {"X": 99.0}:
        assert isinstance(many.value, QuantityError)


def test_tolerance_worst_cases_the_same_as_with_per_pose_jacobians(monkeypatch):
    """The formulation's worst cases are those of per-pose Jacobians (to rounding).

    The kept rows may differ where Pinocchio leaves a rounding residue (5e-17) that the
    batch computes as an exact zero, or the other way round: such a row is not dominated
    by the others, but it never changes a maximum by more than the residue.
    """
    from urdf_accuracy.mapping import ToleranceFormulation, _tolerance

    machine = ua.load_machine(urdf("head_table_5axis"))
    options = {"poses": 60, "target": "20um", "orientation_target": "40arcsec"}
    new = ToleranceFormulation.from_options(machine, options)
    monkeypatch.setattr(_tolerance, "pose_jacobians", lambda m, p: _per_pose(m, p)[:2])
    old = ToleranceFormulation.from_options(machine, options)
    T = np.random.default_rng(8).uniform(1e-6, 1e-4, (500, len(machine.parameters)))
    np.testing.assert_allclose(new.accuracy(T), old.accuracy(T), rtol=1e-12)
    np.testing.assert_allclose(new.orientation(T), old.orientation(T), rtol=1e-12)


def test_rounding_residues_are_zeros_whichever_path():
    """A rotation about the tool point moves it by nothing: an exact zero on both paths."""
    machine = ua.load_machine(urdf("head_table_5axis"))
    poses = sample_poses(machine, 30, 9, corners=True)
    Jp, _ = pose_jacobians(machine, poses)
    raw, _, _ = _per_pose(machine, poses)
    assert 0 < np.abs(raw[(raw != 0) & (Jp == 0)]).max() < 1e-14  # Pinocchio leaves residues
    held = [p.index for p in machine.parameters if p.unit == "tool_holder" and p.kind == "angle"]
    assert held and not Jp[:, :, held].any()
    assert np.array_equal(Jp == 0, (np.abs(raw) < 1e-14) | (raw == 0))


def test_first_copies_against_a_dictionary():
    from urdf_accuracy.mapping._rows import first_copies, prune

    rng = np.random.default_rng(12)
    rows = np.round(rng.random((500, 4)), 1)
    rows[::7] = -0.0 * rows[::7]  # -0.0 is a copy of 0.0
    seen: dict[tuple, int] = {}
    for i, row in enumerate(rows + 0.0):
        seen.setdefault(tuple(row), i)
    assert first_copies(rows).tolist() == sorted(seen.values())
    one = np.tile([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]], (3000, 1))  # one sum, thousands of copies
    assert sorted(prune(one).tolist()) == [0, 1]


@pytest.mark.parametrize("name", ["head_table_5axis", "pallet_changer"])
def test_random_positions_are_one_draw_a_value(name):
    """The batched draw gives the numbers of one ``rng.uniform`` call per value, in order."""
    machine = ua.load_machine(urdf(name))
    rng = np.random.default_rng(13)
    expected = []
    for _ in range(50):
        pose = {}
        for unit in machine.units:
            if unit.mimic is None:
                bounded = unit.lower is not None and unit.upper is not None
                low, high = (unit.lower, unit.upper) if bounded else (-np.pi, np.pi)
                pose[unit.name] = float(rng.uniform(low, high))
        expected.append(pose)
    assert machine.random_positions(np.random.default_rng(13), 50) == expected
    assert machine.random_positions(np.random.default_rng(13), 0) == []
