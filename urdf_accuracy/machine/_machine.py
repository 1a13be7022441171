"""The machine: meta-action units, functional frames and chains, from any URDF.

Conventions used throughout the package:

* SI units inside: metres and radians.
* A unit's frame is the child link frame of its joint, after the joint motion. Unit j's
  error motion ``eps_j = (dx, dy, dz, da, db, dg)`` is a rigid displacement of that frame
  expressed in it: ``T_actual = T_nominal(q) * exp6(eps_j)``. Location errors act before
  the motion, assembly errors on fixed joints, position-dependent error motions are
  polynomials or measured tables (all in :mod:`urdf_accuracy.error_model`); all are off
  unless asked for, by option or by the sidecar ``<name>.accuracy.toml``.
* Twists and Motion vectors are ordered as Pinocchio orders them: linear, then angular.
* The machine coordinate system is the root link's frame (the bed, B0).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from .._units import parse_quantity
from ..exceptions import JointNotFound, QuantityError
from ._description import MachineDescription
from ._frames import frame_id
from ._sidecar import CostParameters, Function, cost_parameters
from ._unit import MetaActionUnit

if TYPE_CHECKING:
    from ..error_model import AssemblyJoint, ErrorModel, ErrorParameter, ErrorTable
    from ._urdf import UrdfTree


class Machine:
    """A machine tool: its kinematic model, meta-action units and functional frames.

    Build one with :func:`load_machine`. A Machine does not change once built: functions
    that perturb it work on copies.

    Attributes:
        path: The URDF file.
        name: The robot name in the URDF.
        model: The Pinocchio model (do not modify it).
        units: The meta-action units, in the order of the model.
        parameters: The error parameters in vector order: six error motions per unit
            (dx dy dz da db dg), then the active location errors, polynomial coefficients and
            assembly errors (see :class:`ErrorParameter` ``.group``).
        description: What the machine was told beyond its URDF (options and sidecar).
        sidecar: The sidecar file read, or None.
        assembly_joints: The fixed joints that carry assembly errors.
        tables: ``{joint: ErrorTable}``, the measured error motions.
        polynomials: ``{joint: {component: degree}}`` of the polynomial error motions.
        fma: The function -> motion -> unit tree (empty if not described).
        tool: The tool frame.
        workpiece: The workpiece frame.
        root: The root link (the bed, B0).
        links: Every link name, in file order.
        package_dirs: Where ``package://`` meshes are looked for.
        meshes: ``{mesh filename in the URDF: file found, or None}``.
    """

    def __init__(
        self,
        tree: UrdfTree,
        model: pin.Model,
        units: Sequence[MetaActionUnit],
        error_model: ErrorModel,
        tool: str,
        workpiece: str,
        package_dirs: Sequence[Path],
        meshes: Mapping[str, Path | None],
        description: MachineDescription | None = None,
    ):
        description = description or MachineDescription()
        self.description = description
        self.sidecar = description.sidecar.path if description.sidecar else None
        self.fma: tuple[Function, ...] = description.fma
        self.path = tree.path
        self.name = model.name
        self.model = model
        self.root = tree.root
        self.links = tree.links
        self.package_dirs = tuple(package_dirs)
        self.meshes = dict(meshes)
        self.tree = tree
        self.tool = tool
        self.workpiece = workpiece
        self.tool_frame_id = frame_id(model, tool)
        self.workpiece_frame_id = frame_id(model, workpiece)
        self.units = tuple(units)
        self._units_by_name = {u.name: u for u in self.units}
        self.error_model = error_model
        self.parameters: tuple[ErrorParameter, ...] = error_model.parameters
        self.polynomials = error_model.polynomials
        self.assembly_joints: tuple[AssemblyJoint, ...] = error_model.assembly_joints
        self.tables: dict[str, ErrorTable] = error_model.tables

    def __repr__(self) -> str:
        return (
            f"Machine({self.name!r}, units=[{', '.join(u.name for u in self.units)}], "
            f"tool={self.tool!r}, workpiece={self.workpiece!r})"
        )

    @property
    def n_parameters(self) -> int:
        """Length of the error vector, ``len(self.parameters)``."""
        return len(self.parameters)

    def parameter(self, name: str) -> ErrorParameter:
        """The parameter of a name or ISO name.

        Raises:
            ParameterNotFound: No parameter has that name.
        """
        return self.error_model.parameter(name)

    def cost_parameters(self, joint: str) -> CostParameters | None:
        """The cost parameters ``a exp(-x / b)`` of a unit (or assembly joint), or None.

        From the sidecar's ``[cost.<joint>]`` over ``[cost.default]``; a parameter's cost
        parameters are those of its ``.unit``.

        Raises:
            JointNotFound: ``joint`` is neither a unit nor an assembly joint.
        """
        if joint not in self._units_by_name and joint not in {a.name for a in self.assembly_joints}:
            valid = list(self._units_by_name) + [a.name for a in self.assembly_joints]
            raise JointNotFound(joint, valid, f"{joint!r} is not a unit or assembly joint")
        return cost_parameters(self.description.cost, joint)

    @property
    def n_units(self) -> int:
        """Number of meta-action units."""
        return len(self.units)

    @property
    def parameter_names(self) -> list[str]:
        """Error parameter names ``<joint>.<component>``, in vector order."""
        return [p.name for p in self.parameters]

    @property
    def frames(self) -> list[str]:
        """Names valid as a tool or workpiece frame: every link, then every joint."""
        return list(self.links) + list(self.tree.joints)

    @property
    def settable_joints(self) -> list[str]:
        """Units whose positions can be set (every unit but the mimic joints)."""
        return [u.name for u in self.units if u.mimic is None]

    def unit(self, name: str) -> MetaActionUnit:
        """The unit of a joint name.

        Raises:
            JointNotFound: No unit has that name.
        """
        try:
            return self._units_by_name[name]
        except KeyError:
            raise JointNotFound(name, list(self._units_by_name)) from None

    def home_positions(self) -> dict[str, float]:
        """Position 0 for every settable unit, clipped into its limits (m or rad)."""
        out = {}
        for unit in self.units:
            if unit.mimic is None:
                value = 0.0
                if unit.lower is not None and unit.upper is not None:
                    value = min(max(value, unit.lower), unit.upper)
                out[unit.name] = value
        return out

    def positions(self, given: Mapping[str, object] | None = None) -> dict[str, float]:
        """Joint positions of every settable unit in SI, from what a user gave.

        Args:
            given: ``{joint: position}``; a number is SI (m or rad), a string may carry a unit
                (``"100mm"``, ``"30deg"``). Joints not given are at their home position.

        Raises:
            JointNotFound: A name that is not a settable unit (a mimic joint names its master).
            QuantityError: A value that is not finite, has a wrong unit or is outside the limits.
        """
        out = self.home_positions()
        for name, value in (given or {}).items():
            unit = self._units_by_name.get(name)
            if unit is None:
                raise JointNotFound(name, self.settable_joints)
            if unit.mimic is not None:
                raise JointNotFound(
                    name,
                    self.settable_joints,
                    f"joint {name!r} mimics {unit.mimic!r}: set {unit.mimic!r} instead",
                )
            number = parse_quantity(value, unit.position_kind, name)
            if unit.lower is not None and unit.upper is not None:
                span = 1e-9 * max(1.0, unit.upper - unit.lower)
                if not unit.lower - span <= number <= unit.upper + span:
                    symbol = "m" if unit.is_linear else "rad"
                    raise QuantityError(
                        value,
                        f"position {number:g} {symbol} is outside the joint limits "
                        f"[{unit.lower:g}, {unit.upper:g}] {symbol}",
                        name,
                    )
            out[name] = number
        return out

    def configuration(self, positions: Mapping[str, object] | None = None) -> np.ndarray:
        """Pinocchio configuration vector q (shape (nq,)) of the given joint positions.

        Continuous joints take two entries (cos, sin); mimic joints follow their masters.
        See :meth:`positions` for the accepted values.
        """
        values = self.positions(positions)
        q = pin.neutral(self.model)
        for unit in self.units:
            if unit.mimic is not None:
                continue
            joint = self.model.joints[unit.joint_id]
            value = values[unit.name]
            if joint.nq == 2:
                q[joint.idx_q : joint.idx_q + 2] = (math.cos(value), math.sin(value))
            else:
                q[joint.idx_q] = value
        return q

    def as_configuration(self, q: np.ndarray | Mapping[str, object] | None) -> np.ndarray:
        """A configuration vector (shape (nq,)) from positions or a configuration vector.

        Args:
            q: ``{joint: position}`` (see :meth:`positions`), None for the home position, or a
                configuration vector of shape (nq,), returned as a float array.

        Raises:
            ValueError: An array of another shape.
        """
        if q is None or isinstance(q, Mapping):
            return self.configuration(q)
        q = np.asarray(q, dtype=float)
        if q.shape != (self.model.nq,):
            raise ValueError(f"a configuration vector has shape ({self.model.nq},), got {q.shape}")
        return q

    def positions_from_configuration(self, q: np.ndarray) -> dict[str, float]:
        """Joint positions (m or rad) of every settable unit from a configuration vector."""
        out = {}
        for unit in self.units:
            if unit.mimic is not None:
                continue
            joint = self.model.joints[unit.joint_id]
            if joint.nq == 2:
                out[unit.name] = math.atan2(q[joint.idx_q + 1], q[joint.idx_q])
            else:
                out[unit.name] = float(q[joint.idx_q])
        return out

    def format_positions(self, positions: Mapping[str, float]) -> str:
        """Joint positions as text with units: ``X = 150 mm, C = 30 deg``."""
        parts = []
        for name, value in positions.items():
            unit = self._units_by_name.get(name)
            if unit is not None and not unit.is_linear:
                parts.append(f"{name} = {math.degrees(value):.4g} deg")
            else:
                parts.append(f"{name} = {value * 1e3:.4g} mm")
        return ", ".join(parts) or "-"

    def random_positions(self, rng: np.random.Generator, n: int) -> list[dict[str, float]]:
        """N joint positions drawn uniformly within the limits (continuous joints: a turn).

        Drawn in one call, pose after pose and unit after unit (the same numbers as one
        ``rng.uniform(low, high)`` a value).
        """
        units = [u for u in self.units if u.mimic is None]
        bounded = [u.lower is not None and u.upper is not None for u in units]
        low = [u.lower if b else -math.pi for u, b in zip(units, bounded, strict=True)]
        high = [u.upper if b else math.pi for u, b in zip(units, bounded, strict=True)]
        if not units:
            return [{} for _ in range(n)]
        values = rng.uniform(low, high, size=(n, len(units))).tolist()
        names = [u.name for u in units]
        return [dict(zip(names, row, strict=True)) for row in values]
