"""The tolerance formulation: tolerances t_k >= 0 with ``|eps_k| <= t_k``, worst case accuracy.

For a pose q the first-order position error of the tool point in workpiece coordinates is
``dp = Jp(q) eps`` (Jp: :func:`~urdf_accuracy.kinematics.tool_point_jacobian`, shape (3, N))
and the orientation error ``w = Jw(q) eps`` (the angular rows of the error Jacobian). Over the
tolerance box ``|eps_k| <= t_k`` the accuracy of a design is, by the metric:

* ``"axis"``: the largest worst-case component along the workpiece axes,
  ``max_(q, i) sum_k |Jp_ik(q)| t_k`` (m);
* ``"distance"``: the worst-case length ``|dp|``, bounded above by the rows of
  :mod:`._distance` (at most :func:`._distance.bound_factor` above the exact value).

The orientation is ``max_(q, i) sum_k |Jw_ik(q)| t_k`` (rad). All are maxima of linear functions
of t (:class:`._rows.Rows`), hence convex; so is the separable cost: :mod:`._exact` solves it.

Only parameters that move the tool relative to the workpiece are variables: one whose columns
are zero at every pose (off the tool-workpiece chain, or on both) is *excluded* and held at
its upper bound, as is one that moves only the orientation when that has no target.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import ClassVar

import numpy as np

from ..error_model import ErrorParameter
from ..exceptions import InfeasibleTarget
from ..kinematics import pose_jacobians
from ..machine import Machine
from . import _why
from ._cost import CostModel
from ._distance import bound_factor, distance_blocks
from ._formulation import ExactReference, Explanation, formulation_repr
from ._loosen import BINDING, EveryRow, loosen_checked
from ._rows import Rows, rows_from_blocks
from ._tolerance_options import tolerance_arguments

#: Share of the designs a repair loosens up to the target instead of their own accuracy
#: (it fills the front's cheap end, where the designs meet the target).
TARGET_SHARE = 0.05
#: Rows per block up to which the repair raises against every row (beyond: an active set).
ALL_ACTIVE = 16
#: Default NSGA-II generations per searched tolerance (at least 200): the generations a
#: front needs grow with the tolerances searched (docs/mapping.md).
GENERATIONS_PER_VARIABLE = 15
#: What each metric measures, as printed.
METRIC_MEANING = {
    "axis": "the largest worst-case component of the tool position error along the workpiece axes",
    "distance": "the worst-case length |dp| of the tool position error (an upper bound, at "
    "most {:.2%} above the exact value)",
}


class ToleranceFormulation:
    """Objectives ``(cost, accuracy)`` and constraints of tolerance designs, vectorised.

    Variables are SI tolerances, one per machine parameter, in ``machine.parameters`` order;
    those in :attr:`fixed` are not searched (held at their upper bound).

    Attributes:
        parameters: The machine's parameters.
        lower, upper: Bounds, shape (N,), SI.
        search_upper: Upper bounds no feasible design exceeds (tightened), shape (N,).
        cost_model: The cost coefficients.
        target: Position accuracy target (m), in the metric.
        orientation_target: Orientation accuracy target (rad), or None (unconstrained).
        metric: ``"axis"`` or ``"distance"``.
        poses: The poses of the worst case.
        position_rows, orientation_rows: The rows (:class:`Rows`) of the accuracy and of the
            orientation.
        excluded: Parameters with no effect on the tool relative to the workpiece, (N,) bool.
        orientation_only: Parameters that move only the orientation, which has no target.
        fixed: ``excluded | orientation_only``: held at the upper bound.
    """

    name = "tolerance"
    __repr__ = formulation_repr
    objective_names = ("cost", "accuracy")
    objective_units: ClassVar[dict[str, str]] = {"cost": "cost units", "accuracy": "m"}
    measure_units: ClassVar[dict[str, str]] = {"orientation": "rad"}
    #: NSGA-II population by default (with :attr:`default_gen`, the fastest settings found
    #: to reach a hypervolume ratio of 0.99 on every bundled machine, see docs/mapping.md).
    default_pop = 200
    #: The options :meth:`from_options` takes.
    OPTIONS = frozenset(
        {"target", "orientation_target", "bounds", "cost", "poses", "corners", "metric"}
    )

    @classmethod
    def from_options(
        cls,
        machine: Machine,
        options: Mapping[str, object],
        seed: int = 0,
        source: str | None = None,
    ) -> ToleranceFormulation:
        """Built from options (SI numbers or strings with units), checked.

        See :func:`~urdf_accuracy.map_accuracy` for each option.
        """
        return cls(**tolerance_arguments(machine, options, seed, source))  # type: ignore[arg-type]

    def __init__(
        self,
        machine: Machine,
        poses: Sequence[Mapping[str, float]],
        lower: np.ndarray,
        upper: np.ndarray,
        cost_model: CostModel,
        target: float,
        orientation_target: float | None,
        metric: str = "axis",
        origin: Mapping[str, object] | None = None,
    ):
        """See the class docstring.

        ``origin``: settings that made the poses and cost (corners, number of random poses,
        the sidecar of the costs), kept in :meth:`settings`.
        """
        self.machine = machine
        self.parameters: tuple[ErrorParameter, ...] = tuple(machine.parameters)
        self.lower, self.upper = np.asarray(lower, float), np.asarray(upper, float)
        self.cost_model = cost_model
        self.target = float(target)
        self.orientation_target = None if orientation_target is None else float(orientation_target)
        self.metric = metric
        self.origin = dict(origin or {})
        self.poses = [dict(p) for p in poses]
        Jp, Jw = pose_jacobians(machine, self.poses)
        self.position_jacobians, self.orientation_jacobians = Jp, Jw
        blocks = np.abs(Jp) if metric == "axis" else distance_blocks(Jp)
        self.position_rows: Rows = rows_from_blocks(blocks)
        self.orientation_rows: Rows = rows_from_blocks(np.abs(Jw))
        self.variable_units = tuple("m" if p.kind == "length" else "rad" for p in self.parameters)
        moves_position = np.abs(Jp).any(axis=(0, 1))
        moves_orientation = np.abs(Jw).any(axis=(0, 1))
        self.excluded = ~(moves_position | moves_orientation)
        self.orientation_only = (
            ~moves_position & moves_orientation
            if self.orientation_target is None
            else np.zeros(len(self.parameters), bool)
        )
        self.fixed = self.excluded | self.orientation_only
        # Caches (never changing a result): the last repair's designs, figures and binding
        # rows (where the next starts); every row stacked (few rows).
        self._memo: tuple[np.ndarray, np.ndarray, np.ndarray | None] | None = None
        self._active: list[np.ndarray] | None = None
        self._every: EveryRow | None = None
        # The largest entry of each column over the constrained rows (the repair's order).
        constrained = [self.position_rows.matrix]
        if self.orientation_target is not None:
            constrained.append(self.orientation_rows.matrix)
        self._column_max = np.vstack(constrained).max(axis=0, initial=0.0)
        searched, a, b = np.flatnonzero(~self.fixed), cost_model.a, cost_model.b
        with np.errstate(divide="ignore"):  # the part of the repair's order (log) fixed here
            slope = np.log(self._column_max[searched]) - np.log(a[searched] / b[searched])
        self._order = (searched, slope, b[searched], np.flatnonzero(self.fixed))
        self._check_feasible()
        self.search_upper = self._tightened_upper()

    #: The worst case is convex in the tolerances (a maximum of linear forms).
    convex_constraints = True

    @property
    def n_constraints(self) -> int:
        """1, or 2 with an orientation target."""
        return 1 if self.orientation_target is None else 2

    @property
    def default_gen(self) -> int:
        """NSGA-II generations by default.

        :data:`GENERATIONS_PER_VARIABLE` per searched tolerance, at least 200.
        """
        return max(200, GENERATIONS_PER_VARIABLE * int((~self.fixed).sum()))

    @property
    def free(self) -> np.ndarray:
        """The held variables (:attr:`fixed`): their cheapest value is the upper bound."""
        return self.fixed

    def accuracy(self, T: np.ndarray) -> np.ndarray:
        """Worst-case tool position error (m, in the metric) of designs T (shape (..., N))."""
        return self.position_rows.worst(T)

    def orientation(self, T: np.ndarray) -> np.ndarray:
        """Worst-case orientation error (rad) of designs T (shape (..., N))."""
        return self.orientation_rows.worst(T)

    def evaluate(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Objectives (pop, 2) = (cost, accuracy) and constraints (pop, 1 or 2), <= 0 feasible.

        Over every row (exact); for the designs :meth:`repair` just returned, its own check's.
        """
        T = np.atleast_2d(T)
        memo = self._memo
        if memo is not None and memo[0].shape == T.shape and np.array_equal(memo[0], T):
            accuracy, orientation = memo[1], memo[2]
        else:
            accuracy = self.accuracy(T)
            orientation = None if self.orientation_target is None else self.orientation(T)
        F = np.column_stack([self.cost_model.cost(T), accuracy])
        G = [accuracy - self.target]
        if self.orientation_target is not None:
            G.append(orientation - self.orientation_target)
        return F, np.column_stack(G)

    def measures(self, T: np.ndarray) -> dict[str, np.ndarray]:
        """Further figures of designs: the worst-case orientation error (rad)."""
        return {"orientation": self.orientation(np.atleast_2d(T))}

    def _raise(
        self, T: np.ndarray, orders: np.ndarray, to_target: np.ndarray | None = None
    ) -> np.ndarray:
        """Tolerances raised in each design's order up to its limits, checked on every row.

        The limits: the design's own accuracy (for the designs ``to_target``, at least the
        target) and the larger of its orientation and the orientation target, estimated
        on the active rows and corrected on every row (:func:`._loosen.loosen_checked`).
        Active: every row up to :data:`ALL_ACTIVE` (:class:`._loosen.EveryRow`), else the
        rows that bound the previous designs. ``orders``: distinct in each design.
        """
        every, scanners = None, [self.position_rows.scanner]
        if self.orientation_target is not None:
            scanners.append(self.orientation_rows.scanner)
        if all(len(rows) <= ALL_ACTIVE for rows in scanners):  # few: all of them
            every = self._every = self._every or EveryRow([r.matrix for r in scanners], self.upper)
            values = every.values(T)
        else:  # the rows that bound the previous designs, else these designs now
            active = self._active or [rows.scan(T, rows.worst(T) * (1.0 - BINDING))[2]
                                      for rows in scanners]  # fmt: skip
            values = [T @ rows.matrix[i].T for rows, i in zip(scanners, active, strict=True)]
        limits = [v.max(axis=1, initial=0.0) for v in values]  # a row beyond: the check's
        if to_target is not None:
            limits[0] = np.where(to_target, np.maximum(limits[0], self.target), limits[0])
        if self.orientation_target is not None:
            limits[1] = np.maximum(limits[1], self.orientation_target)
        if every is not None:
            out, worst = every.loosen(T, values, limits, orders)
        else:
            blocks = list(zip(scanners, limits, strict=True))
            out, worst, self._active = loosen_checked(T, blocks, orders, self.upper, active)
        self._memo = (out.copy(), worst[0], worst[1] if len(worst) > 1 else None)
        return out

    def loosen(self, T: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
        """Designs as loose as they can be at their own accuracy (never dearer, same accuracy).

        Each tolerance in turn is raised as far as every row allows: position rows up to the
        design's own worst case, orientation rows up to the orientation target, and the upper
        bound. Pareto-optimal designs are fixed points of this map.

        Args:
            T: Designs, shape (pop, N), SI, feasible or not.
            rng: With a generator, each design takes its tolerances in its own random order;
                without, in vector order.

        Returns:
            The loosened designs, shape (pop, N).
        """
        T = np.array(np.atleast_2d(T), dtype=float)
        pop, n = T.shape
        if rng is None:
            return self._raise(T, np.broadcast_to(np.arange(n), (pop, n)))
        return self._raise(T, np.argsort(rng.random((pop, n)), axis=1))

    def repair(self, T: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The held variables at their upper bound, then loosened (see :meth:`loosen`).

        Each design raises its tolerances in the order of their saving per unit of row
        budget, ``(a_k / b_k) exp(-t_k / b_k) / max_r rows[r, k]`` (largest first), each
        perturbed by its own random factor in [1, e]: the cheapest way to use the room its
        accuracy leaves, up to the perturbation, which keeps the population diverse. The
        tolerances are raised against an active set of rows, checked against every row
        (:func:`._loosen.loosen_checked`): the same designs as with all rows. A share
        (:data:`TARGET_SHARE`) of the designs is loosened up to the target rather than to
        its own accuracy.
        """
        T = np.array(np.atleast_2d(T), dtype=float)
        searched, slope, b, held = self._order
        T[:, held] = self.upper[held]
        to_target = rng.random(len(T)) < TARGET_SHARE
        key = T.take(searched, axis=1) / b  # minus the log of the saving per unit of row
        key += slope  # budget times a random factor in [1, e]: the largest saving first
        key -= rng.random(key.shape)
        orders = searched.take(np.argsort(key, axis=1))
        return self._raise(T, orders, to_target)

    def anchor(self) -> np.ndarray:
        """A feasible design: every tolerance at its lower bound, held ones at the upper."""
        return np.where(self.fixed, self.upper, self.lower)

    def loosest_level(self) -> float:
        """The least of the target and the accuracy of the loosest design (m)."""
        return min(self.target, float(self.accuracy(self.upper)))

    def loosest_meets_target(self) -> bool:
        """Whether every tolerance at its upper bound already meets the target(s)."""
        meets = float(self.accuracy(self.upper)) <= self.target
        if self.orientation_target is not None:
            meets &= float(self.orientation(self.upper)) <= self.orientation_target
        return bool(meets)

    def unit_table(self, t: np.ndarray) -> list[dict[str, object]]:
        """Per unit (and fixed joint): its tolerances, their bound status, its own share."""
        return _why.unit_table(self, np.asarray(t, dtype=float))

    def excluded_info(self) -> dict[str, object]:
        """The parameters and units not optimised, and why."""
        return _why.excluded_info(self)

    def reference(self, levels: int, front: np.ndarray) -> ExactReference:
        """The exact front, NSGA-II's hypervolume ratio and the exact optimum at the target."""
        return _why.reference(self, levels, front)

    def explain(self, t: np.ndarray, reference: ExactReference | None) -> Explanation:
        """Bound statuses, binding poses and axes, and the marginal cost of a design."""
        return _why.explain(self, np.asarray(t, dtype=float), reference)

    def exact_designs(self) -> np.ndarray:
        """None: NSGA-II's front is judged against the exact answer, not mixed with it."""
        return np.empty((0, len(self.parameters)))

    def special_designs(self) -> dict[str, np.ndarray]:
        """No design to report beside the front."""
        return {}

    def values(self, X: np.ndarray) -> np.ndarray:
        """The designs are the parameters' values."""
        return np.asarray(X, dtype=float)

    def details(self, X: np.ndarray, selected: int) -> None:
        """Nothing beyond the common result."""
        return None

    def settings(self) -> dict[str, object]:
        """The formulation's settings, JSON-ready, SI."""
        names = [p.name for p in self.parameters]
        return {
            "target": self.target,
            "orientation_target": self.orientation_target,
            "metric": self.metric,
            "metric_bound_factor": bound_factor() if self.metric == "distance" else 1.0,
            "n_poses": len(self.poses),
            "n_rows": len(self.position_rows),
            "lower": dict(zip(names, self.lower.tolist(), strict=True)),
            "upper": dict(zip(names, self.upper.tolist(), strict=True)),
            "cost_a": dict(zip(names, self.cost_model.a.tolist(), strict=True)),
            "cost_b": dict(zip(names, self.cost_model.b.tolist(), strict=True)),
            **self.origin,
        }

    def target_info(self) -> dict[str, object]:
        """The target, JSON-ready: value (m) and metric, orientation (rad) or None."""
        distance = self.metric == "distance"  # the axis metric needs no hull (scipy.spatial)
        meaning = METRIC_MEANING[self.metric].format(bound_factor() - 1.0 if distance else 0.0)
        return {
            "quantity": "worst-case tool position error",
            "value": self.target,
            "unit": "m",
            "metric": self.metric,
            "metric_meaning": meaning,
            "orientation": self.orientation_target,
            "orientation_unit": "rad",
            "loosest_accuracy": float(self.accuracy(self.upper)),
            "loosest_meets_target": self.loosest_meets_target(),
        }

    def _check_feasible(self) -> None:
        tight = self.anchor()
        best = float(self.accuracy(tight))
        if best > self.target:
            quantity = "position accuracy" + (" (distance)" if self.metric == "distance" else "")
            raise InfeasibleTarget(quantity, self.target, best, "m")
        if self.orientation_target is not None:
            best = float(self.orientation(tight))
            if best > self.orientation_target:
                raise InfeasibleTarget("orientation accuracy", self.orientation_target, best, "rad")

    def _tightened_upper(self) -> np.ndarray:
        """Upper bounds no feasible design exceeds (from each constraint row alone).

        For a row r (all entries >= 0) and limit L, ``r . t <= L`` with every other tolerance
        at least its lower bound gives ``t_k <= lower_k + (L - r . lower) / r_k``.
        """
        upper = self.upper.copy()
        blocks = [(self.position_rows.matrix, self.target)]
        if self.orientation_target is not None:
            blocks.append((self.orientation_rows.matrix, self.orientation_target))
        base = self.anchor()
        for rows, limit in blocks:
            if not len(rows):
                continue
            room = limit - rows @ base
            with np.errstate(divide="ignore"):
                reach = np.where(rows > 0, room[:, None] / rows, np.inf).min(axis=0)
            upper = np.where(self.fixed, upper, np.minimum(upper, self.lower + reach))
        return np.maximum(upper, self.lower)
