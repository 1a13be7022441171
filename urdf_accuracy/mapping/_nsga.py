"""NSGA-II (Deb et al. 2002) on arrays: the whole population in a few numpy calls.

The algorithm is pymoo's NSGA2 as the package configured it before (and the paper's):
binary tournaments (constraint violation, then Pareto dominance, then crowding distance),
simulated binary crossover (SBX, per mating with ``crossover_prob``, per variable with
probability 1/2, distribution index ``crossover_eta``), polynomial mutation (per variable with
``mutation_prob``, index ``mutation_eta``), the formulation's repair, duplicates replaced, and
survival by non-dominated rank and crowding distance among the feasible designs, then by
constraint violation. The bookkeeping is a handful of array operations per generation, so
that the evaluation and the repair are what a run costs. The initial population counts as
generation 1: a run evaluates ``pop * gen`` designs.

Variables are searched normalised, ``x = lower + u (search_upper - lower)`` with u in
[0, 1], over the formulation's searched variables only (those not in ``fixed``, which stay
at their value in ``anchor()``). The initial population is drawn uniformly in the box and
every infeasible draw is pulled towards the feasible anchor just far enough to be feasible,
times a uniform factor: where the constraints are convex (``convex_constraints``), the segment
from the anchor to a point meeting them meets them too. Where they are not (the catalogue's
rounded grades), the draws stay uniform, the anchor the first of them, as pymoo's integer
sampling with the tightest design first: pulling them all towards the anchor would crowd the
population at the tightest grades.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, TextIO

import numpy as np

if TYPE_CHECKING:
    from ._formulation import Formulation


@dataclass(frozen=True)
class NsgaSettings:
    """NSGA-II settings (defaults: the paper's).

    Attributes:
        pop: Population size.
        gen: Number of generations (the initial population is generation 1).
        seed: Random seed.
        crossover_prob: SBX probability per mating.
        crossover_eta: SBX distribution index.
        mutation_prob: Polynomial mutation probability per variable.
        mutation_eta: Polynomial mutation distribution index.
        sampling: ``"feasible"`` (inside the feasible region) or ``"random"`` (uniform).
    """

    pop: int = 16
    gen: int = 30
    seed: int = 0
    crossover_prob: float = 0.9
    crossover_eta: float = 20.0
    mutation_prob: float = 0.1
    mutation_eta: float = 20.0
    sampling: str = "feasible"

    def to_dict(self) -> dict[str, object]:
        """JSON-ready settings."""
        return dict(self.__dict__)


@dataclass(frozen=True, eq=False)
class NsgaOutcome:
    """The final non-dominated feasible designs.

    Attributes:
        X: Designs, shape (K, N), in the formulation's units, in order of the first objective.
        F: Objectives, shape (K, 2).
        G: Constraints, shape (K, m).
        evaluations: Designs evaluated.
        generations: Generations run.
    """

    X: np.ndarray
    F: np.ndarray
    G: np.ndarray
    evaluations: int
    generations: int

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, NsgaOutcome):
            return NotImplemented
        return all(
            np.array_equal(getattr(self, f), getattr(other, f)) for f in self.__dataclass_fields__
        )

    __hash__ = None  # type: ignore[assignment]


#: Seconds a run goes before its progress line appears.
PROGRESS_DELAY = 2.0


def progress_stream(progress: bool | None) -> TextIO | None:
    """Stderr when progress is wanted: True, or None and stderr is a terminal."""
    if progress is None:
        progress = sys.stderr.isatty()
    return sys.stderr if progress else None


class _Progress:
    """One updating line on a terminal after the first seconds of a run."""

    def __init__(self, total: int, stream: TextIO | None):
        self.total, self.stream = total, stream
        self.start = time.perf_counter()
        self.shown = False

    def show(self, generation: int, evaluations: int) -> None:
        if self.stream is None:
            return
        elapsed = time.perf_counter() - self.start
        if elapsed < PROGRESS_DELAY and not self.shown:
            return
        self.shown = True
        self.stream.write(
            f"\rNSGA-II: generation {generation}/{self.total}, "
            f"{evaluations} evaluations, {elapsed:.1f} s"
        )
        if generation >= self.total:
            self.stream.write("\n")
        self.stream.flush()


class _Space:
    """The searched variables, normalised, and the way back to full designs."""

    def __init__(self, formulation: Formulation):
        self.f = formulation
        self.base = formulation.anchor().astype(float)
        self.index = np.flatnonzero(~np.asarray(formulation.fixed, bool))
        self.lower = formulation.lower[self.index]
        span = formulation.search_upper[self.index] - self.lower
        self.span = span
        self.safe = np.where(span > 0, span, 1.0)
        self._template: np.ndarray | None = None  # the base, one row per design

    def designs(self, U: np.ndarray) -> np.ndarray:
        template = self._template
        if template is None or len(template) != len(U):
            template = self._template = np.tile(self.base, (len(U), 1))
        X = template.copy()
        X[:, self.index] = self.lower + U * self.span
        return X

    def normalised(self, X: np.ndarray) -> np.ndarray:
        return np.clip((X[:, self.index] - self.lower) / self.safe, 0.0, 1.0)


def run_nsga(
    formulation: Formulation,
    settings: NsgaSettings,
    progress: bool | None = None,
    initial: np.ndarray | None = None,
) -> NsgaOutcome:
    """Run NSGA-II on a formulation (on pymoo's kernels, see :mod:`._operators`).

    The result is the archive of the run: every non-dominated feasible design evaluated
    (at most :data:`ARCHIVE_FACTOR` times the population, thinned by crowding distance).

    Args:
        formulation: The formulation (see :class:`._formulation.Formulation`).
        settings: The algorithm's settings.
        progress: Show progress on stderr (None: when stderr is a terminal).
        initial: Designs to start from (shape (pop, N), the formulation's units) instead of
            sampling.

    Returns:
        The non-dominated feasible designs of the final population (none if no feasible one).
    """
    from ._archive import Archive
    from ._operators import offspring, survival, violation

    rng = np.random.default_rng(settings.seed)
    space = _Space(formulation)
    pop, n = settings.pop, len(space.index)
    progress_line = _Progress(settings.gen, progress_stream(progress))
    X = formulation.repair(space.designs(initial_population(space, settings, rng, initial)), rng)
    F, G = formulation.evaluate(X)
    U, CV, evaluations = space.normalised(X), violation(G), len(X)
    archive = Archive(ARCHIVE_FACTOR * pop)
    archive.add(X, F, G, CV)
    kept, _, crowd = survival(F, CV, len(X))  # ranks and crowding, once per generation
    F, U, CV = F[kept], U[kept], CV[kept]  # the population: what breeding and survival read
    progress_line.show(1, evaluations)
    for generation in range(2, settings.gen + 1):
        children = offspring(U, F, CV, crowd, settings, rng, n)
        Xc = formulation.repair(space.designs(children), rng)
        Fc, Gc = formulation.evaluate(Xc)
        CVc = violation(Gc)
        evaluations += len(Xc)
        archive.add(Xc, Fc, Gc, CVc)
        F, U = np.vstack([F, Fc]), np.vstack([U, space.normalised(Xc)])
        CV = np.concatenate([CV, CVc])
        kept, _, crowd = survival(F, CV, pop)
        F, U, CV = F[kept], U[kept], CV[kept]
        progress_line.show(generation, evaluations)
    Xe = formulation.exact_designs()
    if len(Xe):  # designs of an exact method compete for the front (see the protocol)
        Fe, Ge = formulation.evaluate(Xe)
        evaluations += len(Xe)
        archive.add(Xe, Fe, Ge, violation(Ge))
    return outcome_of(archive, evaluations, settings.gen)


def initial_population(
    space: _Space, settings: NsgaSettings, rng: np.random.Generator, initial=None
) -> np.ndarray:
    """The first population, normalised (see the module docstring), shape (pop, n)."""
    formulation, pop, n = space.f, settings.pop, len(space.index)
    if initial is not None:
        return space.normalised(np.atleast_2d(np.asarray(initial, float)))
    if settings.sampling == "feasible" and formulation.convex_constraints:
        return feasible_samples(space, pop, rng)
    U = rng.random((pop, n))
    if settings.sampling == "feasible":
        U[0] = space.normalised(formulation.anchor()[None])[0]
    return U


def outcome_of(archive, evaluations: int, generations: int) -> NsgaOutcome:
    """The outcome of a run from its archive (sorted by the first objective)."""
    if archive.X is None:
        raise ValueError("no design was evaluated")
    return NsgaOutcome(archive.X, archive.F, archive.G, evaluations, generations)


#: The archive of non-dominated designs holds this many times the population at most.
ARCHIVE_FACTOR = 5


def feasible_samples(space: _Space, n: int, rng: np.random.Generator) -> np.ndarray:
    """N normalised designs inside the feasible region (see the module docstring)."""
    f = space.f
    anchor = space.normalised(f.anchor()[None])[0]
    U = rng.random((n, len(space.index)))
    _, G = f.evaluate(space.designs(U))
    _, G0 = f.evaluate(space.designs(anchor[None]))
    # g(anchor + s (u - anchor)) <= (1 - s) g0 + s g(u) <= 0 for s <= g0 / (g0 - g(u)).
    with np.errstate(divide="ignore", invalid="ignore"):
        limits = np.where(G > 0, G0 / (G0 - G), np.inf)
    s = np.minimum(limits.min(axis=1), 1.0)
    infeasible = s < 1.0
    s[infeasible] *= rng.random(int(infeasible.sum()))
    U = anchor + s[:, None] * (U - anchor)
    U[0] = anchor  # the anchor itself: for the tolerance formulation the tightest extreme
    return U
