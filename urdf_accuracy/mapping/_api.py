"""``map_accuracy``: from a machine and an accuracy target to the Pareto front and a design."""

from __future__ import annotations

import os
import time
from collections.abc import Mapping, Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from .._blas import one_blas_thread
from .._provenance import machine_files, machine_record
from ..exceptions import MappingConfigError
from ..machine import Machine, load_machine
from ._build import FORMULATIONS
from ._formulation import Formulation
from ._nsga import NsgaSettings, run_nsga
from ._options import (
    SELECTIONS,
    check_choice,
    check_formulation,
    check_formulation_options,
    check_levels,
    nsga_settings,
)
from ._result import MappingDesign, MappingResult, UnitAccuracy

#: Levels of the exact reference front by default.
REFERENCE_LEVELS = 200


def map_accuracy(
    machine: Machine | str | os.PathLike,
    formulation: str | Formulation = "tolerance",
    settings: NsgaSettings | object | None = None,
    *,
    target: float | str | None = None,
    orientation_target: float | str | None = None,
    metric: str | None = None,
    bounds: Mapping[str, Sequence[object]] | None = None,
    cost: Mapping[str, object] | None = None,
    poses: int | Sequence[Mapping[str, object]] | None = None,
    corners: bool | None = None,
    positions: Mapping[str, object] | None = None,
    f1: str | None = None,
    catalogue: str | os.PathLike | None = None,
    prices: str | os.PathLike | None = None,
    exact: bool | None = None,
    time_limit: float | None = None,
    pop: int | None = None,
    gen: int | None = None,
    seed: int | None = None,
    crossover_prob: float | None = None,
    crossover_eta: float | None = None,
    mutation_prob: float | None = None,
    mutation_eta: float | None = None,
    sampling: str | None = None,
    select: str = "cheapest",
    reference_levels: int = REFERENCE_LEVELS,
    progress: bool | None = False,
    source: str | None = None,
    algorithm: object | None = None,
) -> MappingResult:
    """Map an accuracy target onto the meta-action units' errors with NSGA-II.

    Composed: ``map_accuracy(machine, ToleranceFormulation.from_options(machine, {...}),
    NsgaSettings(pop=100, gen=200))``, or with any pymoo algorithm instance as the settings
    (``NSGA2(pop_size=100)``, ``SMSEMOA()``; see :mod:`._pymoo`). The keywords below are the
    convenience form of the same: formulation options with a formulation name, NSGA-II
    settings without a settings object.

    Args:
        machine: The machine, or the path of its URDF.
        formulation: ``"tolerance"`` (physically consistent: tolerances, worst case over the
            tolerance box and the workspace, position accuracy in m), ``"paper"`` (Zhou et
            al. 2020 as written, in the paper's units mm and rad), ``"catalogue"`` (one
            catalogue grade per precision part named in the sidecar, continuous tolerances
            for the other parameters, as the tolerance formulation's), or a formulation object
            (:class:`~urdf_accuracy.mapping.Formulation`; then the formulation options
            below must not be given).
        target: Tolerance and catalogue: the worst-case position accuracy (a length; default
            20 um), in the metric. Paper: dE, a length whose value in mm bounds m_E in rad (default
            0.005 mm).
        orientation_target: Tolerance: bound of the worst-case orientation error (an angle);
            None leaves it free.
        metric: Tolerance: ``"axis"`` (default: the largest worst-case component of the tool
            position error along the workpiece axes) or ``"distance"`` (the worst-case
            length ``|dp|``, an upper bound at most 1.0 % above the exact value).
        bounds: ``{"length": (lower, upper), "angle": (lower, upper)}``, SI numbers or strings
            with units. Defaults: tolerance (1 um, 50 um) and (1 urad, 100 urad); paper
            (0, 0.005 mm) and (1e-9, 0.005 rad): the paper's bounds are open, ``0 < x_i``,
            and its formulas divide by the angles.
        cost: Tolerance (and the catalogue's continuous tolerances): ``{"length": {"a": ..,
            "b": ..}, "angle": {...}, "<joint>": {"length": {...}, "angle": {...}},
            "<joint>.<component>": {"a": .., "b": ..}}``, over the machine's sidecar [cost]
            tables, over the defaults a = 1, b = 10 um (lengths), 20 urad (angles). Paper:
            ``{"a": 1.2, "b": "1.6mm"}``.
        poses: Tolerance and catalogue: the number of random poses (drawn with ``seed``)
            besides the corners of the joint limits (default 100), or the poses themselves
            ``[{joint: value}]``.
        corners: Tolerance and catalogue: include the corners of the joint limits (default
            True).
        positions: Paper: the pose (default home).
        f1: Paper: ``"paper"`` (the default) for ``(t_x + t_y + t_z) / m_E`` or ``"axial"``
            for eq. (12)'s d_E of the first-order twist.
        catalogue: Catalogue: a user catalogue file over the shipped one (the parts are
            named in the machine's sidecar; see docs/catalogue.md).
        prices: Catalogue: supplier quotes (TOML or CSV: kind, grade, size, price, with a
            currency) over the catalogues' prices.
        exact: Catalogue: compute the exact reference, the enumeration of every grade
            combination where that is exact and small, else the MILP lower bound (default
            True).
        time_limit: Catalogue: seconds the MILP bound may take (default 60).
        (An option of another formulation than the one chosen is an error, not ignored.)
        settings: :class:`~urdf_accuracy.mapping.NsgaSettings` (then the NSGA-II keywords
            below must not be given) or a pymoo algorithm instance (the same as
            ``algorithm``); None: the keywords, else the defaults.
        pop: NSGA-II population (the formulation's default: paper 16, tolerance 200,
            catalogue 100).
        gen: NSGA-II generations (paper 30, tolerance 200, catalogue 100); with a pymoo
            algorithm its number of generations.
        seed: Random seed (of NSGA-II and of the poses; default 0).
        crossover_prob: SBX probability per mating (0.9).
        crossover_eta: SBX distribution index (20).
        mutation_prob: Polynomial mutation probability per variable (0.1).
        mutation_eta: Polynomial mutation distribution index (20).
        sampling: ``"feasible"`` (inside the feasible region) or ``"random"``.
        select: ``"cheapest"`` (the cheapest design meeting the target, the default) or
            ``"knee"`` (the knee of the front).
        reference_levels: Accuracy levels of the exact reference front.
        progress: Show progress on stderr (None: when stderr is a terminal).
        source: Where the cost and bounds came from (a file), named in errors.
        algorithm: A pymoo algorithm instance (``pymoo.core.algorithm.Algorithm``: NSGA2,
            SMS-EMOA, ...) run for ``gen`` generations with ``seed`` on the formulation as a
            pymoo problem (:class:`._pymoo.FormulationProblem`; the formulation's repair and
            feasible sampling installed where the algorithm has pymoo's defaults) instead of
            the package's loop; its archive of non-dominated feasible designs makes the
            result as the loop's does.

    Returns:
        The result: Pareto set and front, selected design with its reasons (bound statuses,
        binding poses and axes, marginal cost), unit table, evaluations, settings; for the
        tolerance formulation also the poses, the exact reference front, the exact optimum
        at the target and the hypervolume ratio.

    Raises:
        MappingConfigError: An unknown formulation or option, an option of another
            formulation, an NSGA-II keyword beside a settings object or an algorithm, an
            algorithm that is not a pymoo algorithm instance, a non-positive a or b, a lower
            bound above the upper, a non-positive target or population.
        ParameterNotFound: An unknown parameter or unit name in the cost configuration.
        InfeasibleTarget: No design within the bounds meets the target (the message gives the
            best accuracy reachable at the tightest bounds).
    """
    start = time.perf_counter()
    options = {
        "target": target,
        "orientation_target": orientation_target,
        "metric": metric,
        "bounds": bounds,
        "cost": cost,
        "poses": poses,
        "corners": corners,
        "positions": positions or None,
        "f1": f1,
        "catalogue": catalogue,
        "prices": prices,
        "exact": exact,
        "time_limit": time_limit,
    }
    select = check_choice("select", select, SELECTIONS)
    levels = check_levels(reference_levels)
    if isinstance(formulation, str):
        check_formulation(formulation)
        check_formulation_options(formulation, options)
    else:
        _refuse_given(options, "is set in the formulation object given; give it there, not here")
    keywords = {
        "pop": pop,
        "gen": gen,
        "seed": seed,
        "crossover_prob": crossover_prob,
        "crossover_eta": crossover_eta,
        "mutation_prob": mutation_prob,
        "mutation_eta": mutation_eta,
        "sampling": sampling,
    }
    if algorithm is not None and settings is not None:
        raise MappingConfigError(
            "algorithm", type(algorithm).__name__, "is given beside settings; give one of them"
        )
    run: NsgaSettings | object
    if settings is not None and not isinstance(settings, NsgaSettings):
        algorithm = settings
    if algorithm is not None:
        from ._pymoo import check_algorithm

        run = check_algorithm(algorithm)
        _refuse_given(
            {k: v for k, v in keywords.items() if k not in ("gen", "seed")},
            "is a setting of the pymoo algorithm given; set it there",
        )
        if gen is not None:
            nsga_settings(4, gen)  # checked as NSGA-II's
        if seed is not None:
            nsga_settings(4, 1, seed)
        seed = 0 if seed is None else seed
    elif isinstance(settings, NsgaSettings):
        _refuse_given(keywords, "is set in the NsgaSettings given; give it there, not here")
        run = settings
        seed = settings.seed
    else:
        # Checked before any work; a population or generations not given are the formulation's.
        defaults = NsgaSettings()
        given = {k: getattr(defaults, k) if v is None else v for k, v in keywords.items()}
        run = nsga_settings(
            4 if pop is None else pop, 1 if gen is None else gen, given["seed"],
            given["crossover_prob"], given["crossover_eta"], given["mutation_prob"],
            given["mutation_eta"], given["sampling"],
        )  # fmt: skip
        seed = run.seed
    if not isinstance(machine, Machine):
        machine = load_machine(machine)
    if isinstance(formulation, str):
        formulation = FORMULATIONS[formulation].from_options(
            machine, options, seed=seed, source=source
        )
    if isinstance(run, NsgaSettings) and settings is None:
        run = replace(
            run,
            pop=formulation.default_pop if pop is None else run.pop,
            gen=formulation.default_gen if gen is None else run.gen,
        )
    return run_mapping(
        machine, formulation, run, select, levels, progress, start,
        gen=formulation.default_gen if gen is None else gen, seed=seed,
    )  # fmt: skip


