"""The optimiser, side by side in one run: the previous hand-written NSGA-II loop
(``_previous_nsga.py``), the shipped loop on pymoo's kernels, and pymoo's NSGA2 class through
``map_accuracy(algorithm=...)``; the whole ``map`` process; each bundled machine against its
floor, beside the loop before issue 18 item 5 (``_previous_loop.py``). Called by
``bench_mapping.py`` (``--optimiser`` runs this part only; ``--floors`` the floors only).

Times are CPU seconds of this process (``time.process_time``) and wall seconds; on a loaded
machine the CPU figures are the steadier, and both sides of a ratio are measured in the same
run.
"""

from __future__ import annotations

import contextlib
import os
import resource
import statistics
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

import urdf_accuracy as ua
from urdf_accuracy.kinematics import pose_jacobians
from urdf_accuracy.mapping import NsgaSettings, PaperFormulation, ToleranceFormulation
from urdf_accuracy.mapping._hypervolume import staircase_area
from urdf_accuracy.mapping._nsga import run_nsga

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _previous_loop import previous_loop
from _previous_nsga import previous_run_nsga

REPO = Path(__file__).resolve().parents[1]
ROBOTS = REPO / "robots"
BUNDLED = ["vmc_3axis", "lathe_2axis", "hmc_4axis", "head_table_5axis", "table_table_5axis",
           "pallet_changer"]  # fmt: skip
#: The previous loop swapped into the same command line (the whole process, previous loop).
PREVIOUS_CLI = (
    "import sys; sys.path.insert(0, {bench!r}); import _previous_nsga as p;"
    " import urdf_accuracy.mapping._api as a;"
    " a.run_nsga = lambda f, s, progress=None: p.previous_run_nsga(f, s);"
    " from urdf_accuracy.cli import main; sys.exit(main(sys.argv[1:]))"
)
#: The loop before issue 18 item 5 swapped into the same command line.
PREVIOUS_LOOP_CLI = (
    "import sys; sys.path.insert(0, {bench!r}); import _previous_loop as p;"
    " swap = p.previous_loop(); swap.__enter__();"
    " from urdf_accuracy.cli import main; sys.exit(main(sys.argv[1:]))"
)


def _timed(function, *args, repeats: int = 1):
    """(result, best CPU s, best wall s) over repeats."""
    cpu, wall = [], []
    for _ in range(repeats):
        c, w = time.process_time(), time.perf_counter()
        out = function(*args)
        cpu.append(time.process_time() - c)
        wall.append(time.perf_counter() - w)
    return out, min(cpu), min(wall)


def _pymoo_nsga2(formulation, settings):
    from pymoo.algorithms.moo.nsga2 import NSGA2

    from urdf_accuracy.mapping._pymoo import run_algorithm

    return run_algorithm(formulation, NSGA2(pop_size=settings.pop), settings.gen, settings.seed)


def optimiser_rows(repeats: int = 1) -> None:
    """Previous loop, shipped loop, pymoo NSGA2 on the issue's three cases."""
    cases = []
    for name in ("vmc_3axis", "head_table_5axis"):
        m = ua.load_machine(ROBOTS / f"{name}.urdf")
        f = ToleranceFormulation.from_options(m, {"target": "20um"})
        cases.append((name, f, NsgaSettings(pop=f.default_pop, gen=f.default_gen)))
    pallet = ua.load_machine(ROBOTS / "pallet_changer.urdf")
    paper = PaperFormulation.from_options(pallet, {})
    cases.append(("pallet_changer, paper", paper, NsgaSettings()))
    print(
        "0. the optimiser, same formulation, settings and seed: CPU s (wall s), ratio to the "
        "previous loop (CPU), hypervolume ratio (tolerance: against the continuous exact front; "
        "paper: against the union of the three fronts)"
    )
    with threadpool_limits(1, "blas"):
        run_nsga(cases[0][1], NsgaSettings(pop=10, gen=2))  # imports and caches warm
        for label, f, s in cases:
            heavy = s.pop * s.gen > 100_000
            n = 1 if heavy else repeats
            seeds = range(20) if f.name == "paper" else [s.seed]  # a small front: 20 seeds
            rows = []
            for what, run, k in (
                ("previous loop", previous_run_nsga, n),
                ("pymoo-kernel loop", run_nsga, n),
                ("pymoo NSGA2 class", _pymoo_nsga2, 1),
            ):
                timed = [_timed(run, f, replace(s, seed=seed), repeats=k) for seed in seeds]
                rows.append((what, [t[0] for t in timed], sum(t[1] for t in timed),
                             sum(t[2] for t in timed)))  # fmt: skip
            hv = _hypervolumes(f, [r[1] for r in rows])
            base = rows[0][2]
            cells = [
                f"{what} {cpu:.3f} s ({wall:.3f}) {cpu / base:.2f}x HV {h:.4f}"
                for (what, _, cpu, wall), h in zip(rows, hv, strict=True)
            ]
            over = f", {len(seeds)} seeds" if len(seeds) > 1 else ""
            print(f"   {label} ({s.pop} x {s.gen}{over}): " + "; ".join(cells), flush=True)


