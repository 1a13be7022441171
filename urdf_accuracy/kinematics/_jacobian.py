"""The error Jacobian: the first-order map from the error vector to the error twist.

The error of the tool relative to the workpiece is the displacement D, in workpiece
coordinates, with ``T_wt_actual = D * T_wt_nominal``, ``T_wt`` the tool placement in the
workpiece frame. Its twist ``log6(D) = (v, w)`` is ordered linear (m) then angular (rad).
To first order ``log6(D) = J(q) eps``, with eps the machine's error vector (shape (N,),
N = len(machine.parameters), 6n with only the error motions; see
:mod:`urdf_accuracy.error_model._parameters`) and J the 6 x N error Jacobian.

Unit j's error motion acts after its motion: ``oMj_actual = oMj * exp6(eps_j)``. On the
tool chain it moves the tool by ``exp6(Ad(wMj) eps_j)`` in workpiece coordinates, on the
workpiece chain it moves the workpiece, i.e. the tool by ``exp6(-Ad(wMj) eps_j)`` to first
order; on both it moves neither relative to the other. Hence ``J = [s_j Ad(wMj)]``, ``s_j``
in {1, -1, 0}.

The other groups of parameters (:class:`urdf_accuracy.ErrorParameter` ``.group``) have the
same form, ``s Ad(wMf) e_c`` times a scalar, with f the frame the error is expressed in:

* ``"location"``: f is the unit's frame before its motion, ``oM_parent * M_j`` (the exact
  model is ``M_j exp6(delta_j) X_j(q)``);
* ``"polynomial"``: f is the unit's frame after its motion and the scalar is ``u_j(q)**k``,
  the normalised position to the coefficient's degree;
* ``"assembly"``: f is the fixed joint's frame (child link frame), s the fixed joint's chain.

Measured error tables (:attr:`Machine.tables`) are data: the exact model adds their
interpolated values to the units' error motions at every pose, and
:func:`measured_error_twist` gives their first-order twist.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..error_model import normalized_position, unit_position
from ..machine import Machine, MetaActionUnit
from ._so3 import skew
from ._state import PoseState, pose_state

_COMPONENT = {"dx": 0, "dy": 1, "dz": 2, "da": 3, "db": 4, "dg": 5}


def measured_error_twist(
    machine: Machine, q: np.ndarray | Mapping[str, object] | None = None
) -> np.ndarray:
    """First-order twist of the measured error tables at a pose (zero without tables).

    Returns:
        ``(v, w)`` (m, rad) in workpiece coordinates, shape (6,):
        ``sum_j s_j Ad(wMj) t_j(s_j(q))``, t_j the unit's interpolated table.

    Raises:
        TableRangeError: A unit is outside its table's measured range.
    """
    state = pose_state(machine, q)
    model, data, q = machine.model, state.data, state.q
    workpiece = state.workpiece
    twist = np.zeros(6)
    for name, table in machine.tables.items():
        unit = machine.unit(name)
        sign = unit.sign
        values = table.at(unit_position(model, data, unit, q))
        if sign:
            twist += sign * workpiece.actInv(data.oMi[unit.joint_id]).action @ values
    return twist


def error_jacobian(
    machine: Machine, q: np.ndarray | Mapping[str, object] | None = None
) -> np.ndarray:
    """The error Jacobian J(q): ``log6(D) = J eps`` to first order.

    Computed analytically from the adjoints of the parameters' frames in the workpiece frame
    (see the module docstring for each group). With measured tables, ``log6(D)`` is
    ``J eps + measured_error_twist(q)`` to first order.

    Returns:
        Shape (6, len(machine.parameters)): rows ``(v, w)`` in workpiece coordinates (m, rad),
        columns the error parameters in vector order.
    """
    return jacobian_at(pose_state(machine, q))


def jacobian_at(state: PoseState) -> np.ndarray:
    """The error Jacobian at a pose's state; see :func:`error_jacobian`."""
    return assemble_jacobian(state.machine, _PoseFrames(state))[0]


