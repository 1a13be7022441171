"""Today's (before the dense-workspace work) row pruning and repair, frozen for the benchmark.

``benchmarks/bench_dense.py`` runs these beside the shipped ones in the same process:
:func:`previous_prune` (every row against the heaviest rows, the survivors against each
other only where that fits a budget) and :class:`PreviousTolerance`, the tolerance
formulation with the previous pruning, the previous evaluation (every row, every time) and
the previous repair (an active set checked against every row with (pop, rows) arrays).
Copied verbatim from urdf_accuracy/mapping/_rows.py, _loosen.py and _tolerance.py.
"""

from __future__ import annotations

import numpy as np

from urdf_accuracy.mapping import _tolerance
from urdf_accuracy.mapping._rows import Rows
from urdf_accuracy.mapping._tolerance import TARGET_SHARE, ToleranceFormulation

#: Entry-wise comparisons (rows x candidates x columns) done in one pruning pass at most.
PRUNE_BUDGET = 20_000_000
#: Rows within this fraction of a design's limit make the active set of the next call.
BINDING = 0.01


def previous_rows_from_blocks(blocks: np.ndarray) -> Rows:
    """Pruned rows of per-pose blocks (P, D, N), pruned the previous way."""
    P, D, N = blocks.shape
    matrix = blocks.reshape(P * D, N)
    pose = np.repeat(np.arange(P), D)
    direction = np.tile(np.arange(D), P)
    keep = previous_prune(matrix)
    return Rows(matrix[keep], pose[keep], direction[keep])


