"""Error Jacobians and exact tool deviations at many poses at once, in numpy.

Pinocchio runs one pose a call; measurement plans search tens of thousands of candidate poses
and identifications fit ten thousand measured ones, so the forward kinematics is done here for
a whole batch: every movable joint of the machines read here has one degree of freedom, and its
placement in its parent is ``M_j X0_j exp6(T_j s)``, s its unit's master position (a mimic
joint follows its master affinely). ``X0_j`` and the twist ``T_j`` are read once per machine
from two of Pinocchio's own forward passes, and the batch is checked against Pinocchio at
seeded configurations; a machine where it does not agree (a joint of another kind) takes the
pose-by-pose path, with the same results.

The Jacobian's columns follow :func:`urdf_accuracy.kinematics.jacobian_at` group by group, and
the exact deviations follow :mod:`._batch` (the product of the sites' small displacements),
with the pose as the batch axis instead of the error sample.
"""

from __future__ import annotations

import weakref
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from .._chain import CHAIN_SIGN
from ..machine import Machine, MetaActionUnit
from ._batch import Site, _inverse_batch, chain_displacements, exp6_batch
from ._jacobian import assemble_jacobian, jacobian_at
from ._so3 import skew
from ._state import pose_state

#: Poses per array operation (bounds the temporaries: (chunk, 6, n) floats).
CHUNK = 4096


@dataclass(frozen=True)
class _Joint:
    parent: int
    offset: np.ndarray  # M_j X0_j, (4, 4)
    twist: np.ndarray  # T_j, (6,)
    q_index: int
    two: bool  # continuous joint: (cos, sin) in q


_PLANS: weakref.WeakKeyDictionary[Machine, tuple[_Joint, ...] | None] = weakref.WeakKeyDictionary()


def _homogeneous(placement: pin.SE3) -> np.ndarray:
    return np.asarray(placement.homogeneous)


def _master_value(q: np.ndarray, joint: pin.JointModel) -> float:
    if joint.nq == 2:
        return float(np.arctan2(q[joint.idx_q + 1], q[joint.idx_q]))
    return float(q[joint.idx_q])


def _build(machine: Machine) -> tuple[_Joint, ...] | None:
    model = machine.model
    by_joint = {u.joint_id: u for u in machine.units}
    joints = []
    for j in range(1, model.njoints):
        unit = by_joint.get(j)
        if unit is None:
            return None
        master = model.joints[model.getJointId(unit.mimic) if unit.mimic else j]
        if master.nq not in (1, 2) or master.nv != 1:
            return None
        q0, q1 = pin.neutral(model), pin.neutral(model)
        if master.nq == 2:
            q1[master.idx_q : master.idx_q + 2] = (np.cos(1.0), np.sin(1.0))
        else:
            q1[master.idx_q] = 1.0
        data0, data1 = model.createData(), model.createData()
        pin.forwardKinematics(model, data0, q0)
        pin.forwardKinematics(model, data1, q1)
        placement = model.jointPlacements[j]
        x0 = placement.actInv(data0.liMi[j])
        x1 = placement.actInv(data1.liMi[j])
        twist = np.asarray(pin.log6(x0.actInv(x1)).vector)
        joints.append(
            _Joint(
                parent=int(model.parents[j]),
                offset=_homogeneous(placement * x0),
                twist=twist,
                q_index=int(master.idx_q),
                two=master.nq == 2,
            )
        )
    plan = tuple(joints)
    if not _agrees(machine, plan):
        return None
    return plan


def _plan(machine: Machine) -> tuple[_Joint, ...] | None:
    if machine not in _PLANS:
        _PLANS[machine] = _build(machine)
    return _PLANS[machine]


def _joint_placements(plan: tuple[_Joint, ...], Q: np.ndarray) -> list[np.ndarray]:
    """``oMi`` of every joint (index 0 the universe), each shape (P, 4, 4)."""
    P = Q.shape[0]
    out = [np.broadcast_to(np.eye(4), (P, 4, 4))]
    for joint in plan:
        if joint.two:
            s = np.arctan2(Q[:, joint.q_index + 1], Q[:, joint.q_index])
        else:
            s = Q[:, joint.q_index]
        local = joint.offset @ exp6_batch(s[:, None] * joint.twist)
        out.append(out[joint.parent] @ local)
    return out


