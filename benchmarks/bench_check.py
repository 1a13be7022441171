"""Speed and memory of the Monte Carlo of machines (``check``): the previous all-exact path
(benchmarks/_previous_check.py: every machine drawn at once and evaluated exactly at every pose)
beside streaming + screening, in one run, each case in a fresh process (its peak memory).

    python benchmarks/bench_check.py            # 1e4, 1e5, 1e6 machines, vmc_3axis and head_table
    python benchmarks/bench_check.py --quick    # 1e4 and 1e5 only

Then the time of one chunk, and a local Dask cluster of 2 workers on 10^6 machines, with the
extrapolation to 10^9 machines.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROBOTS = HERE.parent / "robots"
#: The previous path refused more than this many pose-samples.
PREVIOUS_LIMIT = 50_000_000


def _case(machine_name: str):
    import numpy as np

    import urdf_accuracy as ua

    machine = ua.load_machine(ROBOTS / f"{machine_name}.urdf")
    if machine_name == "vmc_3axis":  # the tolerances of bench_workspace.py, 108 poses
        t = np.tile([2e-6, 1.5e-6, 1e-6, 4e-6, 3e-6, 2e-6], 3)
        poses = ua.sample_poses(machine, 100, seed=0)
    else:  # 44 errors (sidecar groups on), 82 poses
        t = np.where([p.kind == "length" for p in machine.parameters], 2e-6, 5e-6)
        poses = ua.sample_poses(machine, 50, seed=0)
    worst = ua.workspace.worst_case_errors(machine, t, poses).max()
    return machine, t, poses, 0.8 * worst  # a target some machines miss


def child(method: str, machine_name: str, machines: int) -> dict:
    """One case in this process: seconds, peak RSS, counts."""
    import urdf_accuracy as ua

    machine, t, poses, target = _case(machine_name)
    start = time.perf_counter()
    if method == "previous":
        sys.path.insert(0, str(HERE))
        from _previous_check import monte_carlo_check as previous

        result = previous(machine, t, poses, target, samples=machines, seed=0)
        within, exact = int(result.within.all(axis=0).sum()), machines
    else:
        result = ua.monte_carlo_check(machine, t, poses, target, samples=machines, seed=0)
        within, exact = result.n_within, result.n_exact
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # MB (Linux: kB)
    return {"seconds": seconds, "peak_mb": peak, "within": within, "exact": exact,
            "poses": len(poses), "errors": len(t)}  # fmt: skip


def run_child(method: str, machine_name: str, machines: int) -> dict:
    out = subprocess.run(
        [sys.executable, __file__, "--child", method, machine_name, str(machines)],
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def side_by_side(sizes: list[int]) -> None:
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores; ratios are of one run")
    print(
        f"{'machine':<18} {'machines':>9}  {'previous (all exact)':>29}  "
        f"{'streaming + screening':>29}  {'exact':>8}  speed-up"
    )
    for name in ("vmc_3axis", "head_table_5axis"):
        for n in sizes:
            new = run_child("new", name, n)
            if n * new["poses"] > PREVIOUS_LIMIT:
                old, old_text = None, f"{'refused (> 5e7 pose-samples)':>29}"
            else:
                old = run_child("previous", name, n)
                old_text = f"{n / old['seconds']:>9,.0f} /s {old['peak_mb']:>7.0f} MB"
                old_text = f"{old_text:>29}"
            new_text = f"{n / new['seconds']:>9,.0f} /s {new['peak_mb']:>7.0f} MB"
            share = 100.0 * new["exact"] / n
            ratio = f"{old['seconds'] / new['seconds']:.1f}x" if old else "-"
            print(
                f"{name + ' (' + str(new['poses']) + ')':<18} {n:>9,}  {old_text}  "
                f"{new_text:>29}  {share:>6.3f} %  {ratio}"
                f"   yield {new['within'] / n:.6f}"
                + (f" (previous {old['within'] / n:.6f}, other draws)" if old else "")
            )


def per_chunk_and_cluster(machines: int) -> None:
    """The time of a chunk; a local cluster of 2 workers; 10^9 machines extrapolated."""
    import distributed

    import urdf_accuracy as ua
    from urdf_accuracy.workspace._screening import pose_model
    from urdf_accuracy.workspace._stream import CHUNK, Study, run_chunk

    machine, t, poses, target = _case("vmc_3axis")
    study = Study(pose_model(machine, poses), t, "uniform", 3.0, target, None, "axis", 0,
                  10 * CHUNK, 1)  # fmt: skip
    start = time.perf_counter()
    for index in range(8):
        run_chunk(study, index * CHUNK, (index + 1) * CHUNK)
    per_chunk = (time.perf_counter() - start) / 8
    rate = CHUNK / per_chunk
    print(
        f"\nOne chunk of {CHUNK} machines x {len(poses)} poses (vmc_3axis): {per_chunk:.3f} s "
        f"({rate:,.0f} machines/s); 10^9 machines: {1e9 / rate / 3600:.1f} h on one core, "
        f"{1e9 / rate / 3600 / 100:.2f} h on 100 such workers"
    )
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as c,
        distributed.Client(c) as client,
    ):
        start = time.perf_counter()
        spread = ua.monte_carlo_check(machine, t, poses, target, samples=machines, client=client)
        cluster_seconds = time.perf_counter() - start
    serial_start = time.perf_counter()
    serial = ua.monte_carlo_check(machine, t, poses, target, samples=machines)
    serial_seconds = time.perf_counter() - serial_start
    assert spread.n_within == serial.n_within
    print(
        f"{machines:,} machines: serial {serial_seconds:.1f} s, local Dask cluster of 2 worker "
        f"processes {cluster_seconds:.1f} s (ratio {serial_seconds / cluster_seconds:.2f}x; "
        f"same counts: {serial.n_within:,} within)"
    )


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--child", nargs=3)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    if args.child:
        method, name, n = args.child
        print(json.dumps(child(method, name, int(n))))
        return
    side_by_side([10_000, 100_000] if args.quick else [10_000, 100_000, 1_000_000])
    per_chunk_and_cluster(200_000 if args.quick else 1_000_000)


if __name__ == "__main__":
    main()