def previous_prune(matrix: np.ndarray) -> np.ndarray:
    """Indices of rows without the duplicates and (most) dominated rows, in array code.

    Every row that another row duplicates or dominates entry-wise is a candidate to drop; the
    heaviest rows (by their sum) are compared with every row, then, where the comparisons fit
    :data:`PRUNE_BUDGET`, the survivors with each other. Only dominated rows are dropped, so
    the maximum over the kept rows is the maximum over all of them for every t >= 0.

    Args:
        matrix: Rows, shape (R, N), entries >= 0.

    Returns:
        Indices into ``matrix`` of the kept rows, in order of decreasing sum.
    """
    if len(matrix) == 0:
        return np.zeros(0, dtype=int)
    _, first = np.unique(np.round(matrix, 15), axis=0, return_index=True)
    first = first[np.argsort(-matrix[first].sum(axis=1), kind="stable")]
    rows = matrix[first]
    n_rows, n_cols = rows.shape
    # Pass 1: every row against the heaviest ones (they dominate most others).
    heavy = max(1, min(n_rows, PRUNE_BUDGET // max(1, n_rows * n_cols)))
    alive = ~_dominated_by(rows, heavy)
    # Pass 2: the survivors against each other, where that fits the budget.
    survivors = np.flatnonzero(alive)
    if len(survivors) ** 2 * n_cols <= PRUNE_BUDGET:
        alive[survivors] = ~_dominated_by(rows[survivors], len(survivors))
    return first[alive]


def _dominated_by(rows: np.ndarray, n_candidates: int) -> np.ndarray:
    """Which rows one of the first ``n_candidates`` rows dominates (>= everywhere), (R,).

    Rows are distinct, so a row that is >= another everywhere is a different row.
    """
    candidates = rows[:n_candidates]
    out = np.zeros(len(rows), dtype=bool)
    chunk = max(1, PRUNE_BUDGET // max(1, n_candidates * rows.shape[1]))
    for start in range(0, len(rows), chunk):
        part = rows[start : start + chunk]
        covers = np.all(candidates[None, :, :] >= part[:, None, :], axis=2)  # (c, K)
        own = np.arange(start, start + len(part))
        covers[own[own < n_candidates] - start, own[own < n_candidates]] = False
        out[start : start + len(part)] = covers.any(axis=1)
    return out


def _dominated_by(rows: np.ndarray, n_candidates: int) -> np.ndarray:
    """Which rows one of the first ``n_candidates`` rows dominates (>= everywhere), (R,).

    Rows are distinct, so a row that is >= another everywhere is a different row.
    """
    candidates = rows[:n_candidates]
    out = np.zeros(len(rows), dtype=bool)
    chunk = max(1, PRUNE_BUDGET // max(1, n_candidates * rows.shape[1]))
    for start in range(0, len(rows), chunk):
        part = rows[start : start + chunk]
        covers = np.all(candidates[None, :, :] >= part[:, None, :], axis=2)  # (c, K)
        own = np.arange(start, start + len(part))
        covers[own[own < n_candidates] - start, own[own < n_candidates]] = False
        out[start : start + len(part)] = covers.any(axis=1)
    return out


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


def loosen_active(
    T: np.ndarray,
    rows: np.ndarray,
    limits: np.ndarray,
    orders: np.ndarray,
    upper: np.ndarray,
    active: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`raise_tolerances` against an active set of rows, checked against all rows.

    The designs are raised against the active rows (all rows where none are given); a
    design that ends over any other row is raised again from the start with the rows it
    exceeded added, until none is exceeded.

    Args:
        T: Designs, shape (pop, N), SI.
        rows: Constraint rows, shape (R, N), entries >= 0.
        limits: Each design's limit of each row, shape (pop, R).
        orders: The order of the tolerances raised, per design, shape (pop, K).
        upper: Upper bounds, shape (N,).
        active: Indices of the rows to start with, e.g. those that bound the designs of an
            earlier call.

    Returns:
        ``(designs, loads, binding)``: the designs (equal to :func:`raise_tolerances` on all
        rows), their row values ``designs @ rows.T`` (pop, R), and the rows within
        :data:`BINDING` of a design's limit (the active set for designs like these).
    """
    T = np.asarray(T, dtype=float)
    n_rows = len(rows)
    if n_rows == 0 or len(T) == 0:
        return raise_tolerances(T, rows, limits, orders, upper), T @ rows.T, np.zeros(0, int)
    near = np.zeros(n_rows, bool)
    near[np.arange(n_rows) if active is None else active] = True
    out, loads = np.empty_like(T), np.empty((len(T), n_rows))
    todo = np.arange(len(T))
    while True:
        index = np.flatnonzero(near)
        raised = raise_tolerances(T[todo], rows[index], limits[np.ix_(todo, index)],
                                  orders[todo], upper)  # fmt: skip
        after = raised @ rows.T
        out[todo], loads[todo] = raised, after
        missed = (after > limits[todo] * (1.0 + 1e-12)) & ~near  # rows it should have met
        bad = missed.any(axis=1)
        if not bad.any():
            binding = np.flatnonzero((loads >= (1.0 - BINDING) * limits).any(axis=0))
            return out, loads, binding
        near |= missed.any(axis=0)
        todo = todo[bad]


class PreviousTolerance(ToleranceFormulation):
    """The tolerance formulation as it was: previous pruning, evaluation and repair."""

    def __init__(self, *args, **kwargs):
        previous = _tolerance.rows_from_blocks
        _tolerance.rows_from_blocks = previous_rows_from_blocks
        try:
            super().__init__(*args, **kwargs)
        finally:
            _tolerance.rows_from_blocks = previous
        self._memo = None
        self._active = None

    @classmethod
    def from_options(cls, machine, options, seed=0, source=None):
        """Built as the shipped class is, with the previous pruning."""
        from urdf_accuracy.mapping._tolerance_options import tolerance_arguments

        return cls(**tolerance_arguments(machine, options, seed, source))

    def accuracy(self, T: np.ndarray) -> np.ndarray:
        """Worst-case tool position error (m, in the metric) of designs T (shape (..., N))."""
        return _worst(self.position_rows, T)

    def orientation(self, T: np.ndarray) -> np.ndarray:
        """Worst-case orientation error (rad) of designs T (shape (..., N))."""
        return _worst(self.orientation_rows, T)

    def evaluate(self, T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Objectives (pop, 2) = (cost, accuracy) and constraints (pop, 1 or 2), <= 0 feasible.

        The accuracy of designs that :meth:`repair` just returned is read from the values it
        computed (the same numbers).
        """
        T = np.atleast_2d(T)
        memo = self._memo
        if memo is not None and memo[0].shape == T.shape and np.array_equal(memo[0], T):
            accuracy = memo[1]
        else:
            accuracy = self.accuracy(T)
        F = np.column_stack([self.cost_model.cost(T), accuracy])
        G = [accuracy - self.target]
        if self.orientation_target is not None:
            G.append(self.orientation(T) - self.orientation_target)
        return F, np.column_stack(G)

    def _constraint_rows(
        self, T: np.ndarray, to_target: np.ndarray | None = None
    ) -> tuple[np.ndarray, np.ndarray, int]:
        """Stacked constrained rows, each design's limit of each, the number of position rows.

        A design's limit is its own accuracy, or the target for the designs ``to_target``.
        """
        pop = len(T)
        position = self.position_rows.matrix
        limit = self.accuracy(T)
        if to_target is not None:
            limit = np.where(to_target, np.maximum(limit, self.target), limit)
        rows, limits = [position], [np.broadcast_to(limit[:, None], (pop, len(position)))]
        if self.orientation_target is not None:
            orientation = self.orientation_rows.matrix
            limit = np.maximum(self.orientation(T), self.orientation_target)[:, None]
            rows.append(orientation)
            limits.append(np.broadcast_to(limit, (pop, len(orientation))))
        return np.vstack(rows), np.hstack(limits), len(position)

    def repair(self, T: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """The held variables at their upper bound, then loosened (see :meth:`loosen`).

        Each design raises its tolerances in the order of their saving per unit of row
        budget, ``(a_k / b_k) exp(-t_k / b_k) / max_r rows[r, k]`` (largest first), each
        perturbed by its own random factor in [1, e]: the cheapest way to use the room its
        accuracy leaves, up to the perturbation, which keeps the population diverse. The
        tolerances are raised against an active set of rows, checked against all rows
        (:func:`._loosen.loosen_active`): the same designs as with all rows. A share
        (:data:`TARGET_SHARE`) of the designs is loosened up to the target rather than to
        its own accuracy.
        """
        T = np.array(np.atleast_2d(T), dtype=float)
        T[:, self.fixed] = self.upper[self.fixed]
        searched = np.flatnonzero(~self.fixed)
        to_target = rng.random(len(T)) < TARGET_SHARE
        rows, limits, n_position = self._constraint_rows(T, to_target)
        # Each design raises first the tolerances that save the most cost per unit of row
        # budget (the cost's slope over the largest row entry), times a random factor in
        # [1, e] of its own.
        a, b = self.cost_model.a[searched], self.cost_model.b[searched]
        use = rows[:, searched].max(axis=0, initial=0.0)
        with np.errstate(divide="ignore"):
            key = np.log(use) - np.log(a / b) + T[:, searched] / b
        key -= rng.random(key.shape)
        orders = searched[np.argsort(key, axis=1)]
        out, loads, self._active = loosen_active(T, rows, limits, orders, self.upper, self._active)
        accuracy = loads[:, :n_position].max(axis=1) if n_position else np.zeros(len(T))
        self._memo = (out.copy(), accuracy, loads)
        return out


def _worst(rows: Rows, T: np.ndarray) -> np.ndarray:
    """The previous ``Rows.worst``: every row, every time."""
    if not len(rows.matrix):
        return np.zeros(np.shape(T)[:-1])
    return (np.asarray(T) @ rows.matrix.T).max(axis=-1)


# --- The setup of a dense workspace before the batched Jacobians (issue 18 item 4) --------
# Copied verbatim from urdf_accuracy/kinematics/_jacobian.py (jacobian_at, pose_jacobians)
# and urdf_accuracy/mapping/_rows.py (prune) as they were before: one Pinocchio forward pass
# and a Python loop per pose, and the exact pruning without the copies dropped first.

_COMPONENT = {"dx": 0, "dy": 1, "dz": 2, "da": 3, "db": 4, "dg": 5}


def previous_jacobian_at(state) -> np.ndarray:
    """The error Jacobian at a pose's state, pose by pose (the previous ``jacobian_at``)."""
    from urdf_accuracy.error_model import normalized_position, unit_position

    machine, data, q = state.machine, state.data, state.q
    model = machine.model
    workpiece = state.workpiece
    n = machine.n_units
    J = np.zeros((6, len(machine.parameters)))
    adjoints: dict[str, np.ndarray] = {}
    for unit in machine.units:
        sign = unit.sign
        if sign:
            adjoints[unit.name] = sign * workpiece.actInv(data.oMi[unit.joint_id]).action
            J[:, 6 * unit.index : 6 * unit.index + 6] = adjoints[unit.name]
    if len(machine.parameters) == 6 * n:
        return J
    before: dict[str, np.ndarray] = {}
    normalized: dict[str, float] = {}
    assembly = {a.name: a for a in machine.assembly_joints}
    for p in machine.parameters[6 * n :]:
        c = _COMPONENT[p.component]
        if p.group == "assembly":
            joint = assembly[p.unit]
            if joint.sign:
                J[:, p.index] = joint.sign * workpiece.actInv(data.oMf[joint.frame_id]).action[:, c]
            continue
        unit = machine.unit(p.unit)
        if unit.name not in adjoints:
            continue
        if p.group == "location":
            if unit.name not in before:
                pre = data.oMi[model.parents[unit.joint_id]] * model.jointPlacements[unit.joint_id]
                before[unit.name] = unit.sign * workpiece.actInv(pre).action
            J[:, p.index] = before[unit.name][:, c]
        else:  # polynomial
            if unit.name not in normalized:
                normalized[unit.name] = normalized_position(
                    unit, unit_position(model, data, unit, q)
                )
            J[:, p.index] = adjoints[unit.name][:, c] * normalized[unit.name] ** p.degree
    return J


def previous_pose_jacobians(machine, poses) -> tuple[np.ndarray, np.ndarray]:
    """Tool-point and orientation Jacobians, one forward pass per pose (the previous way)."""
    from urdf_accuracy.kinematics import pose_state, tool_point_jacobian

    n = len(machine.parameters)
    Jp = np.empty((len(poses), 3, n))
    Jw = np.empty((len(poses), 3, n))
    data = machine.model.createData()
    for i, pose in enumerate(poses):
        state = pose_state(machine, pose, data)
        J, p = previous_jacobian_at(state), state.tool_position
        Jp[i] = tool_point_jacobian(J, p)
        Jw[i] = J[3:, :]
    return Jp, Jw


def previous_sample_poses(machine, n: int, seed: int = 0) -> list[dict[str, float]]:
    """The corners and n random poses, one ``rng.uniform`` call a value (the previous draw:
    the same numbers)."""
    import math

    from urdf_accuracy.machine import sample_poses

    out = sample_poses(machine, 0, seed, True)
    rng = np.random.default_rng(seed)
    for _ in range(n):
        pose = {}
        for unit in machine.units:
            if unit.mimic is not None:
                continue
            if unit.lower is None or unit.upper is None:
                low, high = -math.pi, math.pi
            else:
                low, high = unit.lower, unit.upper
            pose[unit.name] = float(rng.uniform(low, high))
        out.append(pose)
    return out


def previous_exact_prune(matrix: np.ndarray) -> np.ndarray:
    """The exact pruning as it was: every row, copies included, through the bitsets."""
    from urdf_accuracy.mapping._rows import _dominated

    matrix = np.asarray(matrix, dtype=float)
    if len(matrix) == 0:
        return np.zeros(0, dtype=int)
    sums = matrix.sum(axis=1)
    order = np.argsort(-sums, kind="stable")
    dead = _dominated(matrix[order], sums[order])
    return order[~dead]


def previous_exact_rows_from_blocks(blocks: np.ndarray) -> Rows:
    """Pruned rows of per-pose blocks (P, D, N), with :func:`previous_exact_prune`."""
    from urdf_accuracy.mapping import _rows

    saved = _rows.prune
    _rows.prune = previous_exact_prune  # rows_from_blocks as it is, the previous pruning
    try:
        return _rows.rows_from_blocks(blocks)
    finally:
        _rows.prune = saved


class previous_setup:  # noqa: N801 (used as a context manager, like a function)
    """Within it, the tolerance formulation is set up the previous way (the optimiser is not
    changed): the random poses one draw a value, Jacobians pose by pose, the exact pruning
    without dropping the copies first."""

    def __enter__(self):
        from urdf_accuracy.mapping import _tolerance_options

        self.saved = _tolerance.pose_jacobians, _tolerance.rows_from_blocks
        self.saved_poses = _tolerance_options.sample_poses
        _tolerance.pose_jacobians = previous_pose_jacobians
        _tolerance.rows_from_blocks = previous_exact_rows_from_blocks
        _tolerance_options.sample_poses = lambda m, n, seed, corners: (
            previous_sample_poses(m, n, seed) if corners else self.saved_poses(m, n, seed, corners)
        )
        return self

    def __exit__(self, *exc):
        from urdf_accuracy.mapping import _tolerance_options

        _tolerance.pose_jacobians, _tolerance.rows_from_blocks = self.saved
        _tolerance_options.sample_poses = self.saved_poses
        return False
