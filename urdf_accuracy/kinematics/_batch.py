"""Exact tool errors for many error samples at once, in numpy.

The exact perturbed tool placement is a product of small rigid displacements along the chains.
Inserting ``exp6(delta)`` at a frame P of a chain equals left-multiplying its downstream part by
``exp6(Ad(P) delta)`` in the frame of reference; in workpiece coordinates, with
``xi_k = Ad(wP_k) delta_k`` (a block of the error Jacobian up to its sign),

    D = H_w^-1 H_t,   H = prod_k exp6(xi_k)   (sites of the chain, from the root outwards),

and ``T_wt_actual = D T_wt``. Units common to both chains cancel exactly. This is the same
displacement that :func:`urdf_accuracy.perturbed_tool_placement` computes with Pinocchio, for
a whole batch of error vectors in a few array operations.

Every parameter group has its site: a unit's location errors act at its frame before the
motion, its error motions (constant and polynomial terms, and its measured table, a known
twist) at its frame after the motion, an assembly joint's errors at the fixed joint's frame.
Along a chain the sites are ordered by their depth in the URDF tree.
"""

from __future__ import annotations

import weakref
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .._chain import CHAIN_SIGN
from ..machine import Machine
from ._jacobian import jacobian_and_tool_position
from ._perturbed import measured_error_motions
from ._so3 import skew


@dataclass(frozen=True, eq=False)
class Site:
    """A frame on a chain where errors act.

    Attributes:
        chain: ``"tool"`` or ``"workpiece"``.
        columns: Indices of the error parameters acting there (into the error vector).
        depth: Position along the chain (URDF tree depth; a unit's location site comes just
            before its motion site).
        unit: The unit whose error motion (and measured table) acts there, or None.
    """

    chain: str
    columns: np.ndarray
    depth: float = 0.0
    unit: str | None = None


#: Sites per machine, kept while the machine lives (a Machine does not change).
_SITES: weakref.WeakKeyDictionary[Machine, tuple[Site, ...]] = weakref.WeakKeyDictionary()


def perturbation_sites(machine: Machine) -> tuple[Site, ...]:
    """The sites of the machine's errors, ordered from the root outwards along each chain.

    Computed once per machine (a Machine does not change).
    """
    cached = _SITES.get(machine)
    if cached is None:
        cached = _SITES[machine] = _perturbation_sites(machine)
    return cached


def _perturbation_sites(machine: Machine) -> tuple[Site, ...]:
    parent_of = {child: parent for _, parent, child in machine.tree.joints.values()}

    def depth(link: str) -> int:
        count = 0
        while link in parent_of:
            link, count = parent_of[link], count + 1
        return count

    sites = []
    for unit in machine.units:
        if unit.chain not in ("tool", "workpiece"):
            continue
        own = [p for p in machine.parameters if p.unit == unit.name]
        before = np.array([p.index for p in own if p.group == "location"], dtype=int)
        after = np.array([p.index for p in own if p.group != "location"], dtype=int)
        if before.size:
            sites.append(Site(unit.chain, before, depth(unit.link) - 0.5))
        sites.append(Site(unit.chain, after, float(depth(unit.link)), unit.name))
    for joint in machine.assembly_joints:
        if joint.chain in ("tool", "workpiece"):
            columns = np.array([p.index for p in machine.parameters if p.unit == joint.name])
            sites.append(Site(joint.chain, columns, float(joint.depth)))
    return tuple(sorted(sites, key=lambda s: s.depth))


def exp6_batch(twists: np.ndarray) -> np.ndarray:
    """SE(3) exponentials of twists ``(v, w)`` (linear first), shape (..., 6) -> (..., 4, 4)."""
    v, w = twists[..., :3], twists[..., 3:]
    theta2 = np.sum(w * w, axis=-1)
    theta = np.sqrt(theta2)
    small = theta < 1e-3
    safe = np.where(small, 1.0, theta)
    # sin(t)/t, (1 - cos t)/t^2, (t - sin t)/t^3 with series where t is small
    a = np.where(small, 1 - theta2 / 6 + theta2**2 / 120, np.sin(safe) / safe)
    b = np.where(small, 0.5 - theta2 / 24 + theta2**2 / 720, (1 - np.cos(safe)) / safe**2)
    c = np.where(small, 1 / 6 - theta2 / 120 + theta2**2 / 5040, (safe - np.sin(safe)) / safe**3)
    W = skew(w)
    W2 = W @ W
    eye = np.eye(3)
    out = np.zeros((*w.shape[:-1], 4, 4))
    out[..., :3, :3] = eye + a[..., None, None] * W + b[..., None, None] * W2
    V = eye + b[..., None, None] * W + c[..., None, None] * W2
    out[..., :3, 3] = np.einsum("...ij,...j->...i", V, v)
    out[..., 3, 3] = 1.0
    return out


def _inverse_batch(T: np.ndarray) -> np.ndarray:
    out = np.zeros_like(T)
    R = np.swapaxes(T[..., :3, :3], -1, -2)
    out[..., :3, :3] = R
    out[..., :3, 3] = -np.einsum("...ij,...j->...i", R, T[..., :3, 3])
    out[..., 3, 3] = 1.0
    return out


