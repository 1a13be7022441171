"""urdf_accuracy: kinematic accuracy of machine tools from any URDF.

Each movable joint of a URDF is a meta-action unit with six error components; the toolkit
gives the error twist and error screw of the tool relative to the workpiece, exactly and to
first order, and maps an accuracy target onto the units' errors.
"""

from ._analysis import ErrorAnalysis, analyze_errors
from ._batch import ToolErrors, exp6_batch, tool_errors_exact
from ._kinematics import (
    error_jacobian,
    error_jacobians,
    error_twist,
    perturbed_tool_placement,
    tool_placement,
    tool_point_jacobian,
)
from ._machine import Machine, MetaActionUnit, load_machine
from ._parameters import (
    COMPONENTS,
    ErrorParameter,
    error_vector,
    errors_table,
    load_errors,
    read_errors_file,
)
from ._screw import ErrorScrew, screw_from_twist, twist_from_screw
from ._units import format_quantity, parse_quantity
from .exceptions import (
    AmbiguousFrame,
    ErrorsFileError,
    FrameNotFound,
    JointNotFound,
    MachineFileError,
    MachineFileNotFound,
    MeshNotFoundWarning,
    ParameterNotFound,
    QuantityError,
    ResultFileError,
    UrdfAccuracyError,
    UrdfAccuracyWarning,
    UrdfStructureError,
    ViewOutputError,
    ViewServerError,
)
from .viewer import (
    View,
    errors_from_result,
    nominal_link_placements,
    perturbed_link_placements,
    read_result_file,
    show,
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
    "AmbiguousFrame",
    "Contributions",
    "ErrorAnalysis",
    "ErrorMap",
    "ErrorParameter",
    "ErrorScrew",
    "ErrorsFileError",
    "FrameNotFound",
    "JointNotFound",
    "Machine",
    "MachineFileError",
    "MachineFileNotFound",
    "MeshNotFoundWarning",
    "MetaActionUnit",
    "MonteCarloResult",
    "ParameterNotFound",
    "QuantityError",
    "ResultFileError",
    "ToolErrors",
    "UrdfAccuracyError",
    "UrdfAccuracyWarning",
    "UrdfStructureError",
    "View",
    "ViewOutputError",
    "ViewServerError",
    "analyze_errors",
    "contribution_ranking",
    "error_jacobian",
    "error_jacobians",
    "error_map",
    "error_twist",
    "error_vector",
    "errors_from_result",
    "errors_table",
    "exp6_batch",
    "format_quantity",
    "grid_poses",
    "load_errors",
    "load_machine",
    "monte_carlo_check",
    "nominal_link_placements",
    "parse_quantity",
    "perturbed_link_placements",
    "perturbed_tool_placement",
    "plot_error_screw",
    "read_allocation",
    "read_errors_file",
    "read_result_file",
    "sample_poses",
    "screw_from_twist",
    "show",
    "tool_errors_exact",
    "tool_placement",
    "tool_point_jacobian",
    "twist_from_screw",
    "worst_case_errors",
    "write_report",
]
