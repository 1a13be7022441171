"""The optimiser's loop as it was before issue 18 item 5, frozen for the side-by-side figures.

A verbatim copy of the package's NSGA-II loop on pymoo's kernels at the start of that work:
``run_nsga``, its operators (two rounds of tournaments, SBX and mutation in almost every
generation for the few children that duplicate a parent; survival and crowding per front),
the archive, and the loosening's kernel ``raise_tolerances`` (a strided gather and a masked
division per step). :func:`previous_loop` swaps them into the package for a ``with`` block,
so that ``map_accuracy`` runs the previous loop in-process; nothing in the package calls it.
The space, the initial population and the outcome are the package's (unchanged by that work).
"""

from __future__ import annotations

import contextlib
from typing import TYPE_CHECKING

import numpy as np
from pymoo.operators.crossover.sbx import cross_sbx
from pymoo.operators.mutation.pm import mut_pm

from urdf_accuracy.mapping import _api, _loosen
from urdf_accuracy.mapping._nsga import (
    ARCHIVE_FACTOR,
    _Progress,
    _Space,
    initial_population,
    outcome_of,
    progress_stream,
)

try:
    from pymoo.functions.compiled.non_dominated_sorting import efficient_non_dominated_sort
except ImportError:  # pragma: no cover - pymoo installed without its compiled kernels
    from pymoo.functions.standard.non_dominated_sorting import efficient_non_dominated_sort

if TYPE_CHECKING:
    from urdf_accuracy.mapping._formulation import Formulation
    from urdf_accuracy.mapping._nsga import NsgaOutcome, NsgaSettings


@contextlib.contextmanager
def previous_loop():
    """The previous loop and loosening kernel in the package for the block (then restored).

    With the repair of that time (``_previous_repair.py``: few rows went through
    ``loosen_checked`` and so through this kernel too).
    """
    from _previous_repair import previous_repair

    saved = _api.run_nsga, _loosen.raise_tolerances
    _api.run_nsga, _loosen.raise_tolerances = previous_loop_run_nsga, raise_tolerances
    try:
        with previous_repair(raise_tolerances):
            yield
    finally:
        _api.run_nsga, _loosen.raise_tolerances = saved


#: The rank of an infeasible design (after every feasible front).
INFEASIBLE_RANK = np.iinfo(np.int64).max // 2


def violation(G: np.ndarray) -> np.ndarray:
    """Total constraint violation of each design, shape (pop,)."""
    return np.clip(G, 0.0, None).sum(axis=1)


def pareto_fronts(F: np.ndarray) -> list[np.ndarray]:
    """The non-dominated fronts of points (shape (n, 2)), best first (pymoo's kernel).

    Equal points share a front.
    """
    if not len(F):
        return []
    fronts = efficient_non_dominated_sort(F.astype(float))
    return [np.asarray(front, dtype=np.intp) for front in fronts]


def pareto_ranks(F: np.ndarray) -> np.ndarray:
    """Non-dominated rank (0 = the first front) of each point, shape (n,)."""
    rank = np.empty(len(F), dtype=np.int64)
    for r, front in enumerate(pareto_fronts(F)):
        rank[front] = r
    return rank


def crowding_distance(F: np.ndarray) -> np.ndarray:
    """Crowding distance of the points of one two-objective front (extremes infinite), (n,).

    The front's points are mutually non-dominated: sorted by the first objective, the second
    falls, so one sort gives both neighbours of every point. A point's distance is the sum
    over both objectives of the gap between its neighbours over the objective's span, halved
    (pymoo's ``calc_crowding_distance``; a front of identical points has none: zeros).
    """
    n = len(F)
    if n <= 2:
        return np.full(n, np.inf)
    order = np.lexsort((-F[:, 1], F[:, 0]))
    return _sorted_crowding(F[order])[np.argsort(order)]


def _sorted_crowding(F: np.ndarray) -> np.ndarray:
    """Crowding distance of a front sorted by the first objective (second falling)."""
    n = len(F)
    if n <= 2:
        return np.full(n, np.inf)
    span = np.abs(F[-1] - F[0])
    if not np.all(span > 0):
        return np.zeros(n)
    out = np.empty(n)
    out[1:-1] = (np.abs(F[2:] - F[:-2]) / span).sum(axis=1) / 2.0
    out[0] = out[-1] = np.inf
    return out


