"""Public names imported on first use: one loader for the package and its stages.

A package lists ``{public name: private module}`` and gets its module ``__getattr__`` and
``__dir__`` from :func:`lazy_names`, so that a name's module (and what it imports) loads only
when the name is first asked for, and is then kept in the package's namespace.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterable, Mapping
from typing import Any

__all__ = ["lazy_names"]


def lazy_names(
    namespace: dict[str, Any], names: Mapping[str, str], subpackages: Iterable[str] = ()
) -> tuple[Callable[[str], Any], Callable[[], list[str]]]:
    """A package's ``__getattr__`` and ``__dir__`` for names imported on first use.

    Args:
        namespace: The package's ``globals()`` (its ``__name__`` and ``__all__``).
        names: ``{public name: the module, relative to the package, that defines it}``.
        subpackages: Subpackages reachable as attributes (imported on first use too).

    Returns:
        ``(__getattr__, __dir__)``, to be assigned in the package.
    """
    package, subpackages = namespace["__name__"], tuple(subpackages)

    def getattr_(name: str) -> Any:
        if name in names:
            value = getattr(importlib.import_module(f".{names[name]}", package), name)
            namespace[name] = value
            return value
        if name in subpackages:
            return importlib.import_module(f".{name}", package)
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def dir_() -> list[str]:
        return sorted([*namespace["__all__"], *subpackages])

    return getattr_, dir_
