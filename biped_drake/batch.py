"""Batches of runs, shared by `sweep`, `tune` and `evaluate`: one executor and one way
to name a scenario field.

Jobs travel as YAML text and plain numbers, never as pickled systems, so the same batch
runs on a local process pool or on a Dask cluster (`Client.get_executor()`) with the
same results. A job that raises, or whose worker dies, comes back as an error result;
the other jobs are kept.
"""

import contextlib
import copy
import multiprocessing
import re
import traceback
from concurrent.futures import ProcessPoolExecutor, as_completed
from urllib.parse import urlparse

from biped_drake.config import ConfigError, Scenario, validate

_PART = re.compile(r"^([A-Za-z_]\w*)(?:\[(\d+)\])?$")


class BatchError(Exception):
    """An executor that cannot be opened; the message says why."""


# ---------------------------------------------------------------- dotted paths


def _walk_path(scenario, path):
    """(container, key) of the field at `path`, or ConfigError naming the bad part.
    Parts are attribute or mapping names, list items by index: `a.b[2].c`."""
    obj, parts = scenario, path.split(".")
    for depth, part in enumerate(parts):
        match = _PART.match(part)
        if not match:
            raise ConfigError(f"parameter {path!r}: cannot parse {part!r}")
        name, index = match.group(1), match.group(2)
        where = ".".join(parts[: depth + 1])
        if isinstance(obj, dict):
            if name not in obj:
                raise ConfigError(f"parameter {path!r}: no field {where!r}")
        elif name.startswith("_") or not hasattr(obj, name) or callable(getattr(obj, name)):
            raise ConfigError(f"parameter {path!r}: no field {where!r}")
        container, key = obj, name
        if index is not None:
            seq = _get(container, key)
            if not isinstance(seq, list) or int(index) >= len(seq):
                raise ConfigError(f"parameter {path!r}: {where!r} has no such item")
            container, key = seq, int(index)
        if depth == len(parts) - 1:
            return container, key
        obj = _get(container, key)


def _get(container, key):
    return container[key] if isinstance(container, (dict, list)) else getattr(container, key)


def get_parameter(scenario, path):
    return _get(*_walk_path(scenario, path))


def with_parameter(scenario: Scenario, path: str, value: float) -> Scenario:
    """A validated copy of `scenario` with the numeric field at `path` set to `value`."""
    current = get_parameter(scenario, path)
    if isinstance(current, bool) or not isinstance(current, (int, float)):
        raise ConfigError(f"parameter {path!r} is not a numeric field")
    if isinstance(current, int) and value != int(value):
        raise ConfigError(f"parameter {path!r} is an integer field, got {value:g}")
    out = copy.deepcopy(scenario)
    container, key = _walk_path(out, path)
    if isinstance(container, (dict, list)):
        container[key] = type(current)(value)
    else:
        setattr(container, key, type(current)(value))
    validate(out)
    return out


# ---------------------------------------------------------------- executors


def check_scheduler(address):
    """A Dask scheduler address must be tcp://HOST:PORT."""
    url = urlparse(address)
    try:
        port = url.port
    except ValueError:
        port = None
    if url.scheme != "tcp" or not url.hostname or port is None:
        raise BatchError(f"--scheduler must be tcp://HOST:PORT, got {address!r}")


@contextlib.contextmanager
def open_executor(*, workers=1, scheduler=None):
    """A `concurrent.futures` executor: a pool of `workers` local processes, or the
    executor of the Dask scheduler at `scheduler`. On exit, or on an interrupt, pending
    jobs are cancelled and local workers stopped, so none outlives the batch."""
    if scheduler:
        check_scheduler(scheduler)
        try:
            from distributed import Client
        except ImportError:
            raise BatchError("--scheduler needs the dask distributed package: "
                             "pip install 'biped-drake[dask]'") from None
        try:
            client = Client(scheduler, timeout="10s")
        except (OSError, TimeoutError) as e:
            raise BatchError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from None
        try:
            yield client.get_executor()
        finally:
            client.close()
        return
    if workers < 1:
        raise BatchError(f"--workers must be >= 1, got {workers}")
    # Forked workers inherit the imported pydrake, so each job skips that start-up.
    executor = ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("fork"))
    try:
        yield executor
    except BaseException:
        executor.shutdown(wait=False, cancel_futures=True)
        for process in multiprocessing.active_children():
            process.terminate()
        raise
    executor.shutdown()


def guarded(function, job):
    """Runs `function(job)`; any failure, Drake's C++ aborts (SystemExit) included, comes
    back as {"ok": False, "error": ...} instead of ending the batch."""
    try:
        return {"ok": True, **function(job)}
    except KeyboardInterrupt:
        raise
    except BaseException as e:  # noqa: B036 - a crashed job must not lose the others
        return {"ok": False, "error": f"{type(e).__name__}: {e}".strip(), "traceback": traceback.format_exc(limit=3)}


def run_jobs(executor, function, jobs, progress=None):
    """`guarded(function, job)` for every job on `executor`; results in job order.
    `function` must be importable by name (a module-level function)."""
    futures = {executor.submit(guarded, function, job): i for i, job in enumerate(jobs)}
    results = [None] * len(jobs)
    for future in as_completed(futures):
        i = futures[future]
        try:
            results[i] = future.result()
        except Exception as e:  # the worker process itself died
            results[i] = {"ok": False, "error": f"worker crashed: {type(e).__name__}: {e}"}
        if progress:
            progress(i, results[i])
    return results