def survival(F: np.ndarray, CV: np.ndarray, pop: int):
    """The pop designs kept, with their ranks and crowding (computed once, here).

    Feasible designs by non-dominated front, the front that does not fit whole cut by
    crowding distance within it; then infeasible designs by violation (as pymoo's NSGA2). The
    ranks and crowding returned are those the next tournaments use. The crowding of the
    front cut is recomputed over the designs kept of it, as the package's loop did before
    (pymoo's NSGA2 keeps that of the whole front): on the paper's example (16 x 30, 30 seeds)
    the whole front's gave a hypervolume 5 % lower on average, the kept designs' the same
    as before within the spread between seeds.

    Returns:
        ``(kept indices (pop,), rank (pop,), crowding (pop,))``.
    """
    feasible = np.flatnonzero(CV <= 0.0)
    kept, ranks, crowds = [], [], []
    count = 0
    for r, front in enumerate(pareto_fronts(F[feasible]) if feasible.size else []):
        members = feasible[front]
        crowd = crowding_distance(F[members])
        if count + len(members) > pop:
            best = np.argsort(-crowd, kind="stable")[: pop - count]
            members = members[best]
            crowd = crowding_distance(F[members])
        kept.append(members)
        ranks.append(np.full(len(members), r, dtype=np.int64))
        crowds.append(crowd)
        count += len(members)
        if count >= pop:
            break
    if count < pop:
        infeasible = np.flatnonzero(CV > 0.0)
        infeasible = infeasible[np.argsort(CV[infeasible], kind="stable")][: pop - count]
        kept.append(infeasible)
        ranks.append(np.full(len(infeasible), INFEASIBLE_RANK, dtype=np.int64))
        crowds.append(np.zeros(len(infeasible)))
    return np.concatenate(kept), np.concatenate(ranks), np.concatenate(crowds)


def tournament(F, CV, crowd, n: int, rng: np.random.Generator) -> np.ndarray:
    """Winners of n binary tournaments (indices), as pymoo's NSGA2 ``binary_tournament``.

    Either infeasible: the smaller violation; both feasible: the dominating one, else the
    larger crowding distance; a tie: a coin.
    """
    size = len(F)
    a, b = rng.integers(0, size, n), rng.integers(0, size, n)
    coin = rng.random(n) < 0.5
    either = (CV[a] > 0) | (CV[b] > 0)
    by_cv = np.where(CV[a] < CV[b], a, np.where(CV[b] < CV[a], b, np.where(coin, a, b)))
    a_dom = np.all(F[a] <= F[b], axis=1) & np.any(F[a] < F[b], axis=1)
    b_dom = np.all(F[b] <= F[a], axis=1) & np.any(F[b] < F[a], axis=1)
    by_crowd = np.where(
        crowd[a] > crowd[b], a, np.where(crowd[b] > crowd[a], b, np.where(coin, a, b))
    )
    by_dom = np.where(a_dom, a, np.where(b_dom, b, by_crowd))
    return np.where(either, by_cv, by_dom)


def sbx(P1: np.ndarray, P2: np.ndarray, settings: NsgaSettings, rng: np.random.Generator):
    """Simulated binary crossover (pymoo's) on matings (rows of P1, P2) in [0, 1]."""
    m, n = P1.shape
    zeros, ones = np.zeros(n), np.ones(n)
    column = np.ones((m, 1))
    Q = cross_sbx(
        np.stack([P1, P2]).astype(float),
        zeros,
        ones,
        settings.crossover_eta * column,
        0.5 * column,
        0.5 * column,
        random_state=rng,
    )
    mate = rng.random(m) < settings.crossover_prob  # per mating, as pymoo's Crossover
    return np.where(mate[:, None], Q[0], P1), np.where(mate[:, None], Q[1], P2)


def mutate(U: np.ndarray, settings: NsgaSettings, rng: np.random.Generator) -> np.ndarray:
    """Polynomial mutation (pymoo's) in [0, 1] (each variable with ``mutation_prob``)."""
    m, n = U.shape
    return mut_pm(
        U.astype(float),
        np.zeros(n),
        np.ones(n),
        np.full(m, settings.mutation_eta),
        np.full(m, settings.mutation_prob),
        at_least_once=False,
        random_state=rng,
    )


def offspring(U, F, CV, crowd, settings: NsgaSettings, rng, n: int) -> np.ndarray:
    """Pop children: tournaments, SBX, polynomial mutation, duplicates replaced (3 tries)."""
    pop = settings.pop
    children = np.zeros((0, n))
    seen = set(_keys(U))
    for _ in range(3):
        need = pop - len(children)
        matings = (need + 1) // 2
        parents = tournament(F, CV, crowd, 2 * matings, rng).reshape(2, matings)
        c1, c2 = sbx(U[parents[0]], U[parents[1]], settings, rng)
        new = mutate(np.vstack([c1, c2])[:need], settings, rng)
        keep = np.ones(len(new), bool)
        for i, key in enumerate(_keys(new)):
            keep[i] = key not in seen
            seen.add(key)
        children = np.vstack([children, new[keep]])
        if len(children) == pop:
            return children
    return np.vstack(
        [children, mutate(U[rng.integers(0, len(U), pop - len(children))], settings, rng)]
    )


def _keys(U: np.ndarray) -> list[bytes]:
    """Each design's identity for duplicate elimination (rounded to 1e-14; -0 is 0)."""
    data = (np.round(U, 14) + 0.0).tobytes()
    width = U.shape[1] * 8
    return [data[i : i + width] for i in range(0, len(data), width)]


