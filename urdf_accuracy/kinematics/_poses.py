"""Jacobians at many poses given as joint positions: the configurations, then one batch.

A worst case over a dense workspace needs the error Jacobians at tens of thousands of poses.
The poses are turned into configuration vectors at once (:func:`configurations`, the same
vectors as :meth:`Machine.as_configuration` pose by pose) and their Jacobians are computed
in one batch (:func:`urdf_accuracy.kinematics.batch_jacobians`, which takes Pinocchio pose by
pose where the batch does not apply).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin

from ..machine import Machine
from ._jacobian import tool_point_jacobian
from ._vectorized import CHUNK, batch_jacobians

#: Entries of a Jacobian below this times the pose's largest are rounding residues of a zero.
RESIDUE = 1e-14
#: Value types read as SI numbers as they are (bool is not one; strings carry a unit).
_NUMBERS = (float, int, np.float64)


def configurations(
    machine: Machine, poses: Sequence[Mapping[str, object] | np.ndarray | None]
) -> np.ndarray:
    """Configuration vectors of many poses, shape (P, nq).

    Equal, pose by pose, to :meth:`Machine.as_configuration` (the same checks and the same
    one-line errors): poses of SI numbers within the limits are converted column by column,
    any other (a value with a unit, a name that is not a settable joint, a value outside the
    limits) pose by pose.

    Args:
        machine: The machine.
        poses: ``{joint: position}`` (see :meth:`Machine.positions`), None for the home
            position, or configuration vectors of shape (nq,).
    """
    poses = list(poses)
    Q = np.empty((len(poses), machine.model.nq))
    given = [i for i, pose in enumerate(poses) if pose is None or isinstance(pose, Mapping)]
    for i in sorted(set(range(len(poses))) - set(given)):
        Q[i] = machine.as_configuration(poses[i])
    if given:
        Q[given] = _from_positions(machine, [poses[i] for i in given])
    return Q


def _from_positions(machine: Machine, poses: list) -> np.ndarray:
    units = [u for u in machine.units if u.mimic is None]
    names = [u.name for u in units]
    known, home = set(names), machine.home_positions()
    values = np.empty((len(poses), len(units)))
    for i, pose in enumerate(poses):
        pose = pose or {}
        if not pose.keys() <= known or not all(type(v) in _NUMBERS for v in pose.values()):
            return _one_by_one(machine, poses)
        values[i] = [pose.get(name, home[name]) for name in names]
    if not np.isfinite(values).all():
        return _one_by_one(machine, poses)
    for k, unit in enumerate(units):
        if unit.lower is not None and unit.upper is not None:
            span = 1e-9 * max(1.0, unit.upper - unit.lower)
            column = values[:, k]
            if ((column < unit.lower - span) | (column > unit.upper + span)).any():
                return _one_by_one(machine, poses)
    Q = np.tile(pin.neutral(machine.model), (len(poses), 1))
    for k, unit in enumerate(units):
        joint = machine.model.joints[unit.joint_id]
        if joint.nq == 2:  # the same floats as Machine.configuration
            Q[:, joint.idx_q] = [math.cos(v) for v in values[:, k]]
            Q[:, joint.idx_q + 1] = [math.sin(v) for v in values[:, k]]
        else:
            Q[:, joint.idx_q] = values[:, k]
    return Q


def _one_by_one(machine: Machine, poses: list) -> np.ndarray:
    return np.stack([machine.as_configuration(pose) for pose in poses])


def error_jacobians(
    machine: Machine, poses: Sequence[np.ndarray | Mapping[str, object]]
) -> np.ndarray:
    """Error Jacobians at many poses, shape (P, 6, len(machine.parameters)).

    See :func:`urdf_accuracy.error_jacobian`; computed in one batch.
    """
    return batch_jacobians(machine, configurations(machine, poses))[0]


def pose_jacobians(
    machine: Machine, poses: Sequence[Mapping[str, object] | np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """Tool-point and orientation Jacobians at every pose, in batches.

    Entries within rounding of zero (below :data:`RESIDUE` times the pose's largest entry,
    at least 1) are returned as exact zeros.

    Returns:
        ``(Jp, Jw)``, each shape (P, 3, len(machine.parameters)): the first-order tool-point
        position error (m) and orientation error (rad) in workpiece coordinates per unit
        error (SI), columns in vector order.
    """
    Q = configurations(machine, poses)
    n = len(machine.parameters)
    Jp = np.empty((len(Q), 3, n))
    Jw = np.empty((len(Q), 3, n))
    for start in range(0, len(Q), CHUNK):
        part = slice(start, start + CHUNK)
        J, p = batch_jacobians(machine, Q[part])
        Jp[part] = _without_residues(tool_point_jacobian(J, p))
        Jw[part] = _without_residues(J[:, 3:, :])
    return Jp, Jw


def _without_residues(J: np.ndarray) -> np.ndarray:
    """Entries within rounding of zero set to zero, in place: shape (P, 3, n).

    An error that moves the tool along an axis by nothing (a rotation about an axis through
    the tool point) gets a rounding residue instead of a zero, of the size of the double's
    rounding times the lever arms (about 1e-16 m per rad); Pinocchio and the batch leave
    different residues. Entries below :data:`RESIDUE` times the pose's largest entry (at
    least 1: an error motion's own translation) are zeros, so that what is decided on a zero
    (a parameter that moves nothing, a row that another dominates) does not depend on how
    the Jacobian was computed.
    """
    scale = np.maximum(np.abs(J).max(axis=(1, 2), keepdims=True, initial=0.0), 1.0)
    J[np.abs(J) < RESIDUE * scale] = 0.0
    return J