def _hypervolumes(formulation, runs) -> list[float]:
    """Per method, the mean over seeds of its hypervolume ratio (see optimiser_rows)."""
    if formulation.name == "tolerance":
        return [
            float(np.mean([formulation.reference(200, o.F).hypervolume_ratio for o in outcomes]))
            for outcomes in runs
        ]
    out = [[] for _ in runs]
    for i in range(len(runs[0])):  # per seed: against the union of the three fronts
        union = np.vstack([outcomes[i].F for outcomes in runs])
        ideal, nadir = union.min(axis=0), union.max(axis=0)
        span = np.where(nadir > ideal, nadir - ideal, 1.0)
        best = staircase_area((union - ideal) / span, np.full(2, 1.1))
        for j, outcomes in enumerate(runs):
            out[j].append(staircase_area((outcomes[i].F - ideal) / span, np.full(2, 1.1)) / best)
    return [float(np.mean(v)) for v in out]


def whole_process(runs: int = 3) -> None:
    """``urdf-accuracy map robots/vmc_3axis.urdf --target 20um``, median of runs, the loops.

    The previous hand-written loop, the loop before issue 18 item 5 and the shipped one,
    each swapped into the same command line.
    """
    command = ["map", "robots/vmc_3axis.urdf", "--target", "20um", "--quiet"]
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    shipped = [sys.executable, "-m", "urdf_accuracy", *command]
    previous = [sys.executable, "-c",
                PREVIOUS_CLI.format(bench=str(Path(__file__).resolve().parent)), *command]  # fmt: skip
    before_item5 = [sys.executable, "-c",
                    PREVIOUS_LOOP_CLI.format(bench=str(Path(__file__).resolve().parent)),
                    *command]  # fmt: skip
    bare = [sys.executable, "-c", "import numpy"]
    figures, cpus = {}, {}
    for label, argv in (("python -c 'import numpy'", bare), ("previous loop", previous),
                        ("loop before issue 18 item 5", before_item5),
                        ("shipped", shipped)):  # fmt: skip
        times, cpu = [], []
        for _ in range(runs):
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            subprocess.run(argv, cwd=REPO, env=env, check=True, capture_output=True)
            times.append(time.perf_counter() - start)
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        figures[label], cpus[label] = statistics.median(times), statistics.median(cpu)
    print(
        f"   whole process, {' '.join(command[:4])}, median of {runs}: "
        + ", ".join(f"{k} {cpus[k]:.2f} s CPU ({figures[k]:.2f} s wall)" for k in figures)
        + f"; shipped / previous {cpus['shipped'] / cpus['previous loop']:.2f}x CPU, "
        f"{figures['shipped'] / figures['previous loop']:.2f}x wall; shipped / before item 5 "
        f"{cpus['shipped'] / cpus['loop before issue 18 item 5']:.2f}x CPU",
        flush=True,
    )


def floors(seeds: int = 1, repeats: int = 2) -> None:
    """Each bundled machine's map in-process against its floor (Jacobians + evaluations).

    Beside the shipped loop, the loop before issue 18 item 5 (``_previous_loop.py``,
    swapped into the package for the run): CPU s of a run (per seed the least of ``repeats``
    runs, the two loops alternating; the mean over the seeds), hypervolume ratio and gap of
    the cheapest design to the exact optimum at the target (means over the seeds 0 ..
    seeds - 1).
    """
    print("   in-process map at the defaults (target 20 um) against its floor (Jacobians of "
          "every pose + every evaluation, pop x gen designs in batches of pop), CPU s; the "
          f"loop before issue 18 item 5 beside the shipped one, means over {seeds} seed(s), the "
          f"least of {repeats} runs each:")  # fmt: skip
    for name in BUNDLED:
        m = ua.load_machine(ROBOTS / f"{name}.urdf")
        with threadpool_limits(1, "blas"):
            f = ToleranceFormulation.from_options(m, {"target": "20um"})
            start = time.process_time()
            pose_jacobians(m, f.poses)
            rng = np.random.default_rng(0)
            U = rng.random((f.default_pop, len(f.lower)))
            X = f.lower + U * (f.upper - f.lower)
            for _ in range(f.default_gen):
                f.evaluate(X)
            floor = time.process_time() - start
        loops = (("previous loop", previous_loop), ("shipped", contextlib.nullcontext))
        cpu = {label: np.full(seeds, np.inf) for label, _ in loops}
        hv, gap = {label: [] for label, _ in loops}, {label: [] for label, _ in loops}
        for seed in range(seeds):
            for repeat in range(repeats):  # alternating, the least CPU of each
                for label, swap in loops:
                    with swap():
                        start = time.process_time()
                        result = ua.map_accuracy(m, target="20um", seed=seed)
                        spent = time.process_time() - start
                    cpu[label][seed] = min(cpu[label][seed], spent)
                    if repeat == 0:
                        hv[label].append(result.hypervolume_ratio)
                        gap[label].append(result.exact_at_target["gap_percent"])
        cpus = [float(np.mean(cpu[label])) for label, _ in loops]
        cells = [
            f"{label} {c:.2f} s, {c / floor:.0f}x, HV {np.mean(hv[label]):.4f}, cheapest "
            f"+{np.mean(gap[label]):.2f} %"
            for (label, _), c in zip(loops, cpus, strict=True)
        ]
        print(
            f"     {name:18s} pop {f.default_pop} x {f.default_gen} gen: floor {floor:.3f} s; "
            + "; ".join(cells)
            + f"; shipped / previous {cpus[1] / cpus[0]:.2f}x",
            flush=True,
        )
