"""The NSGA-II driver (pymoo): vectorised evaluation, sampling inside the feasible region.

pymoo works on normalised variables ``u`` in [0, 1]^N, ``x = lower + u (search_upper - lower)``
(``search_upper``: the upper bounds, tightened where the constraints allow no more); a
formulation evaluates the whole population in one numpy call (its ``evaluate(X)`` with X of
shape (pop, N)). The initial population is drawn uniformly in the box and every infeasible
draw is pulled towards a feasible anchor design just far enough to be feasible, times a
uniform factor: the constraints are convex, so the segment from the anchor to a point meeting
them meets them too. Variables that change no constrained quantity are set to their upper
bound (their cheapest value) by a repair step, which can only improve a design.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from typing import Protocol, TextIO

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.callback import Callback
from pymoo.core.problem import Problem
from pymoo.core.repair import Repair
from pymoo.core.sampling import Sampling
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.optimize import minimize


class Formulation(Protocol):
    """What the driver needs of a formulation."""

    objective_names: tuple[str, str]
    lower: np.ndarray
    upper: np.ndarray
    search_upper: np.ndarray
    n_constraints: int
    free: np.ndarray

    def evaluate(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Objectives (pop, 2) and constraints (pop, m) of designs (pop, N)."""

    def anchor(self) -> np.ndarray:
        """A feasible design, shape (N,)."""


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
        X: Designs, shape (K, N), in the formulation's units.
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


class _Problem(Problem):
    def __init__(self, formulation: Formulation):
        self.formulation = formulation
        self.span = formulation.search_upper - formulation.lower
        super().__init__(
            n_var=len(formulation.lower),
            n_obj=2,
            n_ieq_constr=formulation.n_constraints,
            xl=0.0,
            xu=1.0,
        )

    def designs(self, U: np.ndarray) -> np.ndarray:
        return self.formulation.lower + np.asarray(U) * self.span

    def _evaluate(self, U, out, *args, **kwargs):
        F, G = self.formulation.evaluate(self.designs(U))
        out["F"], out["G"] = F, G


class _FeasibleSampling(Sampling):
    def _do(self, problem, n_samples, *args, random_state=None, **kwargs):
        return feasible_samples(problem, n_samples, random_state)


def feasible_samples(problem: _Problem, n: int, rng: np.random.Generator) -> np.ndarray:
    """N normalised designs inside the feasible region (see the module docstring)."""
    f = problem.formulation
    anchor = (f.anchor() - f.lower) / np.where(problem.span > 0, problem.span, 1.0)
    U = rng.random((n, problem.n_var))
    U[:, f.free] = 1.0
    _, G = f.evaluate(problem.designs(U))
    _, G0 = f.evaluate(problem.designs(anchor[None]))
    # g(anchor + s (u - anchor)) <= (1 - s) g0 + s g(u) <= 0 for s <= g0 / (g0 - g(u)).
    with np.errstate(divide="ignore", invalid="ignore"):
        limits = np.where(G > 0, G0 / (G0 - G), np.inf)
    s = np.minimum(limits.min(axis=1), 1.0)
    infeasible = s < 1.0
    s[infeasible] *= rng.random(int(infeasible.sum()))
    U = anchor + s[:, None] * (U - anchor)
    U[0] = anchor  # the anchor itself: for the tolerance formulation the tightest extreme
    return U


class _FreeRepair(Repair):
    def _do(self, problem, X, random_state=None, **kwargs):
        U = np.array(X, dtype=float)
        f = problem.formulation
        U[:, f.free] = 1.0
        loosen = getattr(f, "loosen", None)
        if loosen is not None:
            span = np.where(problem.span > 0, problem.span, 1.0)
            U = np.clip((loosen(problem.designs(U), random_state) - f.lower) / span, 0.0, 1.0)
        return U


#: Seconds a run goes before its progress line appears.
PROGRESS_DELAY = 2.0


class _Progress(Callback):
    """One updating line on a terminal after the first seconds of a run."""

    def __init__(self, total: int, stream: TextIO | None):
        super().__init__()
        self.total, self.stream, self.delay = total, stream, PROGRESS_DELAY
        self.start = time.perf_counter()
        self.shown = False

    def notify(self, algorithm):
        if self.stream is None:
            return
        elapsed = time.perf_counter() - self.start
        if elapsed < self.delay and not self.shown:
            return
        self.shown = True
        self.stream.write(
            f"\rNSGA-II: generation {algorithm.n_gen}/{self.total}, "
            f"{algorithm.evaluator.n_eval} evaluations, {elapsed:.1f} s"
        )
        if algorithm.n_gen >= self.total:
            self.stream.write("\n")
        self.stream.flush()


def progress_stream(progress: bool | None) -> TextIO | None:
    """Stderr when progress is wanted: True, or None and stderr is a terminal."""
    if progress is None:
        progress = sys.stderr.isatty()
    return sys.stderr if progress else None


def run_nsga(
    formulation: Formulation,
    settings: NsgaSettings,
    progress: bool | None = None,
    initial: np.ndarray | None = None,
) -> NsgaOutcome:
    """Run NSGA-II on a formulation.

    Args:
        formulation: The formulation.
        settings: The algorithm's settings.
        progress: Show progress on stderr (None: when stderr is a terminal).
        initial: Designs to start from (shape (pop, N), the formulation's units) instead of
            sampling.

    Returns:
        The non-dominated feasible designs of the final population (none if no feasible one).
    """
    problem = _Problem(formulation)
    if initial is not None:
        sampling = (np.asarray(initial) - formulation.lower) / np.where(
            problem.span > 0, problem.span, 1.0
        )
    elif settings.sampling == "feasible":
        sampling = _FeasibleSampling()
    else:
        from pymoo.operators.sampling.rnd import FloatRandomSampling

        sampling = FloatRandomSampling()
    algorithm = NSGA2(
        pop_size=settings.pop,
        sampling=sampling,
        crossover=SBX(prob=settings.crossover_prob, eta=settings.crossover_eta),
        mutation=PM(prob=1.0, prob_var=settings.mutation_prob, eta=settings.mutation_eta),
        repair=_FreeRepair(),
        eliminate_duplicates=True,
    )
    callback = _Progress(settings.gen, progress_stream(progress))
    result = minimize(
        problem,
        algorithm,
        ("n_gen", settings.gen),
        seed=settings.seed,
        callback=callback,
        verbose=False,
        save_history=False,
    )
    evaluations = int(result.algorithm.evaluator.n_eval)
    opt = result.opt
    feasible = (
        (opt.get("CV").reshape(-1) <= 0.0) if opt is not None and len(opt) else np.zeros(0, bool)
    )
    if not feasible.any():
        n = problem.n_var
        return NsgaOutcome(
            np.zeros((0, n)),
            np.zeros((0, 2)),
            np.zeros((0, formulation.n_constraints)),
            evaluations,
            int(result.algorithm.n_gen),
        )
    U = opt.get("X")[feasible]
    X = problem.designs(U)
    F, G = formulation.evaluate(X)
    order = np.lexsort((F[:, 1], F[:, 0]))
    return NsgaOutcome(X[order], F[order], G[order], evaluations, int(result.algorithm.n_gen))