def nondominated_sorted(F: np.ndarray) -> np.ndarray:
    """Indices of the distinct non-dominated points of F (n, 2), by the first objective.

    Of equal points the first is kept.
    """
    order = np.lexsort((F[:, 1], F[:, 0]))
    f2 = F[order, 1]
    best_before = np.minimum.accumulate(np.concatenate([[np.inf], f2[:-1]]))
    return order[f2 < best_before]


class Archive:
    """Non-dominated feasible designs ``X, F, G``, sorted by the first objective.

    Args:
        size: The most designs kept.
    """

    def __init__(self, size: int):
        self.size = size
        self.X: np.ndarray | None = None
        self.F: np.ndarray | None = None
        self.G: np.ndarray | None = None

    def add(self, X: np.ndarray, F: np.ndarray, G: np.ndarray, CV: np.ndarray) -> None:
        """Merge designs in (the infeasible ones, CV > 0, are ignored)."""
        ok = np.flatnonzero(CV <= 0.0)
        new = ok[nondominated_sorted(F[ok])]
        Xn, Fn, Gn = X[new], F[new], G[new]
        if self.X is None or not len(self.F):
            self.X, self.F, self.G = Xn, Fn, Gn
            self._thin()
            return
        A = self.F
        # The archive's design with the largest first objective <= the new one's has the
        # smallest second among those: the new design is dominated (or equalled) iff by it.
        before = np.searchsorted(A[:, 0], Fn[:, 0], side="right") - 1
        fresh = (before < 0) | (A[np.maximum(before, 0), 1] > Fn[:, 1])
        Xn, Fn, Gn = Xn[fresh], Fn[fresh], Gn[fresh]
        if not len(Fn):
            return
        # The same the other way: an archive design dominated by a fresh one goes.
        before = np.searchsorted(Fn[:, 0], A[:, 0], side="right") - 1
        stays = (before < 0) | (Fn[np.maximum(before, 0), 1] > A[:, 1])
        self.X, self.F, self.G = self.X[stays], A[stays], self.G[stays]
        at = np.searchsorted(self.F[:, 0], Fn[:, 0])
        self.X = np.insert(self.X, at, Xn, axis=0)
        self.F = np.insert(self.F, at, Fn, axis=0)
        self.G = np.insert(self.G, at, Gn, axis=0)
        self._thin()

    def _thin(self) -> None:
        """Drop the most crowded designs beyond ``size`` (crowding of the sorted front)."""
        excess = len(self.F) - self.size
        if excess <= 0:
            return
        crowd = _sorted_crowding(self.F)
        keep = np.sort(np.argsort(-crowd, kind="stable")[: self.size])
        self.X, self.F, self.G = self.X[keep], self.F[keep], self.G[keep]


def raise_tolerances(
    T: np.ndarray, rows: np.ndarray, limits: np.ndarray, orders: np.ndarray, upper: np.ndarray
) -> np.ndarray:
    """Raise each design's tolerances in its order as far as its rows and bounds allow.

    Args:
        T: Designs, shape (pop, N), SI.
        rows: Constraint rows, shape (R, N), entries >= 0.
        limits: Each design's limit of each row, shape (pop, R).
        orders: The order of the tolerances raised, per design, shape (pop, K) (indices into
            N; tolerances not listed stay).
        upper: Upper bounds, shape (N,).

    Returns:
        The raised designs, shape (pop, N) (a new array).
    """
    T = np.array(T, dtype=float)
    load = T @ rows.T
    everyone = np.arange(len(T))
    for j in range(orders.shape[1]):
        k = orders[:, j]
        column = rows[:, k].T  # (pop, R)
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(column > 0, (limits - load) / column, np.inf)
        step = np.clip(room.min(axis=1, initial=np.inf), 0.0, None)
        new = np.minimum(T[everyone, k] + step, upper[k])
        load += (new - T[everyone, k])[:, None] * column
        T[everyone, k] = new
    return T


def previous_loop_run_nsga(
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
    X, F, G, U, CV = X[kept], F[kept], G[kept], U[kept], CV[kept]
    progress_line.show(1, evaluations)
    for generation in range(2, settings.gen + 1):
        children = offspring(U, F, CV, crowd, settings, rng, n)
        Xc = formulation.repair(space.designs(children), rng)
        Fc, Gc = formulation.evaluate(Xc)
        CVc = violation(Gc)
        evaluations += len(Xc)
        archive.add(Xc, Fc, Gc, CVc)
        X, F, G = np.vstack([X, Xc]), np.vstack([F, Fc]), np.vstack([G, Gc])
        U, CV = np.vstack([U, space.normalised(Xc)]), np.concatenate([CV, CVc])
        kept, _, crowd = survival(F, CV, pop)
        X, F, G, U, CV = X[kept], F[kept], G[kept], U[kept], CV[kept]
        progress_line.show(generation, evaluations)
    Xe = formulation.exact_designs()
    if len(Xe):  # designs of an exact method compete for the front (see the protocol)
        Fe, Ge = formulation.evaluate(Xe)
        evaluations += len(Xe)
        archive.add(Xe, Fe, Ge, violation(Ge))
    return outcome_of(archive, evaluations, settings.gen)
