"""Stage 3, kinematics: error Jacobians, exact and batched errors, error screws, analysis.

Twists are Pinocchio Motions, ordered (linear v, angular w), in m and rad, expressed in the
workpiece frame unless a name says otherwise.
"""

from ._analysis import ErrorAnalysis, analyze_errors
from ._batch import (
    ToolErrors,
    exp6_batch,
    perturbation_sites,
    tool_errors_at_pose,
    tool_errors_exact,
)
from ._jacobian import (
    error_jacobian,
    jacobian_and_tool_position,
    jacobian_at,
    measured_error_twist,
    tool_point_jacobian,
)
from ._perturbed import (
    error_twist,
    measured_error_motions,
    perturbed_model,
    perturbed_tool_placement,
    tool_placement,
)
from ._poses import configurations, error_jacobians, pose_jacobians
from ._screw import ErrorScrew, screw_from_twist, twist_from_screw
from ._state import PoseState, pose_state
from ._vectorized import batch_deviations, batch_jacobians, batch_known_motions

__all__ = [
    "ErrorAnalysis",
    "ErrorScrew",
    "PoseState",
    "ToolErrors",
    "analyze_errors",
    "batch_deviations",
    "batch_jacobians",
    "batch_known_motions",
    "configurations",
    "error_jacobian",
    "error_jacobians",
    "error_twist",
    "exp6_batch",
    "jacobian_and_tool_position",
    "jacobian_at",
    "measured_error_motions",
    "measured_error_twist",
    "perturbation_sites",
    "perturbed_model",
    "perturbed_tool_placement",
    "pose_jacobians",
    "pose_state",
    "screw_from_twist",
    "tool_errors_at_pose",
    "tool_errors_exact",
    "tool_placement",
    "tool_point_jacobian",
    "twist_from_screw",
]
