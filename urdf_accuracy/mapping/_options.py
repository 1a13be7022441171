"""The checks of the mapping's options, in one place (the API and the command line call them).

Each check raises :class:`~urdf_accuracy.exceptions.MappingConfigError` naming the setting
and what would be valid; the command line renames the setting to the option typed.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ..exceptions import MappingConfigError
from ._checks import check_choice  # also the API's (it imports it from here)
from ._cost import check_positive
from ._nsga import NsgaSettings

SELECTIONS = ("cheapest", "knee")
SAMPLINGS = ("feasible", "random")


def check_formulation(name: object) -> str:
    """A registered formulation's name."""
    from ._build import FORMULATIONS

    if name not in FORMULATIONS:
        raise MappingConfigError(
            "formulation", name, f"no formulation {name!r}; valid: {', '.join(FORMULATIONS)}"
        )
    return str(name)


def check_formulation_options(
    formulation: str, given: Mapping[str, object], labels: Mapping[str, str] | None = None
) -> None:
    """Refuse an option the formulation does not use (it would be silently ignored).

    Args:
        formulation: A registered formulation's name.
        given: ``{option: value}``; None means not given.
        labels: ``{option: name in messages}`` (the command line's option names).

    Raises:
        MappingConfigError: An unknown formulation, or an option given that only another
            formulation takes.
    """
    from ._build import FORMULATIONS

    check_formulation(formulation)
    own = FORMULATIONS[formulation].OPTIONS
    for option, value in given.items():
        if value is None or option in own:
            continue
        owners = [name for name, cls in FORMULATIONS.items() if option in cls.OPTIONS]
        owner = owners[0] if owners else "another"
        besides = "".join(f", besides the {other} formulation" for other in owners[1:])
        label = (labels or {}).get(option, option)
        raise MappingConfigError(
            label,
            value,
            f"is an option of the {owner} formulation only{besides}; the {formulation} "
            f"formulation does not use it (drop it, or choose the {owner} formulation)",
        )


def _whole(name: str, value: object, least: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
        what = "a positive whole number" if least == 1 else f"a whole number >= {least}"
        raise MappingConfigError(name, value, f"must be {what}")
    return int(value)


def nsga_settings(
    pop: object,
    gen: object,
    seed: object = 0,
    crossover_prob: object = 0.9,
    crossover_eta: object = 20.0,
    mutation_prob: object = 0.1,
    mutation_eta: object = 20.0,
    sampling: object = "feasible",
) -> NsgaSettings:
    """Checked NSGA-II settings.

    Raises:
        MappingConfigError: A population below 4, generations below 1, a negative seed, a
            probability outside [0, 1], a non-positive distribution index, an unknown
            sampling.
    """
    pop, gen = _whole("population", pop, 1), _whole("generations", gen, 1)
    if pop < 4:
        raise MappingConfigError("population", pop, "NSGA-II needs a population of at least 4")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise MappingConfigError("seed", seed, "must be a whole number >= 0")
    for name, value in (
        ("crossover probability", crossover_prob),
        ("mutation probability", mutation_prob),
    ):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value <= 1:
            raise MappingConfigError(name, value, "must be a number between 0 and 1")
    for name, value in (("crossover eta", crossover_eta), ("mutation eta", mutation_eta)):
        check_positive(value, name, None, None)
    return NsgaSettings(
        pop=pop,
        gen=gen,
        seed=int(seed),
        crossover_prob=float(crossover_prob),  # type: ignore[arg-type]
        crossover_eta=float(crossover_eta),  # type: ignore[arg-type]
        mutation_prob=float(mutation_prob),  # type: ignore[arg-type]
        mutation_eta=float(mutation_eta),  # type: ignore[arg-type]
        sampling=check_choice("sampling", sampling, SAMPLINGS),
    )


def check_levels(value: object) -> int:
    """The number of levels of the exact reference (a positive whole number)."""
    return _whole("reference levels", value, 1)