@dataclass(frozen=True, eq=False)
class ToolErrors:
    """Exact tool errors of S error samples at P poses.

    Attributes:
        position: Tool point position errors in workpiece coordinates (m), shape (P, S, 3).
        orientation: Angles of the tool's orientation errors (rad), shape (P, S).
    """

    position: np.ndarray
    orientation: np.ndarray

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ToolErrors):
            return NotImplemented
        return np.array_equal(self.position, other.position) and np.array_equal(
            self.orientation, other.orientation
        )

    __hash__ = None  # type: ignore[assignment]

    @property
    def worst_axis(self) -> np.ndarray:
        """``max_i |dp_i|`` over the workpiece axes (m), shape (P, S)."""
        return np.abs(self.position).max(axis=-1)

    @property
    def magnitude(self) -> np.ndarray:
        """``|dp|`` (m), shape (P, S)."""
        return np.linalg.norm(self.position, axis=-1)


def displacements(
    machine: Machine,
    errors: np.ndarray,
    jacobian: np.ndarray,
    known: Mapping[str, np.ndarray] | None = None,
) -> np.ndarray:
    """The displacements D (shape (S, 4, 4)) of S error vectors (shape (S, n)) at one pose.

    Args:
        machine: The machine.
        errors: Error vectors, SI, shape (S, n).
        jacobian: The error Jacobian at the pose, shape (6, n).
        known: ``{unit: error motion (6,)}`` known at the pose (the measured tables, see
            :func:`measured_error_motions`), added to the units' error motions; None: none.
    """
    errors = np.atleast_2d(errors)

    def twist(site: Site) -> np.ndarray:
        xi = CHAIN_SIGN[site.chain] * errors[:, site.columns] @ jacobian[:, site.columns].T
        if known and site.unit in known:
            block = 6 * machine.unit(site.unit).index
            xi = xi + CHAIN_SIGN[site.chain] * jacobian[:, block : block + 6] @ known[site.unit]
        return xi

    return chain_displacements(machine, twist, errors.shape[0])


def chain_displacements(
    machine: Machine, twist: Callable[[Site], np.ndarray], batch: int
) -> np.ndarray:
    """The displacements D = H_workpiece^-1 H_tool (shape (B, 4, 4)) from the sites' twists.

    Each perturbation site's error twist (``twist(site)``, shape (B, 6), (linear, angular),
    signed for its chain) is exponentiated and composed along its chain, in the order of
    :func:`perturbation_sites`; B is a batch of error samples at one pose or of poses.
    """
    H = {"tool": None, "workpiece": None}
    for site in perturbation_sites(machine):
        E = exp6_batch(twist(site))
        H[site.chain] = E if H[site.chain] is None else H[site.chain] @ E
    eye = np.broadcast_to(np.eye(4), (batch, 4, 4))
    H_t = eye if H["tool"] is None else H["tool"]
    H_w = eye if H["workpiece"] is None else H["workpiece"]
    return _inverse_batch(H_w) @ H_t


def tool_errors_exact(
    machine: Machine,
    errors: np.ndarray,
    poses: Sequence[Mapping[str, object] | np.ndarray],
) -> ToolErrors:
    """Exact tool position and orientation errors of many error samples at many poses.

    Args:
        machine: The machine.
        errors: Error vectors, SI, shape (S, n) (or (n,) for one), the same at every pose; or
            shape (P, S, n), one set per pose.
        poses: P joint positions (``{joint: value}``) or configuration vectors.

    Returns:
        The errors, shapes (P, S, 3) and (P, S).
    """
    errors = np.asarray(errors, dtype=float)
    per_pose = errors.ndim == 3
    if errors.ndim == 1:
        errors = errors[None, :]
    positions, angles = [], []
    for index, pose in enumerate(poses):
        q = machine.as_configuration(pose)
        J, p = jacobian_and_tool_position(machine, q)
        known = measured_error_motions(machine, q)
        dp, angle = tool_errors_at_pose(machine, errors[index] if per_pose else errors, J, p, known)
        positions.append(dp)
        angles.append(angle)
    return ToolErrors(np.stack(positions), np.stack(angles))


#: Error samples handled in one array operation at most (bounds the memory of a pose).
CHUNK = 100_000


def tool_errors_at_pose(
    machine: Machine,
    errors: np.ndarray,
    jacobian: np.ndarray,
    tool_position: np.ndarray,
    known: Mapping[str, np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Exact tool errors of S error vectors at one pose, in chunks of :data:`CHUNK`.

    Args:
        machine: The machine.
        errors: Error vectors, SI, shape (S, n).
        jacobian: The error Jacobian at the pose, shape (6, n).
        tool_position: The nominal tool point in workpiece coordinates (m), shape (3,).
        known: Error motions known at the pose (measured tables), see :func:`displacements`.

    Returns:
        Position errors in workpiece coordinates (m), shape (S, 3), and orientation error
        angles (rad), shape (S,).
    """
    errors = np.atleast_2d(errors)
    p = np.asarray(tool_position, dtype=float)
    positions = np.empty((errors.shape[0], 3))
    angles = np.empty(errors.shape[0])
    for start in range(0, errors.shape[0], CHUNK):
        part = slice(start, start + CHUNK)
        D = displacements(machine, errors[part], jacobian, known)
        positions[part] = np.einsum("sij,j->si", D[:, :3, :3], p) + D[:, :3, 3] - p
        trace = np.trace(D[:, :3, :3], axis1=1, axis2=2)
        # the angle from the skew part is accurate for small rotations
        skew = 0.5 * np.stack(
            [D[:, 2, 1] - D[:, 1, 2], D[:, 0, 2] - D[:, 2, 0], D[:, 1, 0] - D[:, 0, 1]], axis=1
        )
        angles[part] = np.arctan2(np.linalg.norm(skew, axis=1), 0.5 * (trace - 1.0))
    return positions, angles
