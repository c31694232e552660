"""Per-test JAX compile accounting, a pytest plugin: for each test, XLA backend compile
time and count, tracing and lowering time, and persistent-cache hits and misses, from
`jax.monitoring`'s events in the test process (a subprocess's compiles are not seen).
One JSON line per test in $COMPILE_REPORT_DIR/compiles-<pid>.jsonl (default /tmp).

  PYTHONPATH=$PWD:experiments/results/ci_time_2026-12-20 \
    python -m pytest -q -n 2 --dist loadfile --durations=0 -p compile_report
"""

import collections
import json
import os
import time

import jax
import pytest

_current = {"test": "<import>"}
_totals = collections.defaultdict(collections.Counter)  # test id -> event name -> seconds or count


def _on_duration(event: str, duration: float, **_) -> None:
    totals = _totals[_current["test"]]
    totals[event.rsplit("/", 1)[-1]] += duration
    if event.endswith("backend_compile_duration"):
        totals["n_compiles"] += 1


def _on_event(event: str, **_) -> None:  # cache_hits, cache_misses, ...
    _totals[_current["test"]][event.rsplit("/", 1)[-1]] += 1


jax.monitoring.register_event_duration_secs_listener(_on_duration)
jax.monitoring.register_event_listener(_on_event)


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    _current["test"] = item.nodeid
    start = time.time()
    yield
    totals = _totals[item.nodeid]
    totals["wall"] = time.time() - start  # setup, call and teardown
    path = os.path.join(os.environ.get("COMPILE_REPORT_DIR", "/tmp"), f"compiles-{os.getpid()}.jsonl")
    with open(path, "a") as file:
        file.write(json.dumps({"id": item.nodeid, **totals}) + "\n")
