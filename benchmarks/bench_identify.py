"""Speed of the measurement plan and the identification, beside the previous code in the same
run (``_previous_plan.py``: the planner evaluating every candidate at every step, the
observation model pose by pose with Pinocchio, the base set by Gram-Schmidt on the whole
Jacobian), so the machine's load weighs on both sides:

* ``plan-measurement`` on vmc_3axis at 200 and 1,000 poses (candidates max(500, 20 N));
* ``identify`` on the five-axis head-table machine (its sidecar: 44 parameters) from 1,000 and
  10,000 measured poses simulated from known errors plus 1 um noise;
* a naive identification (Gauss-Newton whose Jacobian is taken by central finite differences
  of Pinocchio's perturbed model at every pose, as a generic calibration loop does), one
  iteration at 1,000 poses; and the compensation table.

Prints process CPU time and wall time (s) and the ratios.

    python benchmarks/bench_identify.py [--quick]   (--quick: no previous planner at 1,000)
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path
from unittest import mock

import numpy as np
from _previous_plan import identifiability as previous_identifiability
from _previous_plan import previous_observe, previous_plan_measurement

import urdf_accuracy as ua
from urdf_accuracy import verification as v
from urdf_accuracy.verification import _identify

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
HEAD_TABLE = ROBOTS / "head_table_5axis.urdf"
POSES = 1000


def timed(function, *args, **kwargs):
    """``(result, cpu s, wall s)``."""
    cpu, wall = time.process_time(), time.perf_counter()
    result = function(*args, **kwargs)
    return result, time.process_time() - cpu, time.perf_counter() - wall


def previous_identify(machine, measured):
    with (
        mock.patch.object(_identify, "observe", previous_observe),
        mock.patch.object(_identify, "identifiability", previous_identifiability),
    ):
        return v.identify(machine, measured)


def side_by_side(quick: bool) -> None:
    vmc = ua.load_machine(ROBOTS / "vmc_3axis.urdf")
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores: compare the ratios")
    print(f"{'case':44s} {'previous cpu/wall s':>20s} {'new cpu/wall s':>16s} {'cpu ratio':>9s}")
    for n in (200, 1000):
        new, cpu, wall = timed(v.plan_measurement, vmc, n)
        if quick and n > 200:
            old, old_cpu, old_wall = None, float("nan"), float("nan")
        else:
            old, old_cpu, old_wall = timed(previous_plan_measurement, vmc, n)
        case = f"plan-measurement vmc_3axis, {n} poses / {new.candidates} cand."
        print(
            f"{case:44s} {old_cpu:9.2f} /{old_wall:8.2f} {cpu:7.2f} /{wall:6.2f} "
            f"{old_cpu / cpu:8.1f}x"
        )
        if old is not None:
            print(
                f"{'':44s} log det / r: previous {old.log_det_planned:.6f}, new "
                f"{new.log_det_planned:.6f} (new - previous {new.log_det_planned - old.log_det_planned:.1e}); "
                f"same poses: {old.poses == new.poses}"
            )
    machine = ua.load_machine(HEAD_TABLE)
    rng = np.random.default_rng(0)
    scale = np.array([5e-6 if p.kind == "length" else 20e-6 for p in machine.parameters])
    truth = rng.uniform(-1, 1, machine.n_parameters) * scale
    for n in (1000, 10000):
        poses = ua.sample_poses(machine, n, seed=1, corners=False)
        measured = v.simulate_measurements(machine, truth, poses, noise=1e-6, seed=2)
        new, cpu, wall = timed(v.identify, machine, measured)
        old, old_cpu, old_wall = timed(previous_identify, machine, measured)
        gap = np.abs(new.errors - old.errors).max()
        case = f"identify head_table_5axis, {n} measured poses"
        print(
            f"{case:44s} {old_cpu:9.2f} /{old_wall:8.2f} {cpu:7.2f} /{wall:6.2f} "
            f"{old_cpu / cpu:8.1f}x"
        )
        print(f"{'':44s} identified errors differ by {gap:.2g} (SI) at most")


def naive_iteration(machine, poses, measured, eps, base, h=1e-7):
    """One Gauss-Newton step with a finite-difference Jacobian from Pinocchio, pose by pose."""
    rows, residual = [], []
    for pose, y in zip(poses, measured, strict=True):
        nominal = ua.tool_placement(machine, pose).translation
        current = ua.perturbed_tool_placement(machine, eps, pose).translation - nominal
        residual.append(y - current)
        J = np.empty((3, base.size))
        for k, index in enumerate(base):
            step = np.zeros_like(eps)
            step[index] = h
            plus = ua.perturbed_tool_placement(machine, eps + step, pose).translation
            minus = ua.perturbed_tool_placement(machine, eps - step, pose).translation
            J[:, k] = (plus - minus) / (2 * h)
        rows.append(J)
    A, r = np.vstack(rows), np.concatenate(residual)
    out = eps.copy()
    out[base] += np.linalg.lstsq(A, r, rcond=None)[0]
    return out


def main() -> None:
    side_by_side("--quick" in sys.argv)
    machine = ua.load_machine(HEAD_TABLE)
    rng = np.random.default_rng(0)
    scale = np.array([5e-6 if p.kind == "length" else 20e-6 for p in machine.parameters])
    truth = rng.uniform(-1, 1, machine.n_parameters) * scale
    poses = ua.sample_poses(machine, POSES, seed=1, corners=False)
    measured = v.simulate_measurements(machine, truth, poses, noise=1e-6, seed=2)

    start = time.perf_counter()
    result = v.identify(machine, measured)
    ours = time.perf_counter() - start
    idf = result.identifiability
    base = idf.base
    expected = idf.expected(truth)
    z = (result.errors[base] - expected[base]) / result.uncertainty[base]
    print(
        f"identify, {POSES} poses x 3 values, {machine.n_parameters} parameters "
        f"({idf.rank} identifiable): {ours:.2f} s, {result.iterations} Gauss-Newton iterations "
        f"on the exact model; residual RMS {result.before.rms.mean() * 1e6:.3g} -> "
        f"{result.after.rms.mean() * 1e6:.3g} um; max |error - truth| / uncertainty "
        f"{np.abs(z).max():.2f}"
    )
    start = time.perf_counter()
    observation = v.observe(machine, poses)
    t_jac = time.perf_counter() - start
    start = time.perf_counter()
    observation.predict(result.errors)
    t_exact = time.perf_counter() - start
    start = time.perf_counter()
    v.identifiability(machine, observation.stacked_jacobian())
    t_rank = time.perf_counter() - start
    print(
        f"  of which: analytic Jacobians {t_jac * 1e3:.0f} ms, one exact-model evaluation "
        f"{t_exact * 1e3:.0f} ms, base set of the {3 * POSES} x {machine.n_parameters} "
        f"Jacobian {t_rank * 1e3:.1f} ms"
    )

    start = time.perf_counter()
    naive = naive_iteration(machine, poses, measured.position, np.zeros(machine.n_parameters), base)
    t_naive = time.perf_counter() - start
    gap = np.abs(naive[base] - result.errors[base]) / result.uncertainty[base]
    print(
        f"naive finite-difference Gauss-Newton (Pinocchio, pose by pose), one iteration: "
        f"{t_naive:.2f} s; {result.iterations} iterations would take "
        f"{t_naive * result.iterations:.1f} s: {t_naive * result.iterations / ours:.0f}x ours "
        f"(per iteration {t_naive / (ours / max(result.iterations, 1)):.0f}x); its step "
        f"differs from ours by {gap.max():.2g} uncertainties at most"
    )

    start = time.perf_counter()
    plan = v.plan_measurement(machine, 40)
    t_plan = time.perf_counter() - start
    print(
        f"plan-measurement head_table_5axis, 40 poses from {plan.candidates} candidates: "
        f"{t_plan:.2f} s; condition number {plan.condition_random:.3g} (random) -> "
        f"{plan.condition_planned:.3g}, D-efficiency {plan.efficiency:.2f}"
    )
    start = time.perf_counter()
    table = v.compensation_table(machine, result.errors, points=21, check_poses=200)
    t_table = time.perf_counter() - start
    check = table.check
    print(
        f"compensation table, 5 axes x 21 positions, checked at {check['poses']} poses: "
        f"{t_table:.2f} s; max |dp| {check['max_before'] * 1e6:.3g} -> "
        f"{check['max_after'] * 1e6:.3g} um, RMS {check['rms_before'] * 1e6:.3g} -> "
        f"{check['rms_after'] * 1e6:.3g} um"
    )


if __name__ == "__main__":
    main()
