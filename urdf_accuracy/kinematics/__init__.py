"""Stage 3, kinematics: error Jacobians, exact and batched errors, error screws, analysis.

Twists are Pinocchio Motions, ordered (linear v, angular w), in m and rad, expressed in the
workpiece frame unless a name says otherwise.

The names are imported on first use (a module of the package, and what it imports, only
when one of its names is asked for), so that a command loads only the kinematics it uses
(``map`` none of the analysis and screws of one pose).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: ``{public name: the private module that defines it}``.
_NAMES: dict[str, str] = {
    "ErrorAnalysis": "_analysis",
    "ErrorScrew": "_screw",
    "PoseState": "_state",
    "ToolErrors": "_batch",
    "analyze_errors": "_analysis",
    "batch_deviations": "_vectorized",
    "batch_jacobians": "_vectorized",
    "batch_known_motions": "_vectorized",
    "configurations": "_poses",
    "error_jacobian": "_jacobian",
    "error_jacobians": "_poses",
    "error_twist": "_perturbed",
    "exp6_batch": "_batch",
    "jacobian_and_tool_position": "_jacobian",
    "jacobian_at": "_jacobian",
    "measured_error_motions": "_perturbed",
    "measured_error_twist": "_jacobian",
    "perturbation_sites": "_batch",
    "perturbed_model": "_perturbed",
    "perturbed_tool_placement": "_perturbed",
    "pose_jacobians": "_poses",
    "pose_state": "_state",
    "screw_from_twist": "_screw",
    "tool_errors_at_pose": "_batch",
    "tool_errors_exact": "_batch",
    "tool_placement": "_perturbed",
    "tool_point_jacobian": "_jacobian",
    "twist_from_screw": "_screw",
}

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


__getattr__, __dir__ = lazy_names(globals(), _NAMES)


if TYPE_CHECKING:  # for type checkers and IDEs: the same names, eagerly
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
