"""The repair per call: the repair before issue 18 item 5's repair work beside the shipped one.

Called by ``bench_mapping.py --repair``. On vmc_3axis, lathe_2axis, hmc_4axis and
head_table_5axis at the defaults (target 20 um, population 200), the designs and random
states of every repair call of a shipped run (at most 240 generations) are captured once,
then repaired again by the frozen previous repair (``_previous_repair.py``, swapped into
the formulation) and by the shipped one, the two alternating, the least CPU of three passes
each (``time.process_time``, BLAS on one thread); the repaired designs and their figures
are checked equal bit for bit. Then vmc_3axis's in-process ``map_accuracy`` at the defaults
with each repair (CPU s, the least of three alternating runs), and its floor (the Jacobians
and every evaluation, as ``_bench_optimiser.floors`` takes it).
"""

from __future__ import annotations

import contextlib
import copy
import sys
import time
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

import urdf_accuracy as ua
from urdf_accuracy.kinematics import pose_jacobians
from urdf_accuracy.mapping import ToleranceFormulation

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _previous_repair import previous_repair

ROBOTS = Path(__file__).resolve().parents[1] / "robots"
MACHINES = ["vmc_3axis", "lathe_2axis", "hmc_4axis", "head_table_5axis"]


def _calls(machine: ua.Machine, options: dict) -> list[tuple[np.ndarray, dict]]:
    """The designs and generator states of every repair call of a shipped run."""
    calls = []
    shipped = ToleranceFormulation.repair

    def record(self, T, rng):
        calls.append((np.array(T, copy=True), copy.deepcopy(rng.bit_generator.state)))
        return shipped(self, T, rng)

    f = ToleranceFormulation.from_options(machine, options)
    ToleranceFormulation.repair = record
    try:
        ua.map_accuracy(machine, f, gen=min(f.default_gen, 240), reference_levels=2)
    finally:
        ToleranceFormulation.repair = shipped
    return calls


def _replay(machine, options, calls) -> tuple[float, list[np.ndarray]]:
    """CPU s per call of a fresh formulation's repairs of the calls (in order), the outputs."""
    f = ToleranceFormulation.from_options(machine, options)
    outputs, spent = [], 0.0
    for T, state in calls:
        rng = np.random.default_rng()
        rng.bit_generator.state = state
        start = time.process_time()
        out = f.repair(T, rng)
        spent += time.process_time() - start
        outputs += [out, *f.evaluate(out)]
    return spent / len(calls), outputs


def repair_rows(passes: int = 3) -> None:
    """Per call, previous and shipped repair on the same designs; vmc_3axis's map."""
    options = {"target": "20um"}
    print(
        "   the repair per call (ToleranceFormulation.repair), the same designs and draws: the "
        f"repair before item 5's repair work beside the shipped one, least CPU of {passes} "
        "alternating passes:"
    )
    with threadpool_limits(1, "blas"):
        for name in MACHINES:
            m = ua.load_machine(ROBOTS / f"{name}.urdf")
            calls = _calls(m, options)
            best = {"previous": np.inf, "shipped": np.inf}
            outputs = {}
            for _ in range(passes):
                for label, swap in (("previous", previous_repair), ("shipped", None)):
                    with swap() if swap else contextlib.nullcontext():
                        spent, outputs[label] = _replay(m, options, calls)
                    best[label] = min(best[label], spent)
            same = all(a.tobytes() == b.tobytes()
                       for a, b in zip(outputs["previous"], outputs["shipped"], strict=True))  # fmt: skip
            f = ToleranceFormulation.from_options(m, options)
            print(
                f"     {name:17s} {len(f.position_rows):4d} rows, {int((~f.fixed).sum()):2d} "
                f"searched, {len(calls)} calls of {len(calls[0][0])}: previous "
                f"{best['previous'] * 1e3:.3f} ms, shipped {best['shipped'] * 1e3:.3f} ms, "
                f"shipped / previous {best['shipped'] / best['previous']:.2f}x; bit for bit "
                f"{'equal' if same else 'DIFFERENT'}",
                flush=True,
            )
        m = ua.load_machine(ROBOTS / "vmc_3axis.urdf")
        f = ToleranceFormulation.from_options(m, options)
        start = time.process_time()  # the floor, as _bench_optimiser.floors takes it
        pose_jacobians(m, f.poses)
        X = f.lower + np.random.default_rng(0).random((f.default_pop, len(f.lower))) * (
            f.upper - f.lower
        )
        for _ in range(f.default_gen):
            f.evaluate(X)
        floor = time.process_time() - start
        cpu = {"previous": np.inf, "shipped": np.inf}
        for _ in range(passes):
            for label, swap in (("previous", previous_repair), ("shipped", None)):
                with swap() if swap else contextlib.nullcontext():
                    start = time.process_time()
                    ua.map_accuracy(m, target="20um")
                    cpu[label] = min(cpu[label], time.process_time() - start)
    print(
        f"   vmc_3axis map_accuracy at the defaults, in-process, CPU: previous repair "
        f"{cpu['previous']:.3f} s ({cpu['previous'] / floor:.0f}x its floor of {floor:.3f} s), "
        f"shipped {cpu['shipped']:.3f} s ({cpu['shipped'] / floor:.0f}x), shipped / previous "
        f"{cpu['shipped'] / cpu['previous']:.2f}x",
        flush=True,
    )
