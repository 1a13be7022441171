"""One BLAS thread for the mapping's small arrays, set the cheapest way that holds.

The mapping's arrays are small: a second BLAS thread costs more in waiting than it saves,
and OpenBLAS's idle thread spins (numpy's import alone costs 0.1 s more CPU on the other
core with two threads than with one). ``urdf-accuracy map`` run as a program asks for one
thread before numpy is imported (:func:`start_single_threaded`: ``OPENBLAS_NUM_THREADS=1``
unless it is set already), so that OpenBLAS never starts a second one; :func:`one_blas_thread`
then has nothing to do. Anywhere else (the Python API, numpy imported already, another BLAS
than numpy's bundled OpenBLAS, the variable set otherwise) it limits the BLAS with
threadpoolctl for the duration of the work, as before.
"""

from __future__ import annotations

import contextlib
import os
import sys

__all__ = ["one_blas_thread", "start_single_threaded"]

#: The variable numpy's bundled OpenBLAS reads when it is loaded.
VARIABLE = "OPENBLAS_NUM_THREADS"
#: numpy's name of its bundled OpenBLAS (``numpy.__config__.CONFIG``), the library whose
#: threads the variable is known to set (built with pthreads, not OpenMP).
BUNDLED = "scipy-openblas"

_started_single = False


def start_single_threaded() -> bool:
    """Before numpy is imported: its BLAS will start with one thread.

    Sets ``OPENBLAS_NUM_THREADS=1`` unless the variable is set (a user's value is kept), in
    this process's environment (the children it starts inherit it).

    Returns:
        Whether the BLAS starts single-threaded (numpy not imported yet and the variable 1).
    """
    global _started_single
    if "numpy" in sys.modules:
        return _started_single
    os.environ.setdefault(VARIABLE, "1")
    _started_single = os.environ[VARIABLE] == "1"
    return _started_single


def _single_from_start() -> bool:
    """Whether numpy's BLAS runs one thread since its start (see the module docstring)."""
    if not _started_single or os.environ.get(VARIABLE) != "1":
        return False
    import numpy as np

    blas = np.__config__.CONFIG.get("Build Dependencies", {}).get("blas", {})
    return blas.get("name") == BUNDLED


def one_blas_thread() -> contextlib.AbstractContextManager:
    """A context in which numpy's BLAS runs one thread.

    Nothing to do where the BLAS started single-threaded (:func:`start_single_threaded`),
    else threadpoolctl's limit (it scans the loaded libraries: 10-20 ms here).
    """
    if _single_from_start():
        return contextlib.nullcontext()
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")
