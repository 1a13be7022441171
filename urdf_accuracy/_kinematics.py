"""Nominal and perturbed placements, the exact error twist and the error Jacobian.

The error of the tool relative to the workpiece is the displacement D, in workpiece
coordinates, with ``T_wt_actual = D * T_wt_nominal``, ``T_wt`` the tool placement in the
workpiece frame. Its twist ``log6(D) = (v, w)`` is ordered linear (m) then angular (rad).
To first order ``log6(D) = J(q) eps``, with eps the machine's error vector (shape (6n,),
see :mod:`urdf_accuracy._parameters`) and J the 6 x 6n error Jacobian.

Unit j's error acts after its motion: ``oMj_actual = oMj * exp6(eps_j)``. On the tool chain
it moves the tool by ``exp6(Ad(wMj) eps_j)`` in workpiece coordinates, on the workpiece
chain it moves the workpiece, i.e. the tool by ``exp6(-Ad(wMj) eps_j)`` to first order; on
both it moves neither relative to the other. Hence ``J = [s_j Ad(wMj)]``, ``s_j`` in {1, -1, 0}.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin

from ._machine import Machine

_SIGN = {"tool": 1.0, "workpiece": -1.0, "common": 0.0, "none": 0.0}


def _q(machine: Machine, q: np.ndarray | Mapping[str, object] | None) -> np.ndarray:
    if q is None or isinstance(q, Mapping):
        return machine.configuration(q)
    q = np.asarray(q, dtype=float)
    if q.shape != (machine.model.nq,):
        raise ValueError(f"a configuration vector has shape ({machine.model.nq},), got {q.shape}")
    return q


def tool_placement(machine: Machine, q: np.ndarray | Mapping[str, object] | None = None) -> pin.SE3:
    """Nominal placement of the tool frame in the workpiece frame, ``T_wt(q)``.

    Args:
        machine: The machine.
        q: A configuration vector (shape (nq,)), or ``{joint: position}`` (see
            :meth:`Machine.positions`), or None for the home position.
    """
    model, data = machine.model, machine._data
    pin.framesForwardKinematics(model, data, _q(machine, q))
    return data.oMf[machine.workpiece_frame_id].actInv(data.oMf[machine.tool_frame_id])


def perturbed_tool_placement(
    machine: Machine, errors: np.ndarray, q: np.ndarray | Mapping[str, object] | None = None
) -> pin.SE3:
    """Exact placement of the tool in the workpiece frame with the units' errors applied.

    Each unit's joint placement in a copy of the Pinocchio model is replaced by
    ``M_j X_j(q) exp6(eps_j) X_j(q)^-1``, which at q equals ``M_j X_j(q) exp6(eps_j)`` after
    the motion ``X_j(q)``; the machine's own model is left as it is.

    Args:
        machine: The machine.
        errors: Error vector, shape (6n,), SI.
        q: As in :func:`tool_placement`.
    """
    q = _q(machine, q)
    eps = np.asarray(errors, dtype=float).reshape(machine.n_units, 6)
    model = machine.model
    nominal = machine._data
    pin.forwardKinematics(model, nominal, q)
    perturbed = pin.Model(model)
    for unit, e in zip(machine.units, eps, strict=True):
        if not np.any(e):
            continue
        j = unit.joint_id
        placement = model.jointPlacements[j]
        motion = placement.actInv(nominal.liMi[j])  # X_j(q)
        perturbed.jointPlacements[j] = placement * motion * pin.exp6(e) * motion.inverse()
    data = perturbed.createData()
    pin.framesForwardKinematics(perturbed, data, q)
    return data.oMf[machine.workpiece_frame_id].actInv(data.oMf[machine.tool_frame_id])


def error_twist(
    machine: Machine, errors: np.ndarray, q: np.ndarray | Mapping[str, object] | None = None
) -> np.ndarray:
    """Exact error twist ``log6(D)`` of the tool relative to the workpiece.

    Returns:
        ``(v, w)``, linear (m) then angular (rad), in workpiece coordinates, shape (6,).
    """
    q = _q(machine, q)
    nominal = tool_placement(machine, q)
    actual = perturbed_tool_placement(machine, errors, q)
    return np.asarray(pin.log6(actual * nominal.inverse()).vector).copy()


def error_jacobian(
    machine: Machine, q: np.ndarray | Mapping[str, object] | None = None
) -> np.ndarray:
    """The error Jacobian J(q): ``log6(D) = J eps`` to first order.

    Computed analytically from the adjoints of the unit frames in the workpiece frame.

    Returns:
        Shape (6, 6n): rows ``(v, w)`` in workpiece coordinates (m, rad), columns the error
        parameters in vector order.
    """
    model, data = machine.model, machine._data
    pin.framesForwardKinematics(model, data, _q(machine, q))
    workpiece = data.oMf[machine.workpiece_frame_id]
    J = np.zeros((6, 6 * machine.n_units))
    for unit in machine.units:
        sign = _SIGN[unit.chain]
        if sign:
            J[:, 6 * unit.index : 6 * unit.index + 6] = (
                sign * workpiece.actInv(data.oMi[unit.joint_id]).action
            )
    return J


def error_jacobians(
    machine: Machine, poses: Sequence[np.ndarray | Mapping[str, object]]
) -> np.ndarray:
    """Error Jacobians at many poses, shape (P, 6, 6n); see :func:`error_jacobian`."""
    return np.stack([error_jacobian(machine, q) for q in poses])


def tool_point_jacobian(J: np.ndarray, tool_position: np.ndarray) -> np.ndarray:
    """First-order map from errors to the tool point's position error, ``v + w x p``.

    Args:
        J: Error Jacobian(s), shape (..., 6, 6n).
        tool_position: Tool point in workpiece coordinates (m), shape (..., 3).

    Returns:
        Shape (..., 3, 6n), in workpiece coordinates (m).
    """
    p = np.asarray(tool_position, dtype=float)
    skew = np.zeros((*p.shape[:-1], 3, 3))
    skew[..., 0, 1], skew[..., 0, 2] = -p[..., 2], p[..., 1]
    skew[..., 1, 0], skew[..., 1, 2] = p[..., 2], -p[..., 0]
    skew[..., 2, 0], skew[..., 2, 1] = -p[..., 1], p[..., 0]
    # w x p = -p x w = -[p]x w
    return J[..., :3, :] - skew @ J[..., 3:, :]
