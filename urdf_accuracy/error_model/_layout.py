"""The error vector's layout: which parameters a machine has, and in which order.

This is the one place that decides the order of the error vector (SI: m and rad):

1. six error motions per meta-action unit, in unit order (``dx dy dz da db dg``);
2. the location errors of the units that have them (:mod:`._location`);
3. the coefficients of polynomial error motions (:mod:`._motions`);
4. the assembly errors of fixed joints (:mod:`._assembly`).

Each group's parameters carry their own ``index`` into the vector; the groups are built here,
one after the other, so no other module computes an offset.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..exceptions import ParameterNotFound, option_error
from ._assembly import AssemblyJoint, assembly_joints, assembly_parameters
from ._location import location_parameters
from ._parameters import ErrorParameter, parameters_for_units, signed_permutation
from ._polynomials import polynomial_degrees, polynomial_parameters

if TYPE_CHECKING:
    import pinocchio as pin

    from ..machine import MachineDescription, MetaActionUnit, UrdfTree
    from ._tables import ErrorTable


@dataclass(frozen=True, eq=False)
class ErrorModel:
    """The error parameters of one machine, in vector order, and what defines them.

    Attributes:
        parameters: Every parameter, in vector order (``p.index == i``).
        assembly_joints: The fixed joints that carry assembly errors.
        polynomials: ``{joint: {component: degree}}`` of the polynomial error motions.
        tables: ``{joint: ErrorTable}``, the measured error motions (data, not parameters).
        permutations: ``{unit: signed permutation of its frame in the machine frame at the
            neutral pose}`` (None where the frame is not axis-aligned): what ISO names follow.
    """

    parameters: tuple[ErrorParameter, ...]
    assembly_joints: tuple[AssemblyJoint, ...] = ()
    polynomials: dict[str, dict[str, int]] = field(default_factory=dict)
    tables: dict[str, ErrorTable] = field(default_factory=dict)
    permutations: dict[str, list[tuple[int, float]] | None] = field(default_factory=dict)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ErrorModel):
            return NotImplemented
        return (
            self.parameters == other.parameters
            and self.assembly_joints == other.assembly_joints
            and self.polynomials == other.polynomials
            and self.tables.keys() == other.tables.keys()
        )

    __hash__ = None  # type: ignore[assignment]

    def __len__(self) -> int:
        return len(self.parameters)

    @property
    def names(self) -> list[str]:
        """Parameter names ``<joint>.<component>[...]``, in vector order."""
        return [p.name for p in self.parameters]

    def parameter(self, name: str) -> ErrorParameter:
        """The parameter of a name or ISO name.

        Raises:
            ParameterNotFound: No parameter has that name.
        """
        for p in self.parameters:
            if name in (p.name, p.iso_name):
                return p
        raise ParameterNotFound(name, self.names)


def unit_permutations(
    model: pin.Model, units: Sequence[MetaActionUnit]
) -> dict[str, list[tuple[int, float]] | None]:
    """``{unit: signed permutation of its frame}`` at the neutral pose (see signed_permutation)."""
    import pinocchio as pin

    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    return {u.name: signed_permutation(data.oMi[u.joint_id].rotation) for u in units}


def build_error_model(
    model: pin.Model,
    tree: UrdfTree,
    units: Sequence[MetaActionUnit],
    description: MachineDescription,
    tool: str,
    workpiece: str,
) -> ErrorModel:
    """Lay out the error vector of a machine from its units and its description.

    Args:
        model: The machine's Pinocchio model (read, not changed).
        tree: The URDF's joint tree.
        units: The machine's meta-action units, in model order.
        description: What the machine was told beyond its URDF (options and sidecar).
        tool: The tool frame.
        workpiece: The workpiece frame.

    Raises:
        SidecarError: An error motion is both a polynomial and a column of a table (sidecar).
        MachineOptionError: The same, given by option.
        ErrorTableError: A measured table cannot be read.
    """
    permutations = unit_permutations(model, units)
    motion = parameters_for_units(units, permutations)
    parameters: list[ErrorParameter] = list(motion)
    parameters += location_parameters(units, permutations, description.location, len(parameters))
    polynomials = polynomial_degrees(units, motion, description)
    parameters += polynomial_parameters(motion, polynomials, units, len(parameters))
    joints = assembly_joints(model, tree, description.assembly, tool, workpiece)
    parameters += assembly_parameters(joints, len(parameters))
    tables: dict[str, ErrorTable] = {}
    if description.tables:  # (the tables' reader, and csv, only for a machine that has some)
        from ._tables import read_tables

        tables = read_tables(units, motion, description)
    _check_one_model_per_motion(polynomials, tables, description)
    assert [p.index for p in parameters] == list(range(len(parameters)))
    return ErrorModel(tuple(parameters), joints, polynomials, tables, permutations)


def _check_one_model_per_motion(
    polynomials: Mapping[str, Mapping[str, int]],
    tables: Mapping[str, ErrorTable],
    description: MachineDescription,
) -> None:
    side = str(description.sidecar.path) if description.sidecar else None
    for joint, table in tables.items():
        for component in table.columns:
            if polynomials.get(joint, {}).get(component):
                raise option_error(
                    side,
                    description.sources.get("motions", "motions"),
                    f"error motion {joint}.{component} is both a polynomial and a column of "
                    f"the table {table.path}; give it one model",
                    f"motions.{joint}",
                )
