"""What ``map`` loads and starts: stage names on first use, the formulations' registry, BLAS.

The start-up work must not change a result: the program's run (BLAS single-threaded from
numpy's start) and the in-process one (threadpoolctl's limit) give the same JSON document.
Nothing here times anything (``benchmarks/bench_startup.py --map-only`` does).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import urdf_accuracy.error_model as error_model
import urdf_accuracy.kinematics as kinematics
from urdf_accuracy import _blas
from urdf_accuracy.mapping import FORMULATIONS, PaperFormulation, ToleranceFormulation

REPO = Path(__file__).resolve().parents[1]
MAP = ["map", "robots/vmc_3axis.urdf", "--target", "20um", "--pop", "16", "--gen", "4"]
BUNDLED = np.__config__.CONFIG.get("Build Dependencies", {}).get("blas", {}).get("name")


@pytest.mark.parametrize("package", [error_model, kinematics])
def test_stage_names_load_on_first_use(package):
    assert sorted(package.__all__) == sorted(package._NAMES) == package.__dir__()
    for name in package.__all__:
        value = getattr(package, name)
        assert value is not None and value is getattr(package, name)
        module = sys.modules[f"{package.__name__}.{package._NAMES[name]}"]
        assert getattr(module, name) is value  # the private module's own object
    with pytest.raises(AttributeError, match="has no attribute 'nope'"):
        _ = package.nope


def test_the_registry_is_a_mapping_that_imports_on_look_up():
    assert list(FORMULATIONS) == ["paper", "tolerance", "catalogue"]
    assert len(FORMULATIONS) == 3 and "tolerance" in FORMULATIONS and "nope" not in FORMULATIONS
    assert FORMULATIONS["tolerance"] is ToleranceFormulation
    assert dict(FORMULATIONS.items())["paper"] is PaperFormulation
    with pytest.raises(KeyError):
        _ = FORMULATIONS["nope"]

    class Mine(ToleranceFormulation):
        pass

    FORMULATIONS["mine"] = Mine
    try:
        assert FORMULATIONS["mine"] is Mine and list(FORMULATIONS)[-1] == "mine"
        from urdf_accuracy.mapping._options import check_formulation

        assert check_formulation("mine") == "mine"
    finally:
        del FORMULATIONS["mine"]
    assert "mine" not in FORMULATIONS
    assert "mine" not in repr(FORMULATIONS) and "tolerance" in repr(FORMULATIONS)


def test_a_tolerance_run_loads_no_other_formulation():
    code = (
        "import sys\nfrom urdf_accuracy.mapping import FORMULATIONS\n"
        "FORMULATIONS['tolerance']\nprint(' '.join(sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True,
                         text=True, check=True).stdout.split()  # fmt: skip
    assert "urdf_accuracy.mapping._tolerance" in out
    for absent in ("_paper", "_catalogue", "_catalogue_options"):
        assert f"urdf_accuracy.mapping.{absent}" not in out


def _program(env: dict[str, str] | None = None) -> dict:
    """``urdf-accuracy map ... --json`` run as the program; what it printed and its BLAS."""
    code = (
        "import json, sys\n"
        f"sys.argv = ['urdf-accuracy', *{MAP!r}, '--json']\n"
        "from urdf_accuracy.cli import main\n"
        "loaded = 'threadpoolctl' in sys.modules\n"
        "import contextlib, io\n"
        "out = io.StringIO()\n"
        "with contextlib.redirect_stdout(out):\n"
        "    status = main()\n"
        "used = 'threadpoolctl' in sys.modules\n"
        "import gc\nfrozen = gc.get_freeze_count()\n"
        "from threadpoolctl import threadpool_info\n"
        "blas = [i['num_threads'] for i in threadpool_info() if i['user_api'] == 'blas']\n"
        "print(json.dumps({'status': status, 'loaded': loaded, 'used': used, 'blas': blas,"
        " 'frozen': frozen, 'doc': json.loads(out.getvalue())}))\n"
    )
    environ = {k: v for k, v in os.environ.items() if k != _blas.VARIABLE}
    done = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True,
                          text=True, check=True, env={**environ, **(env or {})})  # fmt: skip
    return json.loads(done.stdout.strip().splitlines()[-1])


def _without_times(doc: dict) -> dict:
    doc = dict(doc)
    doc.pop("provenance", None)
    doc.pop("wall_time", None)
    return doc


@pytest.mark.skipif(BUNDLED != _blas.BUNDLED, reason="numpy without its bundled OpenBLAS")
def test_map_as_the_program_starts_one_blas_thread_and_gives_the_same_result(capsys):
    from urdf_accuracy.cli import main

    run = _program()
    assert run["status"] == 0 and not run["loaded"]
    assert run["blas"] == [1] and not run["used"]  # one thread from the start, no threadpoolctl
    assert run["frozen"] > 10_000  # the program's objects frozen for the exit's collection
    import gc

    frozen = gc.get_freeze_count()
    assert main([*MAP, "--json"]) == 0  # in process: numpy imported, threadpoolctl's limit
    assert gc.get_freeze_count() == frozen  # (nothing frozen: the process goes on)
    here = json.loads(capsys.readouterr().out)
    assert _without_times(run["doc"]) == _without_times(here)
    # a user's own value is kept: then the run limits the BLAS with threadpoolctl
    kept = _program({_blas.VARIABLE: "2"})
    assert kept["blas"] == [2] and kept["used"]
    assert _without_times(kept["doc"]) == _without_times(here)


def test_one_blas_thread_in_process_limits_and_restores():
    from threadpoolctl import threadpool_info

    def threads() -> list[int]:
        return [i["num_threads"] for i in threadpool_info() if i["user_api"] == "blas"]

    before = threads()
    assert not _blas._single_from_start()  # numpy was imported before: no start to set
    with _blas.one_blas_thread():
        assert threads() == [1] * len(before)
    assert threads() == before
    assert _blas.start_single_threaded() is False  # too late: numpy is imported
