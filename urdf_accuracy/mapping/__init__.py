"""Accuracy mapping: from an accuracy target to the accuracy of every meta-action unit.

Three formulations (see docs/mapping.md): the paper's (Zhou et al. 2020, as written, in mm and
rad), a physically consistent tolerance allocation (worst case over the tolerance box and the
workspace) and the allocation onto catalogue grades of precision parts (docs/catalogue.md), all
objects of the :class:`Formulation` protocol, built by name from :data:`FORMULATIONS` and
solved with the same NSGA-II on vectorised objectives; the tolerance one is convex and also
solved exactly, the catalogue one enumerated or bounded by a mixed-integer programme.

The names are imported on first use (a module of the package, and its dependencies, only when
one of its names is asked for), so the tolerance formulation's ``map`` loads none of the
catalogue's modules.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: ``{public name: the private module that defines it}`` (pymoo's adapters in
#: :mod:`._pymoo` are imported with pymoo on first use).
_NAMES: dict[str, str] = {
    "CatalogueDetails": "_catalogue_result",
    "CatalogueFormulation": "_catalogue",
    "ExactReference": "_formulation",
    "Explanation": "_formulation",
    "FORMULATIONS": "_build",
    "Formulation": "_formulation",
    "FormulationProblem": "_pymoo",
    "FormulationRepair": "_pymoo",
    "FormulationSampling": "_pymoo",
    "METRICS": "_tolerance_options",
    "MappingDesign": "_result",
    "MappingResult": "_result",
    "NsgaSettings": "_nsga",
    "PaperFormulation": "_paper",
    "PartLine": "_catalogue_result",
    "ToleranceFormulation": "_tolerance",
    "UnitAccuracy": "_result",
    "catalogue_formulation": "_catalogue_api",
    "check_formulation_options": "_options",
    "design_values": "_result_file",
    "enumerate_selections": "_catalogue_exact",
    "errors_from_result": "_result_file",
    "map_accuracy": "_api",
    "map_catalogue": "_catalogue_api",
    "milp_bound": "_catalogue_exact",
    "nsga_settings": "_options",
    "pymoo_problem": "_formulation",
    "read_mapping_config": "_cost",
    "read_result_file": "_result_file",
    "run_mapping": "_api",
    "worst_case_vertex": "_result_file",
}

__all__ = [
    "FORMULATIONS",
    "METRICS",
    "CatalogueDetails",
    "CatalogueFormulation",
    "ExactReference",
    "Explanation",
    "Formulation",
    "FormulationProblem",
    "FormulationRepair",
    "FormulationSampling",
    "MappingDesign",
    "MappingResult",
    "NsgaSettings",
    "PaperFormulation",
    "PartLine",
    "ToleranceFormulation",
    "UnitAccuracy",
    "catalogue_formulation",
    "check_formulation_options",
    "design_values",
    "enumerate_selections",
    "errors_from_result",
    "map_accuracy",
    "map_catalogue",
    "milp_bound",
    "nsga_settings",
    "pymoo_problem",
    "read_mapping_config",
    "read_result_file",
    "run_mapping",
    "worst_case_vertex",
]


__getattr__, __dir__ = lazy_names(globals(), _NAMES)


if TYPE_CHECKING:  # for type checkers and IDEs: the same names, eagerly
    from ._api import map_accuracy, run_mapping
    from ._build import FORMULATIONS
    from ._catalogue import CatalogueFormulation
    from ._catalogue_api import catalogue_formulation, map_catalogue
    from ._catalogue_exact import enumerate_selections, milp_bound
    from ._catalogue_result import CatalogueDetails, PartLine
    from ._cost import read_mapping_config
    from ._formulation import ExactReference, Explanation, Formulation, pymoo_problem
    from ._nsga import NsgaSettings
    from ._options import check_formulation_options, nsga_settings
    from ._paper import PaperFormulation
    from ._pymoo import FormulationProblem, FormulationRepair, FormulationSampling
    from ._result import MappingDesign, MappingResult, UnitAccuracy
    from ._result_file import design_values, errors_from_result, read_result_file, worst_case_vertex
    from ._tolerance import ToleranceFormulation
    from ._tolerance_options import METRICS
