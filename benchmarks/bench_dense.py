"""Benchmark of dense workspaces: the previous row pruning and repair beside the new, one run.

Run from the repository root (each case in a fresh process, one after the other, so that
the peak memory is each method's own):

    python benchmarks/bench_dense.py                   # 1,000 and 10,000 poses
    python benchmarks/bench_dense.py --poses 1000      # one size
    python benchmarks/bench_dense.py --no-previous     # the new method only
    python benchmarks/bench_dense.py --machine vmc_3axis --no-cli
    python benchmarks/bench_dense.py --machine vmc_3axis --no-five-axis

For vmc_3axis at the defaults of ``map`` (target 20 um, population 200, 15 generations per
searched tolerance, at least 200) with N random poses and the corners, the setup of the
worst case before (``_previous_dense.previous_setup``: Jacobians pose by pose with a
Pinocchio forward pass each, the exact pruning with every copy of a row) and now (the
Jacobians in one batch, the copies dropped before the pruning), with the same optimiser:
the time of the poses, the Jacobians, the pruning, the setup and the whole mapping
in-process (and its CPU time), the hypervolume ratio, the rows kept and the peak memory;
then the five-axis machines' setup alone at the largest N; then ``urdf-accuracy map`` as a
whole process.

For head_table_5axis at the same defaults:

* pruning: the rows kept and the time of the previous pruning (``_previous_dense.py``:
  every row against the heaviest, the survivors against each other only where that fitted
  a budget) and of the new exact one, on the same Jacobians;
* the mapping in-process: setup (poses, Jacobians, rows), NSGA-II and the exact reference,
  the hypervolume ratio, and the peak resident memory of the process (``ru_maxrss``), the
  previous formulation (previous pruning, evaluation over every row, the previous repair)
  against the shipped one;
* the whole process of the command line, ``urdf-accuracy map ROBOT --target 20um --poses
  N``, under ``/usr/bin/time -v`` (wall time and peak memory).

``--scan`` (:func:`scan_main`): the rotary machines (head_table_5axis, table_table_5axis) at
the same defaults, the previous scan and check (``_previous_scan.py``: single precision over
every column, the near rows by ``np.nonzero`` of the (population, rows) mask) beside the
shipped one, on the same rows, each in a fresh process: CPU seconds of the setup, of the
whole ``map_accuracy`` and of the scans in it, wall seconds, the hypervolume ratio and the
peak resident memory (``--poses 0``: the default poses, 100 random and the corners).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
MACHINES = ["vmc_3axis", "head_table_5axis"]

CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, {bench!r})
import numpy as np
from urdf_accuracy import load_machine
from urdf_accuracy.kinematics import pose_jacobians
from urdf_accuracy.mapping import ToleranceFormulation, map_accuracy
from urdf_accuracy.mapping._rows import prune
from _previous_dense import PreviousTolerance, previous_prune

machine = load_machine({robot!r})
cls = PreviousTolerance if {previous!r} else ToleranceFormulation
start = time.perf_counter()
f = cls.from_options(machine, {{"poses": {poses}, "target": "20um"}})
setup = time.perf_counter() - start
result = map_accuracy(machine, f)
total = time.perf_counter() - start
blocks = np.abs(f.position_jacobians).reshape(-1, f.position_jacobians.shape[2])
start = time.perf_counter()
kept = (previous_prune if {previous!r} else prune)(blocks)
pruning = time.perf_counter() - start
print(json.dumps({{
    "rows": len(f.position_rows), "all_rows": len(blocks), "kept_check": len(kept),
    "pruning": pruning, "setup": setup, "total": total, "hv": result.hypervolume_ratio,
    "rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
}}))
"""


def child(robot: Path, poses: int, previous: bool) -> dict:
    code = CHILD.format(
        bench=str(REPO / "benchmarks"), robot=str(robot), poses=poses, previous=previous
    )
    return run_child(code)