def _refuse_given(given: Mapping[str, object], why: str) -> None:
    """One line naming the first keyword given (not None) that must not be."""
    for name, value in given.items():
        if value is not None:
            raise MappingConfigError(name, value, why)


def run_mapping(
    machine: Machine,
    formulation: Formulation,
    settings: NsgaSettings | object,
    select: str = "cheapest",
    reference_levels: int = REFERENCE_LEVELS,
    progress: bool | None = False,
    start: float | None = None,
    *,
    gen: int | None = None,
    seed: int = 0,
) -> MappingResult:
    """Run NSGA-II on a built formulation, select a design and gather the result.

    Args:
        machine: The machine (named in the settings).
        formulation: The formulation.
        settings: NSGA-II's settings (checked), or a pymoo algorithm instance.
        select: ``"cheapest"`` or ``"knee"``.
        reference_levels: Levels of the exact reference front (where the formulation has one).
        progress: Show progress on stderr (None: when stderr is a terminal).
        start: ``time.perf_counter()`` at the start of the mapping (for the wall time).
        gen: A pymoo algorithm's generations (default: the formulation's).
        seed: A pymoo algorithm's seed.
    """
    start = time.perf_counter() if start is None else start
    # The arrays are small: a second BLAS thread costs more in waiting than it saves.
    with one_blas_thread():
        if isinstance(settings, NsgaSettings):
            outcome = run_nsga(formulation, settings, progress=progress)
            run_settings = settings.to_dict()
        else:
            from ._pymoo import algorithm_settings, run_algorithm

            gen = formulation.default_gen if gen is None else gen
            outcome = run_algorithm(formulation, settings, gen, seed)
            run_settings = algorithm_settings(settings, gen, seed)
        if len(outcome.F) == 0:  # only with sampling="random": feasible sampling has the anchor
            raise MappingConfigError(
                "sampling",
                run_settings.get("sampling", "the algorithm's"),
                f"NSGA-II ended {outcome.generations} generations without a feasible design;"
                " use sampling='feasible' or more generations",
            )
        cost = formulation.objective_names.index("cost")
        selected = knee_index(outcome.F) if select == "knee" else int(np.argmin(outcome.F[:, cost]))
        reference = formulation.reference(reference_levels, outcome.F)
        explanation = formulation.explain(outcome.X[selected], reference)
        extra = {name: _design(formulation, x) for name, x in formulation.special_designs().items()}
        details = formulation.details(outcome.X, selected)
    exact_at_target = None
    if reference is not None and reference.at_target is not None:
        exact_cost = float(reference.at_target["cost"])
        gap = (float(outcome.F[selected, cost]) - exact_cost) / exact_cost * 100.0
        exact_at_target = {**reference.at_target, "gap_percent": gap}
    all_settings = {
        "machine": str(machine.path)
        if machine.path is not None
        else f"URDF text of {machine.name!r}",
        "tool": machine.tool,
        "workpiece": machine.workpiece,
        "formulation": formulation.name,
        **formulation.settings(),
        **run_settings,
        "selection": select,
        "reference_levels": reference_levels if reference is not None else None,
    }
    return MappingResult(
        formulation=formulation.name,
        settings=all_settings,
        objective_names=formulation.objective_names,
        objective_units=dict(formulation.objective_units),
        parameter_names=tuple(p.name for p in formulation.parameters),
        iso_names=tuple(p.iso_name for p in formulation.parameters),
        variable_units=formulation.variable_units,
        pareto_set=formulation.values(outcome.X),
        pareto_front=outcome.F,
        measures=formulation.measures(outcome.X),
        measure_units=dict(formulation.measure_units),
        selected_index=selected,
        selection=select,
        selected_units=tuple(
            UnitAccuracy(**row) for row in formulation.unit_table(outcome.X[selected])
        ),
        evaluations=outcome.evaluations,
        poses=formulation.poses,
        reference_front=None if reference is None else reference.objectives,
        reference_set=None if reference is None else reference.designs,
        hypervolume_ratio=None if reference is None else reference.hypervolume_ratio,
        hypervolume_reference_point=None if reference is None else reference.reference_point,
        target=formulation.target_info(),
        exact_at_target=exact_at_target,
        excluded=formulation.excluded_info(),
        explanation=explanation,
        wall_time=time.perf_counter() - start,
        details=details,
        machine_record=machine_record(machine),
        # absolute: the working folder may change before the result is written
        machine_files=tuple(str(Path(f).resolve()) for f in machine_files(machine)),
        **extra,
    )


