"""urdf_accuracy: kinematic accuracy of machine tools from any URDF.

Each movable joint of a URDF is a meta-action unit with six error components; the toolkit
gives the error twist and error screw of the tool relative to the workpiece, exactly and to
first order, and maps an accuracy target onto the units' errors.
"""

from ._analysis import ErrorAnalysis, analyze_errors
from ._assembly import AssemblyJoint
from ._batch import ToolErrors, exp6_batch, tool_errors_exact
from ._description import MachineDescription
from ._kinematics import (
    error_jacobian,
    error_jacobians,
    error_twist,
    measured_error_motions,
    measured_error_twist,
    perturbed_model,
    perturbed_tool_placement,
    tool_placement,
    tool_point_jacobian,
)
from ._machine import Machine, MetaActionUnit, load_machine
from ._motions import ErrorTable, read_error_table
from ._parameters import (
    COMPONENTS,
    GROUPS,
    ErrorParameter,
    error_vector,
    errors_table,
    load_errors,
    parameter_rows,
    read_errors_file,
    toml_from_errors,
)
from ._screw import ErrorScrew, screw_from_twist, twist_from_screw
from ._sidecar import CostParameters, Function, Motion, Sidecar, read_sidecar, sidecar_path
from ._units import format_quantity, parse_quantity
from .exceptions import (
    AmbiguousFrame,
    ErrorsFileError,
    ErrorTableError,
    FrameNotFound,
    JointNotFound,
    MachineFileError,
    MachineFileNotFound,
    MachineOptionError,
    MeshNotFoundWarning,
    ParameterNotFound,
    QuantityError,
    SidecarError,
    TableRangeError,
    UrdfAccuracyError,
    UrdfAccuracyWarning,
    UrdfStructureError,
)
from .workspace import (
    Contributions,
    ErrorMap,
    MonteCarloResult,
    contribution_ranking,
    error_map,
    grid_poses,
    monte_carlo_check,
    plot_error_screw,
    read_allocation,
    sample_poses,
    worst_case_errors,
    write_report,
)

__version__ = "0.1.0"

__all__ = [
    "COMPONENTS",
    "GROUPS",
    "AmbiguousFrame",
    "AssemblyJoint",
    "Contributions",
    "CostParameters",
    "ErrorAnalysis",
    "ErrorMap",
    "ErrorParameter",
    "ErrorScrew",
    "ErrorTable",
    "ErrorTableError",
    "ErrorsFileError",
    "FrameNotFound",
    "Function",
    "JointNotFound",
    "Machine",
    "MachineDescription",
    "MachineFileError",
    "MachineFileNotFound",
    "MachineOptionError",
    "MeshNotFoundWarning",
    "MetaActionUnit",
    "MonteCarloResult",
    "Motion",
    "ParameterNotFound",
    "QuantityError",
    "Sidecar",
    "SidecarError",
    "TableRangeError",
    "ToolErrors",
    "UrdfAccuracyError",
    "UrdfAccuracyWarning",
    "UrdfStructureError",
    "analyze_errors",
    "contribution_ranking",
    "error_jacobian",
    "error_jacobians",
    "error_map",
    "error_twist",
    "error_vector",
    "errors_table",
    "exp6_batch",
    "format_quantity",
    "grid_poses",
    "load_errors",
    "load_machine",
    "measured_error_motions",
    "measured_error_twist",
    "monte_carlo_check",
    "parameter_rows",
    "parse_quantity",
    "perturbed_model",
    "perturbed_tool_placement",
    "plot_error_screw",
    "read_allocation",
    "read_error_table",
    "read_errors_file",
    "read_sidecar",
    "sample_poses",
    "screw_from_twist",
    "sidecar_path",
    "toml_from_errors",
    "tool_errors_exact",
    "tool_placement",
    "tool_point_jacobian",
    "twist_from_screw",
    "worst_case_errors",
    "write_report",
]