class _PoseFrames:
    """The action matrices of one pose's frames in the workpiece frame, from Pinocchio's data.

    The one-pose source of :func:`assemble_jacobian` (the batched one is in
    :mod:`._vectorized`); every method returns a leading batch axis of length 1.
    """

    count = 1

    def __init__(self, state: PoseState):
        self.state = state
        self.workpiece = state.workpiece

    def after(self, joint_id: int) -> np.ndarray:
        """``Ad(wMj)`` of a joint after its motion, shape (1, 6, 6)."""
        return self.workpiece.actInv(self.state.data.oMi[joint_id]).action[None]

    def before(self, joint_id: int) -> np.ndarray:
        """``Ad(wM_parent M_j)`` of a joint before its motion, shape (1, 6, 6)."""
        model, data = self.state.machine.model, self.state.data
        pre = data.oMi[model.parents[joint_id]] * model.jointPlacements[joint_id]
        return self.workpiece.actInv(pre).action[None]

    def frame(self, frame_id: int) -> np.ndarray:
        """``Ad(wMf)`` of a Pinocchio frame, shape (1, 6, 6)."""
        return self.workpiece.actInv(self.state.data.oMf[frame_id]).action[None]

    def position(self, unit: MetaActionUnit) -> np.ndarray:
        """The unit's position (m or rad), shape (1,)."""
        model, state = self.state.machine.model, self.state
        return np.array([unit_position(model, state.data, unit, state.q)])


def assemble_jacobian(machine: Machine, frames) -> np.ndarray:
    """Error Jacobians of a batch of poses from their frames' adjoints, group by group.

    The one code path of the Jacobian's columns (see the module docstring for each group),
    for one pose (:func:`jacobian_at`) and for a batch
    (:func:`urdf_accuracy.kinematics.batch_jacobians`).

    Args:
        machine: The machine.
        frames: The poses' frames: ``count`` (P), ``after(joint_id)``, ``before(joint_id)``
            and ``frame(frame_id)`` (action matrices in the workpiece frame, shape
            (P, 6, 6)), ``position(unit)`` (m or rad, shape (P,)).

    Returns:
        Shape (P, 6, len(machine.parameters)), rows ``(v, w)`` in workpiece coordinates.
    """
    n = machine.n_units
    J = np.zeros((frames.count, 6, len(machine.parameters)))
    adjoints: dict[str, np.ndarray] = {}
    for unit in machine.units:
        if unit.sign:
            adjoints[unit.name] = unit.sign * frames.after(unit.joint_id)
            J[:, :, 6 * unit.index : 6 * unit.index + 6] = adjoints[unit.name]
    if len(machine.parameters) == 6 * n:
        return J
    before: dict[str, np.ndarray] = {}
    normalized: dict[str, np.ndarray] = {}
    fixed: dict[str, np.ndarray] = {}
    assembly = {a.name: a for a in machine.assembly_joints}
    for p in machine.parameters[6 * n :]:
        c = _COMPONENT[p.component]
        if p.group == "assembly":
            joint = assembly[p.unit]
            if joint.sign:
                if joint.name not in fixed:
                    fixed[joint.name] = joint.sign * frames.frame(joint.frame_id)
                J[:, :, p.index] = fixed[joint.name][:, :, c]
            continue
        unit = machine.unit(p.unit)
        if unit.name not in adjoints:
            continue
        if p.group == "location":
            if unit.name not in before:
                before[unit.name] = unit.sign * frames.before(unit.joint_id)
            J[:, :, p.index] = before[unit.name][:, :, c]
        else:  # polynomial
            if unit.name not in normalized:
                normalized[unit.name] = normalized_position(unit, frames.position(unit))
            J[:, :, p.index] = (
                adjoints[unit.name][:, :, c] * (normalized[unit.name] ** p.degree)[:, None]
            )
    return J


def tool_point_jacobian(J: np.ndarray, tool_position: np.ndarray) -> np.ndarray:
    """First-order map from errors to the tool point's position error, ``v + w x p``.

    Args:
        J: Error Jacobian(s), shape (..., 6, N).
        tool_position: Tool point in workpiece coordinates (m), shape (..., 3).

    Returns:
        Shape (..., 3, N), in workpiece coordinates (m).
    """
    # w x p = -p x w = -[p]x w
    return J[..., :3, :] - skew(tool_position) @ J[..., 3:, :]


def jacobian_and_tool_position(
    machine: Machine, q: np.ndarray | Mapping[str, object] | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """The error Jacobian (6, n) and the nominal tool point in workpiece coordinates (m, (3,)).

    One forward pass for both (``error_jacobian`` then ``tool_placement`` would take two).
    """
    state = pose_state(machine, q)
    return jacobian_at(state), state.tool_position