def _design(formulation: Formulation, x: np.ndarray) -> MappingDesign:
    """A design evaluated, with its unit table."""
    F, _ = formulation.evaluate(x[None])
    return MappingDesign(
        objectives=dict(zip(formulation.objective_names, F[0].tolist(), strict=True)),
        variables={
            p.name: float(v)
            for p, v in zip(formulation.parameters, formulation.values(x[None])[0], strict=True)
        },
        measures={k: float(v[0]) for k, v in formulation.measures(x[None]).items()},
        units=tuple(UnitAccuracy(**row) for row in formulation.unit_table(x)),
    )


def knee_index(F: np.ndarray) -> int:
    """The knee of a two-objective front: the point farthest from the line of its extremes.

    Objectives are normalised to [0, 1] first; a front of one or two points gives its first.
    """
    F = np.asarray(F, dtype=float)
    if len(F) <= 2:
        return 0
    span = F.max(axis=0) - F.min(axis=0)
    N = (F - F.min(axis=0)) / np.where(span > 0, span, 1.0)
    a, b = N[np.argmin(N[:, 0])], N[np.argmax(N[:, 0])]
    direction = b - a
    length = np.linalg.norm(direction)
    if length == 0:
        return 0
    distance = np.abs(direction[0] * (N[:, 1] - a[1]) - direction[1] * (N[:, 0] - a[0])) / length
    return int(np.argmax(distance))