def run_child(code: str) -> dict:
    """Run a child script in a fresh interpreter; its last line of output, read as JSON."""
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=REPO
    )
    if out.returncode:
        raise SystemExit(out.stderr.strip().splitlines()[-1])
    return json.loads(out.stdout.strip().splitlines()[-1])


def cli(robot: Path, poses: int) -> tuple[float, float]:
    """Wall time (s) and peak memory (MiB) of ``urdf-accuracy map`` as a whole process."""
    command = [sys.executable, "-m", "urdf_accuracy", "map", str(robot), "--target", "20um",
               "--poses", str(poses)]  # fmt: skip
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    timer = shutil.which("time") or "/usr/bin/time"
    start = time.perf_counter()
    out = subprocess.run([timer, "-v", *command], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - start
    found = re.search(r"Maximum resident set size \(kbytes\): (\d+)", out.stderr)
    return wall, (int(found.group(1)) / 1024 if found else float("nan"))


SCAN_MACHINES = ["head_table_5axis", "table_table_5axis"]

SCAN_CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, {bench!r})
from urdf_accuracy import load_machine
from urdf_accuracy.mapping import ToleranceFormulation, _scan, map_accuracy
import _previous_scan

machine = load_machine({robot!r})
cls = _previous_scan.PreviousScanTolerance if {previous!r} else ToleranceFormulation
spent = [0.0]
for owner in (_previous_scan.RowScan, _scan.RowScan):  # CPU time inside the scans
    def timed(self, *args, _scan=owner.scan, **kwargs):
        start = time.process_time()
        try:
            return _scan(self, *args, **kwargs)
        finally:
            spent[0] += time.process_time() - start
    owner.scan = timed
wall, cpu = time.perf_counter(), time.process_time()
options = {{"target": "20um", **({{"poses": {poses}}} if {poses} else {{}})}}  # 0: the defaults
f = cls.from_options(machine, options)
setup = time.process_time() - cpu
result = map_accuracy(machine, f)
print(json.dumps({{
    "rows": len(f.position_rows), "setup": setup, "map_cpu": time.process_time() - cpu - setup,
    "scan_cpu": spent[0], "wall": time.perf_counter() - wall, "hv": result.hypervolume_ratio,
    "rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
}}))
"""


def scan_child(robot: Path, poses: int, previous: bool) -> dict:
    """One mapping in a fresh process, with the previous scan or the shipped one."""
    code = SCAN_CHILD.format(
        bench=str(REPO / "benchmarks"), robot=str(robot), poses=poses, previous=previous
    )
    return run_child(code)


def scan_main(machines: list[str], sizes: list[int], previous: bool) -> None:
    """The rotary machines: the previous scan and check beside the shipped ones."""
    print("case                         | method   | rows   | setup CPU | map CPU (scans) "
          "| wall    | HV     | peak RSS")  # fmt: skip
    for name in machines:
        robot = REPO / "robots" / f"{name}.urdf"
        for poses in sizes:
            runs = {"new": scan_child(robot, poses, False)}
            if previous:
                runs["previous"] = scan_child(robot, poses, True)
            for method in ("previous", "new"):
                if method in runs:
                    r = runs[method]
                    size = f"{poses:6d} p" if poses else "defaults"
                    print(f"{name:18s} {size} | {method:8s} | {r['rows']:6d} | "
                          f"{r['setup']:7.1f} s | {r['map_cpu']:6.1f} s ({r['scan_cpu']:5.1f} s) | "
                          f"{r['wall']:5.1f} s | {r['hv']:.4f} | {r['rss_mib']:5.0f} MiB")  # fmt: skip
            if "previous" in runs:
                p, n = runs["previous"], runs["new"]
                scans = (f"scans {p['scan_cpu'] / n['scan_cpu']:.2f}x less CPU"
                         if p["scan_cpu"] and n["scan_cpu"] else "no scan before")  # fmt: skip
                print(f"{'':27s}  | ratio    | {scans}, map {p['map_cpu'] / n['map_cpu']:.2f}x "
                      f"less CPU, wall {p['wall'] / n['wall']:.2f}x")  # fmt: skip
            sys.stdout.flush()


SETUP_CHILD = r"""
import json, resource, sys, time
sys.path.insert(0, {bench!r})
from urdf_accuracy import load_machine
from urdf_accuracy.kinematics import pose_jacobians
from urdf_accuracy.machine import sample_poses
from urdf_accuracy.mapping import ToleranceFormulation, map_accuracy
from urdf_accuracy.mapping._rows import prune
from _previous_dense import (
    previous_exact_prune, previous_pose_jacobians, previous_sample_poses, previous_setup,
)

