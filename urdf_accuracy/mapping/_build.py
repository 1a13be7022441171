"""The registry of formulations: built by name from their options.

Every registered class has ``OPTIONS`` (the names of the options it takes, beyond the run's
settings) and ``from_options(machine, options, seed=..., source=...)``, which checks and
parses them (SI numbers, or strings with units) and returns the formulation. Each class
holds its own builder (the tolerance and catalogue ones read their options through
:mod:`._tolerance_options` and :mod:`._catalogue_options`); this module only names them, so
the imports run one way: the registry imports the formulations, never the reverse.

The shipped classes are imported when first looked up (``FORMULATIONS["tolerance"]``), so
that a run of one formulation loads none of the others' modules (the catalogue's reads
catalogues and prices); a class registered by a user is stored as given.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator, MutableMapping

#: ``{name: (private module, class name)}`` of the shipped formulations, in their order.
_SHIPPED = {
    "paper": ("._paper", "PaperFormulation"),
    "tolerance": ("._tolerance", "ToleranceFormulation"),
    "catalogue": ("._catalogue", "CatalogueFormulation"),
}


class FormulationRegistry(MutableMapping):
    """``{name: formulation class}``, the shipped classes imported on first look-up.

    A mapping like a dict (in the order of registration; ``FORMULATIONS["mine"] = Mine``
    registers a class); only a value read imports its module.
    """

    def __init__(self, shipped: dict[str, tuple[str, str]]):
        self._entries: dict[str, type | tuple[str, str]] = dict(shipped)

    def __getitem__(self, name: str) -> type:
        entry = self._entries[name]
        if isinstance(entry, tuple):
            module, attribute = entry
            entry = getattr(importlib.import_module(module, __package__), attribute)
            self._entries[name] = entry
        return entry

    def __setitem__(self, name: str, cls: type) -> None:
        self._entries[name] = cls

    def __delitem__(self, name: str) -> None:
        del self._entries[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __repr__(self) -> str:
        return f"FormulationRegistry({list(self._entries)})"


#: The formulations built by name.
FORMULATIONS: FormulationRegistry = FormulationRegistry(_SHIPPED)
