"""Batches of runs, shared by `sweep`, `tune` and `evaluate`: one executor.

Jobs travel as YAML text and plain numbers, never as pickled systems, so the same batch
runs on a local process pool or on a Dask cluster (`Client.get_executor()`) with the
same results. A job that raises, or whose worker dies, comes back as an error result;
the other jobs are kept, and a local batch goes on with a new worker.
"""

import contextlib
import ctypes
import multiprocessing
import os
import signal
import threading
import traceback
from concurrent.futures import as_completed
from multiprocessing.connection import wait
from urllib.parse import urlparse


class BatchError(Exception):
    """An executor that cannot be opened; the message says why."""


MAX_WORKERS_PER_CORE = 4  # more local workers than this only share the cores and the memory
DASK_CONNECT_TIMEOUT = 20.0  # s: a scheduler that has not answered by then is not one
PR_SET_PDEATHSIG = 1  # <linux/prctl.h>


def check_workers(workers):
    """--workers must be in [1, MAX_WORKERS_PER_CORE × the machine's cores]."""
    cores = os.cpu_count() or 1
    if not 1 <= workers <= MAX_WORKERS_PER_CORE * cores:
        raise BatchError(f"--workers must be in [1, {MAX_WORKERS_PER_CORE * cores}] "
                         f"({MAX_WORKERS_PER_CORE} per core on {cores} cores), got {workers}")


def check_scheduler(address):
    """A Dask scheduler address must be tcp://HOST:PORT."""
    url = urlparse(address)
    try:
        port = url.port
    except ValueError:
        port = None
    if url.scheme != "tcp" or not url.hostname or port is None:
        raise BatchError(f"--scheduler must be tcp://HOST:PORT, got {address!r}")


def _connect(address):
    """A Dask Client of the scheduler at `address`, or BatchError within
    DASK_CONNECT_TIMEOUT s: a server that is not a Dask scheduler (an HTTP server, a
    listener that never replies) can hold Client() far longer than its own timeout."""
    from distributed import Client

    box = {}

    def connect():
        try:
            box["client"] = Client(address, timeout=f"{DASK_CONNECT_TIMEOUT / 2:g}s")
        except BaseException as e:  # noqa: B036 - reported by the caller
            box["error"] = e

    thread = threading.Thread(target=connect, daemon=True)
    thread.start()
    thread.join(DASK_CONNECT_TIMEOUT)
    if "client" in box:
        return box["client"]
    reason = f"{type(box['error']).__name__}: {box['error']}" if "error" in box else (
        f"no answer within {DASK_CONNECT_TIMEOUT:g} s")
    raise BatchError(f"cannot reach the Dask scheduler at {address}: {reason.splitlines()[0]}")


@contextlib.contextmanager
def open_executor(*, workers=1, scheduler=None):
    """The executor of a batch: a `ForkPool` of `workers` local processes, or the
    `concurrent.futures` executor of the Dask scheduler at `scheduler`. On exit, or on an
    interrupt, pending jobs are cancelled and local workers stopped, so none outlives the
    batch."""
    if scheduler:
        check_scheduler(scheduler)
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise BatchError("--scheduler needs the dask distributed package: "
                             "pip install 'biped-drake[dask]'") from None
        client = _connect(scheduler)
        try:
            yield client.get_executor()
        finally:
            client.close()
        return
    check_workers(workers)
    yield ForkPool(workers)


def _exit_reason(exitcode):
    if exitcode is not None and exitcode < 0:
        try:
            name = signal.Signals(-exitcode).name
        except ValueError:  # a real-time signal has no name
            name = f"signal {-exitcode}"
        return f"killed by {name}" + (" (out of memory?)" if name == "SIGKILL" else "")
    return f"exited with status {exitcode} before it returned a result"


def _work(connection, parent, function, job):
    """A forked worker: one job, its result sent back, then gone."""
    # A terminal's Ctrl-C reaches the whole process group: the parent alone answers it
    # (stopping the workers), so no worker prints a traceback of its own.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    _die_with_parent(parent)
    try:
        result = guarded(function, job)
        try:
            connection.send(result)
        except Exception as e:  # a result that cannot be pickled
            connection.send({"ok": False, "error": f"the result could not be sent back: {type(e).__name__}: {e}"})
    finally:
        connection.close()
        os._exit(0)  # no atexit handlers or buffered output of the parent's