previous = {previous!r}
machine = load_machine({robot!r})
jacobians = previous_pose_jacobians if previous else pose_jacobians
pruning = previous_exact_prune if previous else prune
start = time.perf_counter()
poses = (previous_sample_poses(machine, {poses}) if previous
         else sample_poses(machine, {poses}, 0, True))
t_poses = time.perf_counter() - start
start = time.perf_counter()
Jp, Jw = jacobians(machine, poses)
t_jacobians = time.perf_counter() - start
start = time.perf_counter()
for J in (Jp, Jw):
    kept = pruning(abs(J).reshape(-1, J.shape[2]))
t_pruning = time.perf_counter() - start
out = {{"poses": t_poses, "jacobians": t_jacobians, "pruning": t_pruning}}
if {optimise!r}:
    cpu, start = time.process_time(), time.perf_counter()
    if previous:
        with previous_setup():
            f = ToleranceFormulation.from_options(machine, {{"poses": {poses}, "target": "20um"}})
    else:
        f = ToleranceFormulation.from_options(machine, {{"poses": {poses}, "target": "20um"}})
    setup = time.perf_counter() - start
    result = map_accuracy(machine, f)
    out.update(setup=setup, total=time.perf_counter() - start, cpu=time.process_time() - cpu,
               hv=result.hypervolume_ratio, rows=len(f.position_rows),
               all_rows=3 * len(f.poses),
               rss_mib=resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
else:
    out.update(setup=t_poses + t_jacobians + t_pruning)
print(json.dumps(out))
"""


def setup_child(robot: Path, poses: int, previous: bool, optimise: bool) -> dict:
    """One run of the setup (poses, Jacobians, pruning) and, if asked, the whole mapping."""
    code = SETUP_CHILD.format(
        bench=str(REPO / "benchmarks"), robot=str(robot), poses=poses, previous=previous,
        optimise=optimise,
    )  # fmt: skip
    return run_child(code)


def bench_setup(sizes: list[int], previous: bool, with_cli: bool, five_axis: bool) -> None:
    """vmc_3axis at the defaults of ``map``: the setup before (per-pose Jacobians, pruning
    with the copies) beside now (batched Jacobians, copies dropped first), the same optimiser;
    then the five-axis machines' setup alone (no optimisation)."""
    print("\nsetup of a dense workspace (issue 18 item 4): poses, Jacobians (Jp, Jw), "
          "pruning of both, then map in-process")  # fmt: skip
    print("case                     | method   | poses  | Jacobians | pruning | setup  | "
          "map total (CPU)   | HV     | rows kept (of)  | peak RSS")  # fmt: skip
    cases = [("vmc_3axis", n, True) for n in sizes]
    if five_axis:
        cases += [(name, max(sizes), False) for name in ("head_table_5axis", "table_table_5axis")]
    for name, poses, optimise in cases:
        robot = REPO / "robots" / f"{name}.urdf"
        runs = {"new": setup_child(robot, poses, False, optimise)}
        if previous:
            runs["previous"] = setup_child(robot, poses, True, optimise)
        for method in ("previous", "new"):
            if method not in runs:
                continue
            r = runs[method]
            line = (f"{name:17s} {poses:6d} | {method:8s} | {r['poses']:5.2f}s | "
                    f"{r['jacobians']:8.2f}s | {r['pruning']:6.2f}s | {r['setup']:5.2f}s")  # fmt: skip
            if optimise:
                line += (f" | {r['total']:6.2f}s ({r['cpu']:5.2f}s) | {r['hv']:.4f} | "
                         f"{r['rows']:5d} ({r['all_rows']:6d}) | {r['rss_mib']:4.0f} MiB")  # fmt: skip
            print(line)
        if "previous" in runs:
            p, n = runs["previous"], runs["new"]
            line = (f"{'':24s} | ratio    | Jacobians {p['jacobians'] / n['jacobians']:.1f}x, "
                    f"pruning {p['pruning'] / n['pruning']:.1f}x, setup "
                    f"{p['setup'] / n['setup']:.1f}x faster")  # fmt: skip
            if optimise:
                line += f", map {p['total'] / n['total']:.2f}x faster"
            print(line)
        if with_cli and optimise:
            wall, rss = cli(robot, poses)
            print(f"{'':24s} | CLI      | urdf-accuracy map {name}.urdf --target 20um --poses "
                  f"{poses}: {wall:.2f} s whole process, {rss:.0f} MiB peak")  # fmt: skip
        sys.stdout.flush()


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, action="append", help="random poses (repeatable)")
    parser.add_argument("--machine", action="append", choices=MACHINES)
    parser.add_argument("--no-previous", action="store_true", help="the new method only")
    parser.add_argument("--no-cli", action="store_true", help="skip the whole-process runs")
    parser.add_argument("--scan", action="store_true", help="the rotary machines' scan")
    parser.add_argument("--scan-machine", action="append", choices=SCAN_MACHINES)
    parser.add_argument(
        "--no-five-axis", action="store_true", help="skip the five-axis machines' setup"
    )
    args = parser.parse_args(argv)
    sizes = args.poses or [1000, 10000]
    print(f"bench_dense: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, load average {os.getloadavg()[0]:.1f}")  # fmt: skip
    if args.scan:
        return scan_main(args.scan_machine or SCAN_MACHINES, sizes, not args.no_previous)
    machines = args.machine or MACHINES
    if "vmc_3axis" in machines:
        bench_setup(sizes, not args.no_previous, not args.no_cli, not args.no_five_axis)
    if machines == ["vmc_3axis"]:
        return
    print("\ncase                        | method   | rows kept (of)    | pruning | setup  | "
          "map total | HV     | peak RSS")  # fmt: skip
    for name in [m for m in machines if m != "vmc_3axis"]:
        robot = REPO / "robots" / f"{name}.urdf"
        for poses in sizes:
            runs = {"new": child(robot, poses, False)}
            if not args.no_previous:
                runs["previous"] = child(robot, poses, True)
            for method in ("previous", "new"):
                if method not in runs:
                    continue
                r = runs[method]
                print(f"{name:17s} {poses:6d} p | {method:8s} | {r['rows']:6d} ({r['all_rows']:6d})"
                      f"   | {r['pruning']:6.2f}s | {r['setup']:5.1f}s | {r['total']:8.1f}s | "
                      f"{r['hv']:.4f} | {r['rss_mib']:6.0f} MiB")  # fmt: skip
            if "previous" in runs:
                p, n = runs["previous"], runs["new"]
                print(f"{'':26s}  | ratio    | pruning {p['pruning'] / n['pruning']:.1f}x faster, "
                      f"map {p['total'] / n['total']:.2f}x faster, memory "
                      f"{p['rss_mib'] / n['rss_mib']:.2f}x less")  # fmt: skip
            if args.no_cli:
                continue
            wall, rss = cli(robot, poses)
            print(f"{'':26s}  | CLI      | urdf-accuracy map {name}.urdf --target 20um --poses "
                  f"{poses}: {wall:.1f} s whole process, {rss:.0f} MiB peak")  # fmt: skip
            sys.stdout.flush()


if __name__ == "__main__":
    main()
