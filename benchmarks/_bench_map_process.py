"""``map``'s whole process, previous beside new: ``python benchmarks/bench_startup.py --map``.

See the docstring of ``bench_startup.py``. Every figure of a run is measured in the same run,
the previous package's beside this tree's, so that the load of a shared machine weighs on
both; CPU seconds (user + system) are the figures to compare while others run.
"""

from __future__ import annotations

import json
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ARGS = ["map", "robots/vmc_3axis.urdf", "--target", "20um"]
#: ``--no-loop``: the same with a loop of one generation of 8 (the process outside the loop).
NO_LOOP = ["--pop", "8", "--gen", "1"]

#: The split inside one process (CPU seconds), printed as JSON by the child. Where the
#: package has it, BLAS starts single-threaded first, as ``map`` run as the program does.
SPLIT = r"""
import contextlib, io, json, sys, time
try:
    from urdf_accuracy._blas import start_single_threaded
    start_single_threaded()
except ImportError:
    pass
c0 = time.process_time()
import urdf_accuracy.cli._map
c1 = time.process_time()
import urdf_accuracy.mapping._api as api
from urdf_accuracy.mapping import ToleranceFormulation as T
spent = {"setup": 0.0, "nsga": 0.0, "reference": 0.0}
def timed(label, f):
    def g(*a, **k):
        s = time.process_time()
        try:
            return f(*a, **k)
        finally:
            spent[label] += time.process_time() - s
    return g
api.run_nsga = timed("nsga", api.run_nsga)
T.reference = timed("reference", T.reference)
T.__init__ = timed("setup", T.__init__)
from urdf_accuracy.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    main(sys.argv[1:])
c2 = time.process_time()
print(json.dumps({"file": urdf_accuracy.__file__, "imports": c1 - c0, "main": c2 - c1,
                  "modules": len(sys.modules), **spent}))
"""

#: The exact reference alone: the frozen previous solver beside the batched one.
REFERENCE = r"""
import json, sys, time
import numpy as np
sys.path.insert(0, {bench!r})
from urdf_accuracy import load_machine
from urdf_accuracy.mapping import ToleranceFormulation
from urdf_accuracy.mapping._exact import ExactSolver
from _previous_exact import ExactSolver as Previous
out = {{}}
for name in ("vmc_3axis", "head_table_5axis"):
    f = ToleranceFormulation.from_options(load_machine(f"robots/{{name}}.urdf"), {{"target": "20um"}})
    times, fronts = {{}}, {{}}
    for label, cls in (("previous", Previous), ("batched", ExactSolver)):
        cls(f).front(200)  # warm: first calls, lazy imports
        runs = []
        for _ in range(3):
            s = time.process_time()
            fronts[label] = cls(f).front(200)
            runs.append(time.process_time() - s)
        times[label] = min(runs)
    a, b = fronts["previous"], fronts["batched"]
    cost = float(np.max(np.abs(a.objectives - b.objectives) / np.abs(a.objectives)))
    design = float(np.max(np.abs(a.designs - b.designs) / np.abs(a.designs)))
    out[name] = {{"rows": len(f.position_rows), **times, "cost": cost, "design": design,
                 "batched_levels": b.batched}}
print(json.dumps(out))
"""


#: The batched exact front alone in the package on PYTHONPATH (CPU s, best of 5).
FRONT = r"""
import json, time
from urdf_accuracy import load_machine
from urdf_accuracy.mapping import ToleranceFormulation
from urdf_accuracy.mapping._exact import ExactSolver
out = {}
for name in ("vmc_3axis", "head_table_5axis"):
    f = ToleranceFormulation.from_options(load_machine(f"robots/{name}.urdf"), {"target": "20um"})
    ExactSolver(f).front(200)
    runs = []
    for _ in range(5):
        s = time.process_time()
        ExactSolver(f).front(200)
        runs.append(time.process_time() - s)
    out[name] = min(runs)
print(json.dumps(out))
"""


def front_times(repo: Path, path: Path) -> dict[str, float]:
    """The batched exact front's CPU seconds per machine, in the package at path."""
    out = subprocess.run([sys.executable, "-P", "-c", FRONT], cwd=repo, env=_env(path),
                         check=True, capture_output=True, text=True).stdout  # fmt: skip
    return json.loads(out.strip().splitlines()[-1])


