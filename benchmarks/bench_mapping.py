"""Benchmark of the accuracy mapping, the previous method side by side in the same run.

Run from the repository root (``--no-previous`` skips the previous method, which takes
minutes on the five-axis machines; ``--optimiser`` runs part 0 only, ``--floors`` its floors
only, ``--seeds N`` gives the floors' means over N seeds, ``--repair`` the repair per call,
``_bench_repair.py``):

    python benchmarks/bench_mapping.py

0. The optimiser (``_bench_optimiser.py``): the previous hand-written NSGA-II loop, the shipped
   loop on pymoo's kernels and pymoo's NSGA2 class through ``algorithm=`` on vmc_3axis,
   head_table_5axis and the paper's example; the whole ``map`` process with both loops; each
   bundled machine's run against its floor, beside the loop before issue 18 item 5.

1. The paper's example (pallet changer, paper formulation, the paper's settings).
2. The tolerance formulation at the defaults on every bundled machine (target 20 um), and
   on the three third-party URDFs beside the repository (found and loaded as
   tests/conftest.py does) at the settings of docs/mapping.md: wall time split into setup (poses, Jacobians, rows), NSGA-II and the
   exact reference, the hypervolume ratio against the continuous exact front and the gap of
   the cheapest design to the exact optimum at the target. Beside it the previous method
   (``_previous_mapping.py``: pymoo's NSGA-II with its previous defaults, population 300
   and 100 generations, the loosening repair over every row, rows pruned by a Python loop,
   one SLSQP solve per level), its hypervolume ratio against the same continuous front and
   against the staircase of its own 200 levels (the figure it printed), and the speed-up.
3. 1008 poses (1000 random and the 8 corners), population 100, 200 generations on
   vmc_3axis, both methods.
4. One population evaluated through the pruned rows against a Pinocchio call per candidate
   and pose (same designs, same numbers).
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

import urdf_accuracy as ua
import urdf_accuracy.exceptions
from urdf_accuracy.kinematics import jacobian_and_tool_position, tool_point_jacobian
from urdf_accuracy.mapping import ToleranceFormulation, map_accuracy
from urdf_accuracy.mapping._exact import ExactSolver
from urdf_accuracy.mapping._hypervolume import hypervolume_ratio, staircase_area
from urdf_accuracy.mapping._tolerance import GENERATIONS_PER_VARIABLE

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _bench_optimiser import floors, optimiser_rows, whole_process
from _bench_repair import repair_rows
from _previous_mapping import previous_map

REPO = Path(__file__).resolve().parents[1]
ROBOTS = REPO / "robots"
SHARED = REPO.parent / "shared" / "urdf"
BUNDLED = ["vmc_3axis", "lathe_2axis", "hmc_4axis", "head_table_5axis", "table_table_5axis",
           "pallet_changer"]  # fmt: skip
#: The shared URDFs: tool frame (where not found by itself) and options (docs/mapping.md).
SHARED_RUNS = {
    "pbi_gantry_2axis.urdf": (None, {"target": "50um"}),
    "ros_gantry_3axis.urdf": (None, {"target": "50um"}),
    "pbi_comau_nj290.urdf": (
        "printing_coupling_frame",
        {
            "target": "2mm",
            "bounds": {"length": ("5um", "500um"), "angle": ("5urad", "500urad")},
            "cost": {"length": {"b": "100um"}, "angle": {"b": "100urad"}},
        },
    ),
}


def load(path: Path, tool: str | None = None) -> ua.Machine:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ua.exceptions.MeshNotFoundWarning)  # meshes are not shipped
        return ua.load_machine(path, tool=tool)


def previous_ratios(run, f_new: ToleranceFormulation) -> tuple[float, float]:
    """The previous front's hypervolume against the continuous exact front and against the
    staircase of the previous reference (the figure the previous method printed)."""
    exact = ExactSolver(f_new).front(200)
    nadir = np.array([float(f_new.cost_model.cost(f_new.anchor())), f_new.loosest_level()])
    continuous = hypervolume_ratio(
        run.front, exact.levels, exact.objectives[:, 0], exact.slopes, nadir
    )
    ideal = run.reference.min(axis=0)
    span = np.where(nadir - ideal > 0, nadir - ideal, 1.0)
    own = staircase_area((run.front - ideal) / span, np.ones(2)) / staircase_area(
        (run.reference - ideal) / span, np.ones(2)
    )
    return continuous, own


def mapping_row(label, machine, previous: bool, **options) -> None:
    """Both methods on one machine; one printed block."""
    start = time.perf_counter()
    with threadpool_limits(1, "blas"):
        f = ToleranceFormulation.from_options(machine, options)
    setup = time.perf_counter() - start
    result = map_accuracy(machine, **options)
    start = time.perf_counter()
    with threadpool_limits(1, "blas"):
        f.reference(200, result.pareto_front)
    exact = time.perf_counter() - start
    total = result.wall_time
    nsga = total - setup - exact
    gap = result.exact_at_target["gap_percent"]
    print(
        f"{label:22s} {len(machine.parameters):3d} par {len(result.poses):5d} poses "
        f"{len(f.position_rows):5d} rows | new: pop {result.settings['pop']}, "
        f"{result.settings['gen']} gen, {total:6.2f} s (setup {setup:.2f}, NSGA-II "
        f"{nsga:.2f}, exact {exact:.2f}), HV {result.hypervolume_ratio:.4f}, cheapest "
        f"+{gap:.2f} %",
        flush=True,
    )
    if not previous:
        return
    pop, gen = options.get("pop", 300), options.get("gen", 100)
    run = previous_map(machine, f, pop=pop, gen=gen, seed=0)
    continuous, own = previous_ratios(run, f)
    same = map_accuracy(machine, **{**options, "pop": pop, "gen": gen})
    print(
        f"{'':22s} {'':36s} | previous: pop {pop}, {gen} gen, {run.wall:6.2f} s (setup "
        f"{run.setup:.2f}, pymoo {run.nsga:.2f}, SLSQP {run.exact:.2f}), HV {continuous:.4f} "
        f"(vs its staircase {own:.4f}); the new run above is {run.wall / total:.1f}x faster\n"
        f"{'':22s} {'':36s} | new at the previous settings: {same.wall_time:6.2f} s, HV "
        f"{same.hypervolume_ratio:.4f}: {run.wall / same.wall_time:.1f}x faster",
        flush=True,
    )


def naive_accuracy(machine, poses, T):
    """Worst-case accuracy of each design with a Pinocchio call per candidate and pose."""
    out = np.empty(len(T))
    for i, t in enumerate(T):
        worst = 0.0
        for pose in poses:
            J, p = jacobian_and_tool_position(machine, pose)
            worst = max(worst, float((np.abs(tool_point_jacobian(J, p)) @ t).max()))
        out[i] = worst
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--no-previous", action="store_true", help="skip the previous method")
    parser.add_argument("--optimiser", action="store_true", help="part 0 only (the optimiser)")
    parser.add_argument("--floors", action="store_true", help="the floors of part 0 only")
    parser.add_argument("--seeds", type=int, default=1, help="seeds of the floors (default 1)")
    parser.add_argument("--repair", action="store_true", help="the repair per call only")
    args = parser.parse_args()
    previous = not args.no_previous
    print(f"python {platform.python_version()}, numpy {np.__version__}, {os.cpu_count()} cores")
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    if args.repair:
        repair_rows()
        print(f"load average while measuring: {os.getloadavg()[0]:.2f}")
        return
    if args.floors:
        floors(args.seeds)
        print(f"load average while measuring: {os.getloadavg()[0]:.2f}")
        return
    optimiser_rows()
    whole_process()
    floors(args.seeds)
    if args.optimiser:
        print(f"load average while measuring: {os.getloadavg()[0]:.2f}")
        return
    pallet = load(ROBOTS / "pallet_changer.urdf")
    times = []
    for seed in range(5):
        start = time.perf_counter()
        result = map_accuracy(pallet, "paper", seed=seed)
        times.append(time.perf_counter() - start)
    print(
        f"1. paper example (pop 16, 30 gen, {result.evaluations} evaluations): median "
        f"{statistics.median(times) * 1e3:.1f} ms over 5 seeds (min {min(times) * 1e3:.1f} ms)"
    )
    print(
        f"2. tolerance formulation at the defaults (pop {ToleranceFormulation.default_pop}, "
        f"{GENERATIONS_PER_VARIABLE} generations per searched tolerance, at least 200; 100 "
        "random poses and the corners, 200 exact levels, cheapest selection); previous: pop "
        "300, 100 gen"
    )
    for name in BUNDLED:
        mapping_row(name, load(ROBOTS / f"{name}.urdf"), previous, target="20um")
    for name, (tool, options) in SHARED_RUNS.items():
        if (SHARED / name).is_file():
            mapping_row(name.removesuffix(".urdf"), load(SHARED / name, tool), previous, **options)
        else:
            print(f"{name}: not found beside the repository, skipped")
    vmc = load(ROBOTS / "vmc_3axis.urdf")
    print("3. vmc_3axis, 1008 poses, population 100, 200 generations")
    mapping_row("vmc_3axis 1008 poses", vmc, previous, target="20um", poses=1000, pop=100,
                gen=200)  # fmt: skip

    poses = ua.sample_poses(vmc, 1000, seed=0)
    f = ToleranceFormulation.from_options(vmc, {"poses": 1000})
    T = np.random.default_rng(0).uniform(f.lower, f.upper, (100, len(f.lower)))
    repeats = 200
    start = time.perf_counter()
    for _ in range(repeats):
        fast = f.accuracy(T)
    vectorised = (time.perf_counter() - start) / repeats
    start = time.perf_counter()
    slow = naive_accuracy(vmc, poses, T)
    naive = time.perf_counter() - start
    assert np.allclose(fast, slow, rtol=1e-12), "the two evaluations disagree"
    print(
        f"4. 100 designs x {len(poses)} poses: through the {len(f.position_rows)} pruned rows "
        f"{vectorised * 1e3:.3f} ms per population, a Pinocchio call per candidate and pose "
        f"{naive:.2f} s; ratio {naive / vectorised:.0f}x; max difference "
        f"{np.abs(fast - slow).max():.1e} m"
    )
    print(f"load average while measuring: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
