"""urdf_accuracy: kinematic accuracy of machine tools from any URDF.

Each movable joint of a URDF is a meta-action unit with six error components; the toolkit
gives the error twist and error screw of the tool relative to the workpiece, exactly and to
first order, and maps an accuracy target onto the units' errors.

The pipeline's stages are subpackages, each with its own public names: :mod:`.machine`
(the URDF read once, units and frames), :mod:`.error_model` (the parameters and the error
vector), :mod:`.kinematics` (Jacobian, exact model, screws), :mod:`.mapping` (accuracy
allocation), :mod:`.workspace` (error maps, Monte Carlo check, report, layouts compared),
:mod:`.verification` (predicted acceptance tests, measurement plans, identification,
compensation) and :mod:`.viewer`; exceptions are in :mod:`.exceptions`, the command line in
:mod:`.cli`. The names below are the pipeline's verbs and value
types. They are imported on first use, so ``import urdf_accuracy`` stays fast.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._lazy import lazy_names
from ._version import __version__

#: ``{public name: the stage subpackage that defines it}``.
_NAMES: dict[str, str] = {
    "ErrorAnalysis": "kinematics",
    "ErrorParameter": "error_model",
    "ErrorScrew": "kinematics",
    "Machine": "machine",
    "MappingResult": "mapping",
    "MetaActionUnit": "machine",
    "UrdfAccuracyError": "exceptions",
    "analyze_errors": "kinematics",
    "contribution_ranking": "workspace",
    "error_jacobian": "kinematics",
    "error_map": "workspace",
    "error_twist": "kinematics",
    "error_vector": "error_model",
    "errors_from_result": "mapping",
    "format_quantity": "_units",
    "grid_poses": "machine",
    "identify": "verification",
    "load_errors": "error_model",
    "load_machine": "machine",
    "map_accuracy": "mapping",
    "map_catalogue": "mapping",
    "monte_carlo_check": "workspace",
    "parse_quantity": "_units",
    "perturbed_tool_placement": "kinematics",
    "plan_measurement": "verification",
    "sample_poses": "machine",
    "screw_from_twist": "kinematics",
    "show": "viewer",
    "toml_from_errors": "error_model",
    "tool_placement": "kinematics",
    "write_report": "workspace",
}
_SUBPACKAGES = (
    "cli",
    "error_model",
    "exceptions",
    "kinematics",
    "machine",
    "mapping",
    "verification",
    "viewer",
    "workspace",
)

__all__ = [
    "ErrorAnalysis",
    "ErrorParameter",
    "ErrorScrew",
    "Machine",
    "MappingResult",
    "MetaActionUnit",
    "UrdfAccuracyError",
    "__version__",
    "analyze_errors",
    "contribution_ranking",
    "error_jacobian",
    "error_map",
    "error_twist",
    "error_vector",
    "errors_from_result",
    "format_quantity",
    "grid_poses",
    "identify",
    "load_errors",
    "load_machine",
    "map_accuracy",
    "map_catalogue",
    "monte_carlo_check",
    "parse_quantity",
    "perturbed_tool_placement",
    "plan_measurement",
    "sample_poses",
    "screw_from_twist",
    "show",
    "toml_from_errors",
    "tool_placement",
    "write_report",
]


__getattr__, __dir__ = lazy_names(globals(), _NAMES, _SUBPACKAGES)


if TYPE_CHECKING:  # for type checkers and IDEs: the same names, eagerly
    from ._units import format_quantity, parse_quantity
    from .error_model import ErrorParameter, error_vector, load_errors, toml_from_errors
    from .exceptions import UrdfAccuracyError
    from .kinematics import (
        ErrorAnalysis,
        ErrorScrew,
        analyze_errors,
        error_jacobian,
        error_twist,
        perturbed_tool_placement,
        screw_from_twist,
        tool_placement,
    )
    from .machine import Machine, MetaActionUnit, grid_poses, load_machine, sample_poses
    from .mapping import MappingResult, errors_from_result, map_accuracy, map_catalogue
    from .verification import identify, plan_measurement
    from .viewer import show
    from .workspace import contribution_ranking, error_map, monte_carlo_check, write_report
