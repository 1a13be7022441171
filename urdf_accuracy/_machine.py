"""The machine: meta-action units, functional frames and chains, from any URDF.

Conventions used throughout the package:

* SI units inside: metres and radians.
* A unit's frame is the child link frame of its joint, after the joint motion. Unit j's
  error motion ``eps_j = (dx, dy, dz, da, db, dg)`` is a rigid displacement of that frame
  expressed in it: ``T_actual = T_nominal(q) * exp6(eps_j)``. Location errors act before the
  motion (:mod:`urdf_accuracy._location`), assembly errors on fixed joints
  (:mod:`urdf_accuracy._assembly`), position-dependent error motions are polynomials or
  measured tables (:mod:`urdf_accuracy._motions`); all are off unless asked for, by option
  or by the sidecar ``<name>.accuracy.toml`` (:mod:`urdf_accuracy._sidecar`).
* Twists and Motion vectors are ordered as Pinocchio orders them: linear, then angular.
* The machine coordinate system is the root link's frame (the bed, B0).
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import pinocchio as pin

from ._assembly import AssemblyJoint, assembly_joints, assembly_parameters
from ._description import MachineDescription, _option_error, describe
from ._location import location_parameters
from ._motions import ErrorTable, polynomial_degrees, polynomial_parameters, read_tables
from ._parameters import ErrorParameter, parameters_for_units, signed_permutation
from ._sidecar import CostParameters, Function, Sidecar, cost_parameters, read_sidecar, sidecar_path
from ._units import parse_quantity
from ._urdf import MOVABLE_TYPES, UrdfTree, check_meshes, read_urdf
from .exceptions import (
    AmbiguousFrame,
    FrameNotFound,
    JointNotFound,
    ParameterNotFound,
    QuantityError,
    SidecarError,
    UrdfStructureError,
)

Chain = Literal["tool", "workpiece", "common", "none"]
UnitKind = Literal["prismatic", "revolute", "continuous"]

TOOL_NAMES = ("tool", "tcp", "tool0", "tool_tip", "tooltip", "tool_center_point", "tool_frame")
WORKPIECE_NAMES = ("workpiece", "part", "work_piece", "workpiece_frame", "part_frame", "wp")
_TOOL_TOKEN = re.compile(r"(^|[_\-.])(tool|tcp)([_\-.0-9]|$)")
_WORKPIECE_TOKEN = re.compile(r"(^|[_\-.])(workpiece|work_piece)([_\-.0-9]|$)")


@dataclass(frozen=True)
class MetaActionUnit:
    """One meta-action unit: a movable joint of the URDF and its output part.

    Attributes:
        name: The URDF joint name.
        kind: ``"prismatic"``, ``"revolute"`` or ``"continuous"``.
        axis: Unit vector of the joint axis in the unit's frame, shape (3,).
        parent: The nearest meta-action unit towards the root, or None.
        chain: ``"tool"`` (between the root and the tool only), ``"workpiece"`` (between the
            root and the workpiece only), ``"common"`` (on both: moves both, no relative
            effect) or ``"none"`` (on neither).
        link: The child link: the unit's output part, whose frame is the unit's frame.
        index: Position among the machine's units; its parameters are ``6*index .. 6*index+5``.
        joint_id: Pinocchio joint index.
        mimic: The joint this one mimics, or None.
        lower: Lower position limit (m or rad), None if unbounded.
        upper: Upper position limit (m or rad), None if unbounded.
        axis_letter: The ISO 841 machine axis: given by option or sidecar, else X Y Z for a
            linear axis along the machine's x, y, z and A B C for a rotary axis about them
            where that is unambiguous, else None.
    """

    name: str
    kind: UnitKind
    axis: np.ndarray
    parent: str | None
    chain: Chain
    link: str
    index: int
    joint_id: int
    mimic: str | None
    lower: float | None
    upper: float | None
    axis_letter: str | None

    @property
    def is_linear(self) -> bool:
        """Whether the unit translates (prismatic)."""
        return self.kind == "prismatic"

    @property
    def position_kind(self) -> Literal["length", "angle"]:
        """The kind of quantity of its position."""
        return "length" if self.is_linear else "angle"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, MetaActionUnit):
            return NotImplemented
        return all(
            np.array_equal(a, b) if isinstance(a, np.ndarray) else a == b
            for a, b in zip(self._fields(), other._fields(), strict=True)
        )

    def __hash__(self) -> int:
        return hash((self.name, self.joint_id))

    def _fields(self) -> tuple:
        return tuple(getattr(self, f) for f in self.__dataclass_fields__)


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
        self._tree = tree
        self._data = model.createData()
        self.tool = tool
        self.workpiece = workpiece
        self.tool_frame_id = _frame_id(model, tool)
        self.workpiece_frame_id = _frame_id(model, workpiece)
        self.units = _build_units(
            model, tree, self.tool_frame_id, self.workpiece_frame_id, description.axis_letters
        )
        self._units_by_name = {u.name: u for u in self.units}
        motion = parameters_for_units(self.units, model)
        data = model.createData()
        pin.forwardKinematics(model, data, pin.neutral(model))
        permutations = {
            u.name: signed_permutation(data.oMi[u.joint_id].rotation) for u in self.units
        }
        location = location_parameters(self.units, permutations, description.location, len(motion))
        self.polynomials = polynomial_degrees(self.units, motion, description)
        polynomial = polynomial_parameters(
            motion, self.polynomials, self.units, len(motion) + len(location)
        )
        self.assembly_joints: tuple[AssemblyJoint, ...] = assembly_joints(
            model, tree, description.assembly, tool, workpiece
        )
        assembly = assembly_parameters(
            self.assembly_joints, len(motion) + len(location) + len(polynomial)
        )
        self.parameters: tuple[ErrorParameter, ...] = tuple(
            [*motion, *location, *polynomial, *assembly]
        )
        self.tables: dict[str, ErrorTable] = read_tables(self.units, motion, description)
        for joint, table in self.tables.items():
            for component in table.columns:
                if self.polynomials.get(joint, {}).get(component):
                    raise _option_error(
                        str(self.sidecar) if self.sidecar else None,
                        description.sources.get("motions", "motions"),
                        f"error motion {joint}.{component} is both a polynomial and a column of "
                        f"the table {table.path}; give it one model",
                        f"motions.{joint}",
                    )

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
        for p in self.parameters:
            if name in (p.name, p.iso_name):
                return p
        raise ParameterNotFound(name, [p.name for p in self.parameters])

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
        return list(self.links) + list(self._tree.joints)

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
        """N joint positions drawn uniformly within the limits (continuous joints: a turn)."""
        draws = []
        for _ in range(n):
            pose = {}
            for unit in self.units:
                if unit.mimic is not None:
                    continue
                if unit.lower is None or unit.upper is None:
                    low, high = -math.pi, math.pi
                else:
                    low, high = unit.lower, unit.upper
                pose[unit.name] = float(rng.uniform(low, high))
            draws.append(pose)
        return draws


def _frame_id(model: pin.Model, name: str) -> int:
    for kind in (pin.BODY, pin.FIXED_JOINT, pin.JOINT):
        if model.existFrame(name, kind):
            return model.getFrameId(name, kind)
    raise KeyError(name)


def _build_units(
    model: pin.Model,
    tree: UrdfTree,
    tool_id: int,
    workpiece_id: int,
    given_letters: Mapping[str, str] | None = None,
) -> tuple[MetaActionUnit, ...]:
    tool_support = set(model.supports[model.frames[tool_id].parentJoint])
    workpiece_support = set(model.supports[model.frames[workpiece_id].parentJoint])
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    names = list(model.names)
    movable = [
        j for j in range(1, model.njoints) if tree.joints.get(names[j], ("",))[0] in MOVABLE_TYPES
    ]
    # ISO 841 letters from the axis direction in the root frame at the neutral pose.
    letters: dict[int, str | None] = {}
    for j in movable:
        kind = tree.joints[names[j]][0]
        axis_root = data.oMi[j].rotation @ _joint_axis(model, j)
        k = int(np.argmax(np.abs(axis_root)))
        aligned = abs(abs(axis_root[k]) - 1.0) < 1e-9
        letters[j] = ("XYZ" if kind == "prismatic" else "ABC")[k] if aligned else None
    given = dict(given_letters or {})
    for j in movable:
        if names[j] in given:
            letters[j] = given[names[j]]
        elif letters[j] in given.values():
            letters[j] = None  # a letter given to another unit wins over a guess
    counts: dict[str, int] = {}
    for letter in letters.values():
        if letter:
            counts[letter] = counts.get(letter, 0) + 1
    units = []
    for index, j in enumerate(movable):
        name = names[j]
        kind, _, child = tree.joints[name]
        parent = model.parents[j]
        while parent > 0 and parent not in movable:
            parent = model.parents[parent]
        on_tool, on_workpiece = j in tool_support, j in workpiece_support
        chain: Chain = (
            "common"
            if on_tool and on_workpiece
            else "tool"
            if on_tool
            else "workpiece"
            if on_workpiece
            else "none"
        )
        letter = letters[j] if letters[j] and counts[letters[j]] == 1 else None
        lower = upper = None
        joint = model.joints[j]
        if kind != "continuous" and tree.mimics.get(name) is None:
            lower = float(model.lowerPositionLimit[joint.idx_q])
            upper = float(model.upperPositionLimit[joint.idx_q])
            if not (math.isfinite(lower) and math.isfinite(upper)) or lower >= upper:
                lower = upper = None
        units.append(
            MetaActionUnit(
                name=name,
                kind=kind,  # type: ignore[arg-type]
                axis=_joint_axis(model, j),
                parent=names[parent] if parent > 0 else None,
                chain=chain,
                link=child,
                index=index,
                joint_id=j,
                mimic=tree.mimics.get(name),
                lower=lower,
                upper=upper,
                axis_letter=letter,
            )
        )
    return tuple(units)


def _joint_axis(model: pin.Model, j: int) -> np.ndarray:
    """Unit axis of joint j in its frame, from its motion subspace (shape (3,))."""
    joint = model.joints[j]
    data = joint.createData()
    q = pin.neutral(model)
    joint.calc(data, q)
    subspace = np.asarray(data.S).reshape(6, -1)[:, 0]
    axis = subspace[:3] if np.linalg.norm(subspace[:3]) > 1e-12 else subspace[3:]
    return axis / np.linalg.norm(axis)


def _pick_frame(
    tree: UrdfTree, role: str, names: Sequence[str], token: re.Pattern, fallback: Sequence[str]
) -> str:
    frames = list(tree.links)
    exact = [f for f in frames if f.lower() in names]
    if len(exact) == 1:
        return exact[0]
    if len(exact) > 1:
        raise AmbiguousFrame(str(tree.path), role, exact)
    like = [f for f in frames if token.search(f.lower())]
    if len(like) == 1:
        return like[0]
    if len(like) > 1:
        raise AmbiguousFrame(str(tree.path), role, like)
    if len(fallback) == 1:
        return fallback[0]
    raise AmbiguousFrame(str(tree.path), role, fallback)


def load_machine(
    path: str | os.PathLike,
    tool: str | None = None,
    workpiece: str | None = None,
    package_dirs: Sequence[str | os.PathLike] | None = None,
    *,
    sidecar: str | os.PathLike | bool | None = None,
    axis_letters: Mapping[str, str] | None = None,
    location_errors: bool | Sequence[str] | None = None,
    assembly_errors: bool | Sequence[str] | None = None,
    motions: Mapping[str, Mapping[str, int]] | None = None,
    tables: Mapping[str, str | os.PathLike | Sequence[str | os.PathLike]] | None = None,
) -> Machine:
    """Load a machine tool from a URDF file (and its sidecar, if it has one).

    With no sidecar and no options a machine has six error motion parameters per unit; the
    keyword options (or the sidecar, which they override) add more.

    Args:
        path: The URDF file.
        tool: The tool frame (a link or joint name). When None it is found if unambiguous: a
            single frame named like ``tool``/``tcp``/``tool0``/``tool_tip``, else the single leaf
            link.
        workpiece: The workpiece frame. When None: a frame named like ``workpiece``/``part``,
            else the root link.
        package_dirs: Folders in which ``package://`` mesh paths are looked for.
        sidecar: The machine description TOML. None: ``<stem>.accuracy.toml`` beside the URDF
            if it exists; True: that file, which must exist; False: none; a path: that file
            (it must exist).
        axis_letters: ``{joint: letter}``, for joints whose axis letter cannot be guessed
            (X Y Z U V W linear, A B C rotary).
        location_errors: True (every unit), a list of units, or False: which units get location
            errors (the position and orientation of their axis lines, before the motion).
        assembly_errors: True (every fixed joint), a list of fixed joints, or False.
        motions: ``{joint: {component or ISO name: degree}}``: polynomial error motions.
        tables: ``{joint: CSV file or list of CSV files}``: measured error motion tables
            (several files of one unit are combined; see :func:`combine_tables`).

    Returns:
        The machine.

    Raises:
        MachineFileNotFound: The file does not exist.
        MachineFileError: The file is not well-formed XML.
        UrdfStructureError: Several root links, no movable joint, floating or planar joints.
        FrameNotFound: ``tool`` or ``workpiece`` is not a frame of the machine.
        AmbiguousFrame: The tool (or workpiece) frame cannot be found unambiguously.
        SidecarError: The sidecar is bad (unknown key, unknown joint, bad unit, ...).
        MachineOptionError: An option names an unknown joint or a wrong letter or degree.
        ErrorTableError: A measured table cannot be read.

    Warns:
        MeshNotFoundWarning: Mesh files that cannot be found (the kinematics load regardless).
    """
    tree = read_urdf(path)
    dirs = [Path(d) for d in (package_dirs or [])]
    meshes = check_meshes(tree, dirs)
    try:
        model = pin.buildModelFromXML(tree.text, mimic=True)
    except (
        RuntimeError,
        ValueError,
    ) as exc:  # pragma: no cover - read_urdf catches the known cases
        raise UrdfStructureError(str(tree.path), f"Pinocchio cannot build a model: {exc}") from None
    _check_yourdfpy(tree)
    side: Sidecar | None = None
    if sidecar is None:
        candidate = sidecar_path(tree.path)
        side = read_sidecar(candidate) if candidate.is_file() else None
    elif sidecar is not False and sidecar is not True:
        side = read_sidecar(sidecar)
    elif sidecar is True:
        side = read_sidecar(sidecar_path(tree.path))
    frames = list(tree.links) + list(tree.joints)
    if side is not None:
        for role, name in (("tool", side.tool), ("workpiece", side.workpiece)):
            if name is not None and name not in frames:
                raise SidecarError(
                    str(side.path), str(FrameNotFound(name, role, frames)), f"machine.{role}"
                )
        tool = tool if tool is not None else side.tool
        workpiece = workpiece if workpiece is not None else side.workpiece
    for role, name in (("tool", tool), ("workpiece", workpiece)):
        if name is not None and name not in frames:
            raise FrameNotFound(name, role, frames)
    if workpiece is None:
        workpiece = _pick_frame(tree, "workpiece", WORKPIECE_NAMES, _WORKPIECE_TOKEN, [tree.root])
    if tool is None:
        leaves = [leaf for leaf in tree.leaves if leaf != workpiece]
        tool = _pick_frame(tree, "tool", TOOL_NAMES, _TOOL_TOKEN, leaves)
    if tool == workpiece:
        raise UrdfStructureError(
            str(tree.path), f"the tool and the workpiece are the same frame {tool!r}", tool
        )
    description = describe(
        tree, side, axis_letters, location_errors, assembly_errors, motions, tables
    )
    return Machine(tree, model, tool, workpiece, dirs, meshes, description)


def _check_yourdfpy(tree: UrdfTree) -> None:
    """Parse and validate with yourdfpy, turning its complaints into a specific error."""
    import logging

    import yourdfpy

    logger = logging.getLogger("yourdfpy")
    messages: list[str] = []

    class _Collect(logging.Handler):
        def emit(self, record: logging.LogRecord) -> None:
            messages.append(record.getMessage())

    handler = _Collect(level=logging.WARNING)
    logger.addHandler(handler)
    try:
        urdf = yourdfpy.URDF.load(
            str(tree.path),
            build_scene_graph=False,
            load_meshes=False,
            build_collision_scene_graph=False,
            load_collision_meshes=False,
        )
        valid = urdf.validate()
    except Exception as exc:  # yourdfpy raises assorted errors on bad files
        raise UrdfStructureError(str(tree.path), f"yourdfpy cannot read it: {exc}") from None
    finally:
        logger.removeHandler(handler)
    if not valid:
        raise UrdfStructureError(
            str(tree.path), "not a valid URDF: " + ("; ".join(messages) or "yourdfpy says invalid")
        )