def package_copy(repo: Path, dest: Path, commit: str | None, compiled: bool) -> Path:
    """A copy of the package in dest (of a commit, or this tree), compiled if asked."""
    dest.mkdir(parents=True)
    if commit:
        archive = subprocess.run(["git", "archive", commit, "urdf_accuracy"], cwd=repo,
                                 check=True, capture_output=True).stdout  # fmt: skip
        subprocess.run(["tar", "-x", "-C", str(dest)], input=archive, check=True)
    else:
        ignore = shutil.ignore_patterns("__pycache__", "*.pyc")
        shutil.copytree(repo / "urdf_accuracy", dest / "urdf_accuracy", ignore=ignore)
    if compiled:
        subprocess.run([sys.executable, "-m", "compileall", "-q", str(dest / "urdf_accuracy")],
                       check=True, stdout=subprocess.DEVNULL)  # fmt: skip
    return dest


#: ``OPENBLAS_NUM_THREADS`` of a row: unset (the program's own choice), or a value kept.
BLAS = "OPENBLAS_NUM_THREADS"


def _env(path: Path, blas: str | None = None) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k != BLAS}
    return {**env, "PYTHONPATH": str(path), **({BLAS: blas} if blas else {})}


def _script() -> list[str]:
    script = shutil.which("urdf-accuracy")
    return [script] if script else [sys.executable, "-m", "urdf_accuracy"]


def whole_process(
    repo: Path, path: Path, blas: str | None = None, args: list[str] = ARGS
) -> tuple[float, float]:
    """Wall and CPU seconds (user + system) of one run of the command, output discarded."""
    # (the console script puts its own folder first on sys.path, not the working folder)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([*_script(), *args], cwd=repo, env=_env(path, blas), check=True,
                   stdout=subprocess.DEVNULL)  # fmt: skip
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime


def split(repo: Path, path: Path, args: list[str] = ARGS) -> dict[str, float]:
    """The CPU split of one in-process run (the child checks it runs the copy)."""
    out = subprocess.run([sys.executable, "-P", "-c", SPLIT, *args], cwd=repo, env=_env(path),
                         check=True, capture_output=True, text=True).stdout  # fmt: skip
    figures = json.loads(out.strip().splitlines()[-1])
    if not str(figures.pop("file")).startswith(str(path)):
        raise SystemExit(f"the child did not import the copy in {path}")
    return figures


def import_totals(repo: Path, path: Path) -> dict[str, float]:
    """``python -X importtime -c 'import urdf_accuracy.cli._map'``: self ms by group, total."""
    err = subprocess.run([sys.executable, "-P", "-X", "importtime", "-c", "import urdf_accuracy.cli._map"],
                         cwd=repo, env=_env(path), check=True, capture_output=True,
                         text=True).stderr  # fmt: skip
    groups = {"urdf_accuracy": 0.0, "numpy + pinocchio": 0.0, "other": 0.0}
    total, count = 0.0, 0
    for line in err.splitlines():
        m = re.match(r"import time:\s+(\d+) \|\s+(\d+) \|( *)(\S+)", line)
        if not m:
            continue
        own, top, name = int(m.group(1)) / 1e3, m.group(4).split(".")[0], m.group(4)
        count += 1
        if top == "urdf_accuracy":
            groups["urdf_accuracy"] += own
        elif top in ("numpy", "pinocchio", "coal", "eigenpy", "cmeel"):
            groups["numpy + pinocchio"] += own
        else:
            groups["other"] += own
        if name == "urdf_accuracy.cli._map":
            total = int(m.group(2)) / 1e3
    return {**groups, "total": total, "modules": count}


