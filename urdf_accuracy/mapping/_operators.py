"""NSGA-II's steps on arrays, on pymoo's kernels: ranks, survival, tournaments, offspring.

The kernels are pymoo's, imported from the modules they live in (so that ``map`` pays for
them and nothing else; figures in docs/mapping.md):

- non-dominated sorting: ``efficient_non_dominated_sort`` (Zhang et al. 2015) of
  ``pymoo.functions.compiled.non_dominated_sorting`` (pymoo's compiled kernels, 4 ms to
  import; its pure-Python twin in ``pymoo.functions.standard`` where pymoo was installed
  without them). Not the faster ``fast_best_order_sort`` beside it: in pymoo 0.6.2 it puts
  a point in the first front that a point equal in one objective dominates (tests/
  test_mapping_structure.py keeps the brute-force check). Not ``pymoo.util.nds`` (moocore's
  ``pareto_rank``): importing moocore takes 0.1-0.2 s;
- simulated binary crossover: ``cross_sbx`` of ``pymoo.operators.crossover.sbx``;
- polynomial mutation: ``mut_pm`` of ``pymoo.operators.mutation.pm``.

Two steps stay here, each short: the binary tournament (pymoo's ``binary_tournament`` lives
in ``pymoo.algorithms.moo.nsga2``, 1.3 s to import) and the crowding distance of a
two-objective front (pymoo's ``calc_crowding_distance`` lives in a module that imports
``scipy.spatial``, 0.4-1 s; its compiled ``calc_pcd`` imports in milliseconds but is
quadratic in the front's size and crashes on a front of identical points). The tests check
both against pymoo's own.

As in Deb et al. (2002) and pymoo's NSGA2: constrained domination (feasible first, by
non-dominated rank and crowding distance; infeasible by constraint violation), binary
tournaments, SBX (per mating with ``crossover_prob``, per variable with probability 1/2,
children exchanged with probability 1/2) and polynomial mutation, on variables normalised to
[0, 1].
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from pymoo.operators.crossover.sbx import cross_sbx
from pymoo.operators.mutation.pm import mut_pm

try:
    from pymoo.functions.compiled.non_dominated_sorting import efficient_non_dominated_sort
except ImportError:  # pragma: no cover - pymoo installed without its compiled kernels
    from pymoo.functions.standard.non_dominated_sorting import efficient_non_dominated_sort

if TYPE_CHECKING:
    from ._nsga import NsgaSettings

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


def first_front(F: np.ndarray) -> np.ndarray:
    """The first front of two-objective points (n, 2), in pymoo's order (equal points share it).

    The order is that of pymoo's fronts: by the first objective, then the second, then by
    index. A point is on the first front where its second objective is below that of every
    point before it in that order, the points equal to it excepted: one sort and one
    running minimum (pymoo's ``efficient_non_dominated_sort`` computes every front, about
    ten times the cost on 400 points; :func:`survival` needs the others only where the
    first does not fill the population).
    """
    g0, g1 = F[:, 0], F[:, 1]
    order = np.lexsort((g1, g0))
    f0, f1 = g0[order], g1[order]
    before = np.empty(len(F))  # the least second objective before each position
    before[:1] = np.inf
    np.minimum.accumulate(f1[:-1], out=before[1:])
    on = f1 < before
    same = f0[1:] == f0[:-1]
    same &= f1[1:] == f1[:-1]  # equal to the point before
    if same.any():  # a run of equal points shares its first point's verdict
        start = np.arange(len(F))
        start[1:][same] = 0
        on = on[np.maximum.accumulate(start)]
    return order[on]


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
    out = np.empty(n)
    out[order] = _sorted_crowding(F[order])  # back to the points' order
    return out


def _sorted_crowding(F: np.ndarray) -> np.ndarray:
    """Crowding distance of a front sorted by the first objective (second falling)."""
    n = len(F)
    if n <= 2:
        return np.full(n, np.inf)
    span = np.abs(F[-1] - F[0])
    if not np.all(span > 0):
        return np.zeros(n)
    out = np.empty(n)
    if F.shape[1] == 2:  # the two objectives' terms added elementwise (the same sum)
        f0, f1 = F[:, 0], F[:, 1]
        gap = np.abs(f0[2:] - f0[:-2]) / span[0]
        gap += np.abs(f1[2:] - f1[:-2]) / span[1]
        out[1:-1] = gap / 2.0
    else:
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
    F_feasible = F if len(feasible) == len(F) else F[feasible]
    kept, ranks, crowds = [], [], []
    count = 0
    fronts: list[np.ndarray] = []
    two = F.shape[1] == 2
    # A front in pymoo's order (by the first objective, then the second) is sorted for its
    # crowding where it has two objectives: a cut keeps that order.
    crowding = _sorted_crowding if two else crowding_distance
    if feasible.size and two:  # the first front alone fills the population?
        first = first_front(F_feasible)
        if len(first) >= pop:  # (9 generations in 10): it alone, cut to the population
            members, crowd = _cut(F, feasible[first], pop, crowding, two)
            return members, np.zeros(pop, dtype=np.int64), crowd
    if feasible.size and not fronts:
        fronts = pareto_fronts(F_feasible)
    for r, front in enumerate(fronts):
        members, crowd = _cut(F, feasible[front], pop - count, crowding, two)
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


def _cut(F, members: np.ndarray, room: int, crowding, two: bool):
    """The members of a front kept where ``room`` designs fit, and their crowding.

    A front that does not fit whole keeps its least crowded members, in the front's order
    where it has two objectives (sorted: the crowding of the kept ones by the sorted
    formula), and their crowding is recomputed among themselves (see :func:`survival`).
    """
    crowd = crowding(F[members])
    if len(members) > room:
        best = np.argsort(-crowd, kind="stable")[:room]
        members = members[np.sort(best) if two else best]
        crowd = crowding(F[members])
    return members, crowd


def tournament(F, CV, crowd, n: int, rng: np.random.Generator) -> np.ndarray:
    """Winners of n binary tournaments (indices), as pymoo's NSGA2 ``binary_tournament``.

    Either infeasible: the smaller violation; both feasible: the dominating one, else the
    larger crowding distance; a tie: a coin.
    """
    a, b = rng.integers(0, len(F), (2, n))
    coin = rng.random(n) < 0.5
    some_infeasible = bool((CV > 0).any())  # else no pair is judged by violation
    if some_infeasible:
        cv_a, cv_b = CV[a], CV[b]
        either = (cv_a > 0) | (cv_b > 0)
    if F.shape[1] == 2:  # the objectives one at a time: elementwise, no reduction over 2
        f0a, f0b, f1a, f1b = F[a, 0], F[b, 0], F[a, 1], F[b, 1]
        a_dom = (f0a <= f0b) & (f1a <= f1b) & ((f0a < f0b) | (f1a < f1b))
        b_dom = (f0b <= f0a) & (f1b <= f1a) & ((f0b < f0a) | (f1b < f1a))
    else:
        a_dom = np.all(F[a] <= F[b], axis=1) & np.any(F[a] < F[b], axis=1)
        b_dom = np.all(F[b] <= F[a], axis=1) & np.any(F[b] < F[a], axis=1)
    crowd_a, crowd_b = crowd[a], crowd[b]
    neither = ~(a_dom | b_dom)
    a_wins = a_dom | (neither & (crowd_a > crowd_b))
    tie = neither & (crowd_a == crowd_b)
    if some_infeasible:
        a_wins = np.where(either, cv_a < cv_b, a_wins)
        tie = np.where(either, cv_a == cv_b, tie)
    return np.where(a_wins | (tie & coin), a, b)


def crossover(P: np.ndarray, settings: NsgaSettings, rng: np.random.Generator) -> np.ndarray:
    """Simulated binary crossover (pymoo's) of the parents P, shape (2, m, n), in [0, 1].

    Returns:
        The children, shape (2, m, n): of mating i, ``[0, i]`` takes the place of parent
        ``P[0, i]`` and ``[1, i]`` of ``P[1, i]``; a mating that does not cross (probability
        ``1 - crossover_prob``, drawn per mating after the crossover, as pymoo's Crossover)
        copies its parents.
    """
    _, m, n = P.shape
    column = np.ones((m, 1))
    Q = cross_sbx(
        P,
        np.zeros(n),
        np.ones(n),
        settings.crossover_eta * column,
        0.5 * column,
        0.5 * column,
        random_state=rng,
    )
    mate = rng.random(m) < settings.crossover_prob  # per mating, as pymoo's Crossover
    return np.where(mate[None, :, None], Q, P)


def mutate(U: np.ndarray, settings: NsgaSettings, rng: np.random.Generator) -> np.ndarray:
    """Polynomial mutation (pymoo's) in [0, 1] (each variable with ``mutation_prob``)."""
    m, n = U.shape
    return mut_pm(
        np.asarray(U, dtype=float),  # read, not changed
        np.zeros(n),
        np.ones(n),
        np.full(m, settings.mutation_eta),
        np.full(m, settings.mutation_prob),
        at_least_once=False,
        random_state=rng,
    )


def offspring(U, F, CV, crowd, settings: NsgaSettings, rng, n: int) -> np.ndarray:
    """Pop children: tournaments, SBX, polynomial mutation, duplicates replaced.

    One round breeds :func:`spare` children beyond the population, and the first pop of them
    that duplicate neither a parent nor an earlier child are kept: a child equal to a parent
    (a mating that neither crosses nor mutates, about 2 % of them at the defaults) costs no
    second round of pymoo's kernels. Where the spares do not cover the duplicates, up to two
    more rounds breed what is missing; then parents are mutated.
    """
    pop = settings.pop
    children = np.zeros((0, n))
    for attempt in range(3):
        need = pop - len(children)
        bred = need + spare(need) if attempt == 0 else need
        matings = (bred + 1) // 2
        parents = tournament(F, CV, crowd, 2 * matings, rng).reshape(2, matings)
        bred_children = crossover(U[parents], settings, rng).reshape(2 * matings, n)
        new = mutate(bred_children[:bred], settings, rng)
        known = np.vstack([U, children]) if len(children) else U
        fresh = np.flatnonzero(_fresh(known, new))[:need]
        children = np.vstack([children, new[fresh]])
        if len(children) == pop:
            return children
    return np.vstack(
        [children, mutate(U[rng.integers(0, len(U), pop - len(children))], settings, rng)]
    )


def spare(need: int) -> int:
    """Children bred beyond ``need`` in one round: a tenth more, at least 2 (even)."""
    return 2 * max(1, -(-need // 20))


def _fresh(known: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Which new designs duplicate neither a known one nor an earlier new one, (len(new),).

    A design's identity is its values rounded to 1e-14 (-0 is 0), compared byte for byte:
    one sort of the rows as bytes, each distinct row's first occurrence kept.
    """
    rows = np.round(np.vstack([known, new]), 14) + 0.0
    keys = np.ascontiguousarray(rows).view(np.dtype((np.void, rows.shape[1] * 8))).ravel()
    first = np.zeros(len(rows), bool)
    first[np.unique(keys, return_index=True)[1]] = True
    return first[len(known) :]
