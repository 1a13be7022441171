"""The browser view: the machine, nominal and perturbed, and its error screws in meshcat.

meshcat is imported only when a view is drawn.
"""

from ._ghost import nominal_link_placements, perturbed_link_placements
from ._result import errors_from_result, read_result_file
from ._show import View, show

__all__ = [
    "View",
    "errors_from_result",
    "nominal_link_placements",
    "perturbed_link_placements",
    "read_result_file",
    "show",
]
