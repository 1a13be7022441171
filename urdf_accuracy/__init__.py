"""urdf_accuracy: kinematic accuracy of machine tools from any URDF.

Each movable joint of a URDF is a meta-action unit with six error components; the toolkit
gives the error twist and error screw of the tool relative to the workpiece, exactly and to
first order, and maps an accuracy target onto the units' errors.
"""

from ._analysis import ErrorAnalysis, analyze_errors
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

__version__ = "0.1.0"

__all__ = [
    "COMPONENTS",
    "AmbiguousFrame",
    "ErrorAnalysis",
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
    "ParameterNotFound",
    "QuantityError",
    "ResultFileError",
    "UrdfAccuracyError",
    "UrdfAccuracyWarning",
    "UrdfStructureError",
    "View",
    "ViewOutputError",
    "ViewServerError",
    "analyze_errors",
    "error_jacobian",
    "error_jacobians",
    "error_twist",
    "error_vector",
    "errors_from_result",
    "errors_table",
    "format_quantity",
    "load_errors",
    "load_machine",
    "nominal_link_placements",
    "parse_quantity",
    "perturbed_link_placements",
    "perturbed_tool_placement",
    "read_errors_file",
    "read_result_file",
    "screw_from_twist",
    "show",
    "tool_placement",
    "tool_point_jacobian",
    "twist_from_screw",
]