def _frame(machine: Machine, oMi: list[np.ndarray], frame_id: int) -> np.ndarray:
    frame = machine.model.frames[frame_id]
    return oMi[frame.parentJoint] @ _homogeneous(frame.placement)


def _agrees(machine: Machine, plan: tuple[_Joint, ...]) -> bool:
    rng = np.random.default_rng(0)
    Q = np.array([machine.configuration(p) for p in machine.random_positions(rng, 3)])
    oMi = _joint_placements(plan, Q)
    data = machine.model.createData()
    for i, q in enumerate(Q):
        pin.framesForwardKinematics(machine.model, data, q)
        for j in range(1, machine.model.njoints):
            if not np.allclose(oMi[j][i], data.oMi[j].homogeneous, rtol=0, atol=1e-12):
                return False
    return True


def _adjoint(T: np.ndarray) -> np.ndarray:
    """Pinocchio's action matrices ``[[R, [p]x R], [0, R]]`` of placements (P, 4, 4)."""
    R, p = T[:, :3, :3], T[:, :3, 3]
    out = np.zeros((T.shape[0], 6, 6))
    out[:, :3, :3] = R
    out[:, 3:, 3:] = R
    out[:, :3, 3:] = skew(p) @ R
    return out


def _positions(machine: Machine, Q: np.ndarray, unit) -> np.ndarray:
    """A unit's position (m or rad) at every configuration, shape (P,)."""
    model = machine.model
    joint = model.joints[unit.joint_id]
    if unit.mimic is None:
        return (
            np.arctan2(Q[:, joint.idx_q + 1], Q[:, joint.idx_q])
            if joint.nq == 2
            else Q[:, joint.idx_q]
        )
    mimic = joint.extract()
    master = model.joints[model.getJointId(unit.mimic)]
    value = (
        np.arctan2(Q[:, master.idx_q + 1], Q[:, master.idx_q])
        if master.nq == 2
        else Q[:, master.idx_q]
    )
    return float(mimic.scaling) * value + float(mimic.offset)


