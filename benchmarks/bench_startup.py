"""Start-up and suite time: what a user waits for before any work, beside bare Python.

    python benchmarks/bench_startup.py            # start-up figures (median of 7 runs)
    python benchmarks/bench_startup.py --suite    # and the whole test suite, once
    python benchmarks/bench_startup.py --map      # map's whole process, previous beside new

``--map`` times ``urdf-accuracy map robots/vmc_3axis.urdf --target 20um`` (the defaults) as
a user runs it, for the package at ``--previous`` (a commit, default main at the start of
issue 18 item 5's start-up work; extracted with ``git archive``) beside this tree, each from
a copy of the package put first on PYTHONPATH: once without ``.pyc`` files (this environment
sets PYTHONDONTWRITEBYTECODE, so every run compiles the package's sources) and once after
``python -m compileall`` (as a normal install has them); ``--steps COMMIT ...`` adds a row
per commit between them (``--no-loop``: all of it with ``--pop 8 --gen 1``, the process
outside the NSGA-II loop, which varies less), and a last row runs this tree with ``OPENBLAS_NUM_THREADS=2`` (as
before ``map`` started numpy's BLAS on one thread). It prints wall and CPU seconds
(user + system of the child, median of ``--map-runs``), the split inside the process (CPU:
imports, the formulation's setup, NSGA-II, the exact reference, the rest), the
``python -X importtime`` totals of ``import urdf_accuracy.cli._map`` and the exact reference
alone, the frozen previous solver (``_previous_exact.py``, one level after the other)
beside the batched one, in one process.

Each command runs in a fresh interpreter (as a user runs it), so every figure includes
Python's own start-up, which the first row measures alone. The targets are those the project
set itself: ``--help`` within 0.3 s of bare Python, ``import urdf_accuracy`` within 0.5 s,
``info`` on the 3-axis machine under 1.5 s in all, the suite under 90 s.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PY = sys.executable
#: The previous figures of ``--map``: main at the start of issue 18 item 5's start-up work
#: (the work before it, issue 18's first start-up round, started from 6355228).
PREVIOUS = "93759e0"


def cli(*args: str) -> list[str]:
    """The console script if installed, else ``python -m urdf_accuracy``."""
    script = shutil.which("urdf-accuracy")
    return [script, *args] if script else [PY, "-m", "urdf_accuracy", *args]


CASES = [
    ("python -c pass", [PY, "-c", "pass"], None),
    ("urdf-accuracy --help", cli("--help"), ("bare", 0.3)),
    ("python -c 'import urdf_accuracy'", [PY, "-c", "import urdf_accuracy"], ("bare", 0.5)),
    (
        "urdf-accuracy info robots/vmc_3axis.urdf",
        cli("info", "robots/vmc_3axis.urdf"),
        ("all", 1.5),
    ),
    (
        "python -c 'load_machine(vmc_3axis)'",
        [PY, "-c", "import urdf_accuracy as ua; ua.load_machine('robots/vmc_3axis.urdf')"],
        None,
    ),
]


def wall(command: list[str]) -> float:
    """Wall time (s) of one run of a command, output discarded."""
    start = time.perf_counter()
    subprocess.run(command, cwd=REPO, check=True, stdout=subprocess.DEVNULL, env=os.environ)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--suite", action="store_true", help="also time the whole test suite")
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument(
        "--map", action="store_true", help="map's whole process, previous beside new"
    )
    parser.add_argument("--map-only", action="store_true", help="only the --map figures")
    parser.add_argument("--map-runs", type=int, default=3)
    parser.add_argument("--previous", default=PREVIOUS, help=f"commit (default {PREVIOUS})")
    parser.add_argument(
        "--no-loop", action="store_true",
        help="--map with --pop 8 --gen 1: the process outside the NSGA-II loop",
    )  # fmt: skip
    parser.add_argument(
        "--steps", nargs="*", default=[], metavar="COMMIT",
        help="commits between --previous and this tree: a row each (whole process)",
    )  # fmt: skip
    args = parser.parse_args()
    if args.map or args.map_only:
        from _bench_map_process import map_figures

        map_figures(REPO, args.previous, args.map_runs, args.steps, args.no_loop)
        if args.map_only:
            return
    print(f"Python {sys.version.split()[0]}, {os.cpu_count()} cores; median of {args.runs} runs")
    print(f"{'command':<45} {'wall (s)':>9} {'- bare (s)':>11}  target")
    bare = None
    for label, command, target in CASES:
        wall(command)  # warm the file cache
        median = statistics.median(wall(command) for _ in range(args.runs))
        bare = median if bare is None else bare
        goal = ""
        if target:
            kind, limit = target
            value = median - bare if kind == "bare" else median
            mark = "met" if value <= limit else "MISSED"
            goal = f"{'+' if kind == 'bare' else '<'}{limit} s {'over bare' if kind == 'bare' else 'in all'}: {mark}"
        print(f"{label:<45} {median:9.3f} {median - bare:11.3f}  {goal}")
    if args.suite:
        start = time.perf_counter()
        done = subprocess.run(
            [PY, "-m", "pytest", "-q", "-p", "no:cacheprovider"],
            cwd=REPO,
            capture_output=True,
            text=True,
        )
        seconds = time.perf_counter() - start
        last = done.stdout.strip().splitlines()[-1] if done.stdout.strip() else "(no output)"
        mark = "met" if seconds < 90 else "MISSED"
        print(f"{'test suite (python -m pytest -q)':<45} {seconds:9.1f} {'':>11}  <90 s: {mark}")
        print(f"  {last}")


if __name__ == "__main__":
    main()
