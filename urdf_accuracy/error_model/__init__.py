"""Stage 2, the error model: the error parameters of a machine and the error vector's layout.

Groups: six error motions per unit, location errors of the axis lines, polynomial error
motions, assembly errors of fixed joints, and measured error tables (data, not parameters).
:func:`build_error_model` is the one place that orders the vector (SI: m and rad).

The names are imported on first use (a module of the package, and what it imports, only
when one of its names is asked for), so that a command that reads no catalogue loads none
of the catalogue's modules.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_names

#: ``{public name: the private module that defines it}``.
_NAMES: dict[str, str] = {
    "AssemblyJoint": "_assembly",
    "COMPONENTS": "_parameters",
    "Catalogue": "_catalogue",
    "ComponentKind": "_catalogue",
    "ErrorModel": "_layout",
    "ErrorParameter": "_parameters",
    "ErrorTable": "_tables",
    "GROUPS": "_parameters",
    "Grade": "_catalogue",
    "PartOptions": "_catalogue_model",
    "WaitingPart": "_catalogue_model",
    "apply_assembly_errors": "_assembly",
    "axis_index": "_catalogue_model",
    "build_error_model": "_layout",
    "catalogue_label": "_catalogue",
    "catalogue_parts": "_catalogue_model",
    "catalogue_template": "_catalogue_template",
    "default_catalogue_path": "_catalogue",
    "error_vector": "_vectors",
    "errors_table": "_vectors",
    "grade_tolerances": "_catalogue_model",
    "load_errors": "_vectors",
    "normalized_position": "_polynomials",
    "parameter_rows": "_vectors",
    "part_options": "_catalogue_model",
    "read_catalogue": "_catalogue",
    "read_error_table": "_tables",
    "read_errors_file": "_vectors",
    "read_quotes": "_catalogue_prices",
    "toml_from_errors": "_vectors",
    "transport_bound": "_catalogue_model",
    "unit_position": "_polynomials",
}

__all__ = [
    "COMPONENTS",
    "GROUPS",
    "AssemblyJoint",
    "Catalogue",
    "ComponentKind",
    "ErrorModel",
    "ErrorParameter",
    "ErrorTable",
    "Grade",
    "PartOptions",
    "WaitingPart",
    "apply_assembly_errors",
    "axis_index",
    "build_error_model",
    "catalogue_label",
    "catalogue_parts",
    "catalogue_template",
    "default_catalogue_path",
    "error_vector",
    "errors_table",
    "grade_tolerances",
    "load_errors",
    "normalized_position",
    "parameter_rows",
    "part_options",
    "read_catalogue",
    "read_error_table",
    "read_errors_file",
    "read_quotes",
    "toml_from_errors",
    "transport_bound",
    "unit_position",
]


__getattr__, __dir__ = lazy_names(globals(), _NAMES)


if TYPE_CHECKING:  # for type checkers and IDEs: the same names, eagerly
    from ._assembly import AssemblyJoint, apply_assembly_errors
    from ._catalogue import (
        Catalogue,
        ComponentKind,
        Grade,
        catalogue_label,
        default_catalogue_path,
        read_catalogue,
    )
    from ._catalogue_model import (
        PartOptions,
        WaitingPart,
        axis_index,
        catalogue_parts,
        grade_tolerances,
        part_options,
        transport_bound,
    )
    from ._catalogue_prices import read_quotes
    from ._catalogue_template import catalogue_template
    from ._layout import ErrorModel, build_error_model
    from ._parameters import COMPONENTS, GROUPS, ErrorParameter
    from ._polynomials import normalized_position, unit_position
    from ._tables import ErrorTable, read_error_table
    from ._vectors import (
        error_vector,
        errors_table,
        load_errors,
        parameter_rows,
        read_errors_file,
        toml_from_errors,
    )