def batch_jacobians(machine: Machine, configurations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Error Jacobians and nominal tool points at many configurations.

    Args:
        machine: The machine.
        configurations: Configuration vectors, shape (P, nq).

    Returns:
        ``(J, p)``: the error Jacobians (see :func:`urdf_accuracy.error_jacobian`), shape
        (P, 6, len(machine.parameters)), rows ``(v, w)`` in workpiece coordinates; the nominal
        tool points in workpiece coordinates (m), shape (P, 3).
    """
    Q = np.atleast_2d(np.asarray(configurations, dtype=float))
    P, n = Q.shape[0], len(machine.parameters)
    J = np.zeros((P, 6, n))
    points = np.zeros((P, 3))
    plan = _plan(machine)
    if plan is None:  # pose by pose with Pinocchio
        data = machine.model.createData()
        for i, q in enumerate(Q):
            state = pose_state(machine, q, data)
            J[i], points[i] = jacobian_at(state), state.tool_position
        return J, points
    for start in range(0, P, CHUNK):
        part = slice(start, start + CHUNK)
        J[part], points[part] = _chunk(machine, plan, Q[part])
    return J, points


class _BatchFrames:
    """The action matrices of a batch of poses' frames in the workpiece frame, in numpy.

    The batched source of :func:`urdf_accuracy.kinematics.assemble_jacobian`.
    """

    def __init__(self, machine: Machine, plan: tuple[_Joint, ...], Q: np.ndarray):
        self.machine, self.Q, self.count = machine, Q, Q.shape[0]
        self.oMi = _joint_placements(plan, Q)
        self.w_inv = _inverse_batch(_frame(machine, self.oMi, machine.workpiece_frame_id))

    def after(self, joint_id: int) -> np.ndarray:
        """``Ad(wMj)`` of a joint after its motion, shape (P, 6, 6)."""
        return _adjoint(self.w_inv @ self.oMi[joint_id])

    def before(self, joint_id: int) -> np.ndarray:
        """``Ad(wM_parent M_j)`` of a joint before its motion, shape (P, 6, 6)."""
        model = self.machine.model
        pre = self.oMi[model.parents[joint_id]] @ _homogeneous(model.jointPlacements[joint_id])
        return _adjoint(self.w_inv @ pre)

    def frame(self, frame_id: int) -> np.ndarray:
        """``Ad(wMf)`` of a Pinocchio frame, shape (P, 6, 6)."""
        return _adjoint(self.w_inv @ _frame(self.machine, self.oMi, frame_id))

    def position(self, unit: MetaActionUnit) -> np.ndarray:
        """The unit's position (m or rad) at every pose, shape (P,)."""
        return _positions(self.machine, self.Q, unit)

    def tool_points(self) -> np.ndarray:
        """The nominal tool points in workpiece coordinates (m), shape (P, 3)."""
        tool = self.w_inv @ _frame(self.machine, self.oMi, self.machine.tool_frame_id)
        return tool[:, :3, 3].copy()


def _chunk(
    machine: Machine, plan: tuple[_Joint, ...], Q: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    frames = _BatchFrames(machine, plan, Q)
    return assemble_jacobian(machine, frames), frames.tool_points()


def batch_known_motions(machine: Machine, configurations: np.ndarray) -> dict[str, np.ndarray]:
    """The measured tables' error motions at many configurations: ``{unit: (P, 6)}`` (SI).

    Raises:
        TableRangeError: A unit is outside its table's measured range.
    """
    Q = np.atleast_2d(np.asarray(configurations, dtype=float))
    return {
        name: np.array([table.at(s) for s in _positions(machine, Q, machine.unit(name))])
        for name, table in machine.tables.items()
    }


def batch_deviations(
    machine: Machine,
    errors: np.ndarray,
    jacobian: np.ndarray,
    tool_points: np.ndarray,
    known: Mapping[str, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Exact tool deviations of one error vector at many poses.

    Args:
        machine: The machine.
        errors: The error vector (SI), shape (n,).
        jacobian: The error Jacobians at the poses, shape (P, 6, n) (:func:`batch_jacobians`).
        tool_points: The nominal tool points in workpiece coordinates (m), shape (P, 3).
        known: ``{unit: (P, 6)}`` error motions known at the poses (measured tables, see
            :func:`batch_known_motions`); None: none.

    Returns:
        The tool point's deviation in workpiece coordinates (m), shape (P, 3), and the
        orientation deviation, the rotation vector of ``R_actual R_nominal^T`` (rad), (P, 3).
    """
    eps = np.asarray(errors, dtype=float)
    P = jacobian.shape[0]

    def twist(site: Site) -> np.ndarray:
        sign = CHAIN_SIGN[site.chain]
        xi = sign * (jacobian[:, :, site.columns] @ eps[site.columns])
        if known and site.unit in known:
            block = 6 * machine.unit(site.unit).index
            xi = xi + sign * np.einsum(
                "pij,pj->pi", jacobian[:, :, block : block + 6], known[site.unit]
            )
        return xi

    D = chain_displacements(machine, twist, P)
    R = D[:, :3, :3]
    p = np.asarray(tool_points, dtype=float)
    position = np.einsum("pij,pj->pi", R, p) + D[:, :3, 3] - p
    return position, log3_batch(R)


def log3_batch(R: np.ndarray) -> np.ndarray:
    """Rotation vectors of rotation matrices (P, 3, 3) -> (P, 3) (rad), angles below pi."""
    axis = 0.5 * np.stack(
        [R[:, 2, 1] - R[:, 1, 2], R[:, 0, 2] - R[:, 2, 0], R[:, 1, 0] - R[:, 0, 1]], 1
    )
    sine = np.linalg.norm(axis, axis=1)
    cosine = 0.5 * (np.trace(R, axis1=1, axis2=2) - 1.0)
    angle = np.arctan2(sine, cosine)
    small = sine < 1e-8
    factor = np.where(small, 1.0 + angle**2 / 6.0, angle / np.where(small, 1.0, sine))
    return axis * factor[:, None]