def _die_with_parent(parent):
    """Asks Linux to SIGKILL this process when its parent dies (a SIGKILLed batch leaves
    no worker behind), then checks that the parent has not already gone."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):
        pass  # not Linux: the parent's own clean-up is all there is
    if os.getppid() != parent:
        os._exit(1)


class ForkPool:
    """Local workers, one process forked per job (it inherits the imported pydrake, so no
    job pays that start-up), at most `workers` at once and never more than the jobs.

    A worker that dies (SIGKILL, the OOM killer, a crash inside Drake's C++) loses its own
    job and no other: the job comes back as an error naming the signal, and the pool
    goes on with the rest."""

    def __init__(self, workers):
        self.workers = workers

    def run_unordered(self, function, jobs):
        """Yields (job index, `guarded(function, job)`) as the jobs finish."""
        context = multiprocessing.get_context("fork")
        pending, running = list(enumerate(jobs)), {}
        try:
            while pending or running:
                while pending and len(running) < self.workers:
                    i, job = pending.pop(0)
                    reader, writer = context.Pipe(duplex=False)
                    process = context.Process(target=_work, args=(writer, os.getpid(), function, job), daemon=True)
                    process.start()
                    writer.close()
                    running[reader] = (i, process)
                for reader in wait(list(running)):
                    i, process = running[reader]
                    try:
                        result = reader.recv()
                    except (EOFError, OSError):  # it died before it sent its result
                        process.join()
                        result = {"ok": False, "error": f"worker crashed: {_exit_reason(process.exitcode)}"}
                    del running[reader]  # only now: an interrupt in recv still finds it to stop
                    reader.close()
                    process.join()
                    yield i, result
        finally:
            for reader, (_, process) in running.items():
                process.kill()
            for reader, (_, process) in running.items():
                process.join()
                reader.close()


def guarded(function, job):
    """Runs `function(job)`; any failure, Drake's C++ aborts (SystemExit) included, comes
    back as {"ok": False, "error": ...} instead of ending the batch."""
    try:
        return {"ok": True, **function(job)}
    except KeyboardInterrupt:
        raise
    except BaseException as e:  # noqa: B036 - a crashed job must not lose the others
        first = str(e).strip().splitlines()
        return {"ok": False, "error": f"{type(e).__name__}: {first[0] if first else ''}".strip(": "),
                "traceback": traceback.format_exc(limit=3)}


def _submitted(executor, function, jobs):
    """(job index, result) as they finish, from any `concurrent.futures` executor."""
    futures = {executor.submit(guarded, function, job): i for i, job in enumerate(jobs)}
    try:
        for future in as_completed(futures):
            try:
                result = future.result()
            except Exception as e:  # the worker process itself died
                result = {"ok": False, "error": f"worker crashed: {type(e).__name__}: {e}"}
            yield futures[future], result
    finally:
        for future in futures:
            future.cancel()


def run_jobs(executor, function, jobs, progress=None):
    """`guarded(function, job)` for every job on `executor` (a ForkPool or any
    `concurrent.futures` executor); results in job order. `function` must be importable by
    name (a module-level function)."""
    jobs = list(jobs)
    finished = executor.run_unordered(function, jobs) if isinstance(executor, ForkPool) else (
        _submitted(executor, function, jobs))
    results = [None] * len(jobs)
    for i, result in finished:
        results[i] = result
        if progress:
            progress(i, result)
    return results


def every_job_crashed(results):
    """BatchError when a batch has jobs and none of them ran (nothing worth writing)."""
    if results and not any(r["ok"] for r in results):
        raise BatchError(f"every one of the {len(results)} runs crashed; the first: {results[0]['error']}")


def probe_controller(factory):
    """Worker: resolves the controller factory named `factory`, as a trial will."""
    from biped_drake.control import resolve_factory

    resolve_factory(factory)
    return {}


def check_batch(executor, scenario):
    """Before any job runs: the scenario's controller builds here, with its params (a bad
    one fails once, not in every trial), and, on a Dask cluster, a worker can import it."""
    from biped_drake.diagram import build_diagram

    try:
        build_diagram(scenario, log=False)
    except RuntimeError as e:  # what Drake itself refuses
        lines = str(e).strip().splitlines()
        raise BatchError(f"the diagram could not be built: {lines[0] if lines else type(e).__name__}") from None
    if scenario.controller.factory and not isinstance(executor, ForkPool):
        (result,) = run_jobs(executor, probe_controller, [scenario.controller.factory])
        if not result["ok"]:
            raise BatchError(f"a Dask worker cannot load controller {scenario.controller.factory!r}: "
                             f"{result['error']} (it must be importable on every worker)")
