"""The symbolic verification in a second process, while the caller does its own work.

``rbk-sym generate`` proves the model and emits C; the two are independent until the report
is written, so on a machine with two cores they run side by side.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager

from rbk_sym.verify.engine import run_verification
from rbk_sym.verify.kept import kept_report
from rbk_sym.verify.report import Report

__all__ = ["proven", "verifying"]


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on every platform
        return os.cpu_count() or 1


def _symbolic_report() -> Report:
    return run_verification(timings=False, progress=None)


#: The report once this process has it: the proofs of the code it runs, which cannot change.
_proven: list[Report] = []


def _keep(get: Callable[[], Report]) -> Callable[[], Report]:
    def report() -> Report:
        if not _proven:
            _proven.append(get())
        return _proven[0]

    return report


def proven() -> bool:
    """True when this process has the report already (kept for its code, or proven before)."""
    return bool(_proven)


@contextmanager
def verifying() -> Iterator[Callable[[], Report]]:
    """Start the symbolic body's verification (``timings=False``); yield a wait for its report.

    The kept report of this code (:func:`~rbk_sym.verify.kept.kept_report`) when it holds;
    with one core the verification runs when the report is asked for; if the caller fails,
    the second process is stopped. A process proves its model once and keeps the report. A fresh interpreter
    (``spawn``) is used, never ``fork``, which is unsafe in a process with threads.
    """
    if not _proven and (kept := kept_report()) is not None:
        _proven.append(kept)  # the report of this very code, proven before
    if _proven or _cores() < 2:
        yield _keep(_symbolic_report)
        return
    pool = multiprocessing.get_context("spawn").Pool(1)
    try:
        result = pool.apply_async(_symbolic_report)
        yield _keep(result.get)
    except BaseException:
        pool.terminate()  # the caller failed: its report is not needed
        raise
    else:
        pool.close()
    finally:
        pool.join()
