"""Run one benchmark case in a fresh process under a memory cap and a timeout (shared by the scripts).

A fresh ``spawn`` process makes ``ru_maxrss`` that case's own peak memory; the address-space cap and
the timeout turn a solver that would exhaust the machine into a reported row instead of a crash.
"""

from __future__ import annotations

import multiprocessing as mp
import resource
from typing import Any, Callable


def _child(target: Callable[..., dict], args: tuple, cap_bytes: int, queue: Any) -> None:
    resource.setrlimit(resource.RLIMIT_AS, (cap_bytes, cap_bytes))
    try:
        outcome = target(*args)
    except MemoryError:
        outcome = {"error": "out of memory"}
    except Exception as exc:  # noqa: BLE001 - the benchmark reports every failure
        outcome = {"error": f"{type(exc).__name__}: {str(exc)[:70]}"}
    outcome["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    queue.put(outcome)


def run_isolated(target: Callable[..., dict], args: tuple, *, cap_gb: float, timeout: float) -> dict:
    """``target(*args)`` (a module-level function returning a dict) in a fresh process; its dict with
    ``peak_rss_mb`` added, or ``{"error": …}`` saying why it stopped."""
    context = mp.get_context("spawn")
    queue = context.Queue()
    process = context.Process(target=_child, args=(target, args, int(cap_gb * 2**30), queue))
    process.start()
    process.join(timeout)
    if process.is_alive():
        process.kill()
        process.join()
        return {"error": f"timeout > {timeout:.0f} s"}
    if queue.empty():
        return {"error": f"killed (exit {process.exitcode}; memory cap {cap_gb:g} GB?)"}
    return queue.get()