def map_figures(
    repo: Path, previous: str, runs: int, steps: list[str] | None = None, no_loop: bool = False
) -> None:
    """Print the figures of ``--map`` (see the module docstring).

    Args:
        repo: The repository (its working tree is "new").
        previous: The commit of the previous figures.
        runs: Runs of each row (medians; the split and imports: the least).
        steps: Commits between the two, each a row of the whole process (with ``.pyc``), so
            that every change is measured beside the others in the same run.
        no_loop: Run ``map`` with a loop of one generation of 8 (:data:`NO_LOOP`): the
            process outside the NSGA-II loop, whose time varies less from run to run.
    """
    args = [*ARGS, *NO_LOOP] if no_loop else ARGS
    print(f"\nmap's whole process: urdf-accuracy {' '.join(args)}  (median of {runs} runs;")
    print(
        f"load average {os.getloadavg()[0]:.1f}: CPU seconds are the ones to compare; wall "
        "includes waiting)"
    )
    with tempfile.TemporaryDirectory() as tmp:
        copies = {}
        for label, commit in ((f"previous ({previous})", previous), ("new (this tree)", None)):
            for compiled in (False, True):
                where = Path(tmp) / f"{'prev' if commit else 'new'}-{int(compiled)}"
                copies[label, compiled, None] = package_copy(repo, where, commit, compiled)
        for i, commit in enumerate(steps or []):
            where = Path(tmp) / f"step{i}"
            copies[f"step {commit}", True, None] = package_copy(repo, where, commit, True)
        # this tree with numpy's OpenBLAS started on two threads (a value of the user's is
        # kept: threadpoolctl limits it during the run, as before the start on one thread)
        copies["new, BLAS 2 threads", True, "2"] = copies["new (this tree)", True, None]
        # the copies' runs interleaved, so that a change of the load weighs on all of them
        timings: dict[tuple, list[tuple[float, float]]] = {k: [] for k in copies}
        splits: dict[str, list[dict[str, float]]] = {}
        imports: dict[str, list[dict[str, float]]] = {}
        measured = [(f"previous ({previous})", True), ("new (this tree)", True)]
        for _ in range(runs):
            for (label, compiled, blas), path in copies.items():
                timings[label, compiled, blas].append(whole_process(repo, path, blas, args))
                if (label, compiled) in measured and blas is None:
                    splits.setdefault(label, []).append(split(repo, path, args))
                    imports.setdefault(label, []).append(import_totals(repo, path))
        print(f"{'package':<22} {'.pyc':<5} {'wall (s)':>9} {'CPU (s)':>8}")
        for (label, compiled, _), values in timings.items():
            wall = statistics.median(v[0] for v in values)
            cpu = statistics.median(v[1] for v in values)
            print(f"{label:<22} {'yes' if compiled else 'no':<5} {wall:9.2f} {cpu:8.2f}")
        print("\nin-process split, CPU seconds (with .pyc; each the least of the runs):")
        print(f"{'package':<22} {'imports':>8} {'setup':>6} {'NSGA-II':>8} {'reference':>9} "
              f"{'rest':>6} {'modules':>8}")  # fmt: skip
        for label, values in splits.items():
            s = {k: min(v[k] for v in values) for k in values[0]}
            rest = min(v["main"] - v["setup"] - v["nsga"] - v["reference"] for v in values)
            print(f"{label:<22} {s['imports']:8.3f} {s['setup']:6.3f} {s['nsga']:8.3f} "
                  f"{s['reference']:9.3f} {rest:6.3f} {int(s['modules']):8d}")  # fmt: skip
        print("\npython -X importtime -c 'import urdf_accuracy.cli._map' (ms, with .pyc; least):")
        print(
            f"{'package':<22} {'ours':>6} {'numpy+pin':>9} {'other':>6} {'total':>6} {'modules':>8}"
        )
        for label, values in imports.items():
            t = {k: min(v[k] for v in values) for k in values[0]}
            print(f"{label:<22} {t['urdf_accuracy']:6.0f} {t['numpy + pinocchio']:9.0f} "
                  f"{t['other']:6.0f} {t['total']:6.0f} {int(t['modules']):8d}")  # fmt: skip
        print(
            "\nthe batched exact front alone (200 levels, CPU s, best of 5), previous beside new:"
        )
        fronts = {}
        for _ in range(2):  # interleaved, the least of each
            for label in (f"previous ({previous})", "new (this tree)"):
                for name, value in front_times(repo, copies[label, True, None]).items():
                    fronts[label, name] = min(value, fronts.get((label, name), value))
        for name in ("vmc_3axis", "head_table_5axis"):
            a, b = fronts[f"previous ({previous})", name], fronts["new (this tree)", name]
            print(f"{name:<18} {a:8.3f} {b:8.3f}  {a / b:5.2f}x")
    bench = str(Path(__file__).resolve().parent)
    out = subprocess.run([sys.executable, "-c", REFERENCE.format(bench=bench)], cwd=repo,
                         env=_env(repo), check=True, capture_output=True, text=True).stdout  # fmt: skip
    print("\nthe exact reference alone (200 levels, CPU s, best of 3, in one process):")
    print(
        f"{'machine':<18} {'rows':>5} {'previous':>9} {'batched':>8} {'ratio':>6}  "
        "max rel. difference cost / design"
    )
    for name, r in json.loads(out.strip().splitlines()[-1]).items():
        print(f"{name:<18} {r['rows']:5d} {r['previous']:9.3f} {r['batched']:8.3f} "
              f"{r['previous'] / r['batched']:6.1f}  {r['cost']:.1e} / {r['design']:.1e}")  # fmt: skip
