"""The browser view: the machine, nominal and perturbed, and its error screws in meshcat.

meshcat is imported only when a view is drawn.
"""

from ._ghost import nominal_link_placements, perturbed_link_placements
from ._show import View, show

__all__ = [
    "View",
    "nominal_link_placements",
    "perturbed_link_placements",
    "show",
]
