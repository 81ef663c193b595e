"""Where the runs of a sweep execute: in this process (one worker), in local worker processes,
or on an existing Dask cluster. All three run :func:`execute` on the same :class:`Task` and
:class:`ShippedBuild`, and yield :class:`Outcome` s as the runs finish.

Each FMU is built once, in the main process, and shipped to the workers as bytes with its
digest (a cluster's workers may be on other machines): a local worker gets every build once
when it starts, a Dask worker once, as the result of a task its runs depend on; each writes the
FMU once into a folder of its own and runs it from there.
"""

from __future__ import annotations

import hashlib
import os
import signal
import tempfile
import time
from abc import ABC, abstractmethod
from collections import Counter
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ..errors import CableRobotsError, ClusterUnavailableError, InputError
from ..output import atomic_path
from .adapters import StudyAdapter

if TYPE_CHECKING:
    from concurrent.futures import ProcessPoolExecutor

DASK_CONNECT_TIMEOUT_S = 5.0


@dataclass(frozen=True)
class ShippedBuild:
    """One build as the workers get it: the FMU's bytes and digest, its structural values and
    what its runs share (the adapter's ``prepare``)."""

    index: int
    structure: dict[str, int | str]
    fmu_name: str
    digest: str
    content: bytes = field(repr=False)
    context: Any = field(default=None, repr=False)

    @classmethod
    def of(cls, index: int, structure: dict[str, int | str], fmu: Path, context: Any) -> ShippedBuild:
        content = Path(fmu).read_bytes()
        return cls(index, dict(structure), Path(fmu).name, hashlib.sha256(content).hexdigest(), content, context)

    def fmu_path(self, folder: Path) -> Path:
        """The FMU written into ``folder`` (once per folder and digest)."""
        target = Path(folder) / self.digest[:16] / self.fmu_name
        if not target.is_file():
            with atomic_path(target) as tmp:
                tmp.write_bytes(self.content)
        return target


@dataclass(frozen=True)
class Task:
    """One run: its index in the runs table, its build and its start values."""

    run: int
    build: int
    values: dict[str, float]


@dataclass(frozen=True)
class Outcome:
    """A finished run: ``status`` ok (with ``metrics``) or failed (with a one-line ``error``)."""

    run: int
    status: str
    metrics: dict[str, float]
    error: str
    time_s: float


def describe_error(err: BaseException) -> str:
    """One line naming the cause (the CLI's wording for our own errors)."""
    text = str(err) if isinstance(err, CableRobotsError) else f"{type(err).__name__}: {err}"
    return " ".join(text.split()) or type(err).__name__


def execute(adapter: StudyAdapter, build: ShippedBuild, task: Task, folder: Path) -> Outcome:
    """Run ``task``; a failure of the run is an outcome, not an exception (KeyboardInterrupt
    still propagates)."""
    started = time.perf_counter()
    try:
        metrics = adapter.run(build.fmu_path(folder), build.context, build.structure, dict(task.values))
        return Outcome(task.run, "ok", metrics, "", time.perf_counter() - started)
    except Exception as err:  # a failed run is kept with its error and does not stop the others
        return Outcome(task.run, "failed", {}, describe_error(err), time.perf_counter() - started)


class Executor(ABC):
    """Runs tasks; :meth:`run` yields their outcomes as they finish."""

    description: dict[str, Any]

    @abstractmethod
    def start(self, adapter: StudyAdapter, builds: Sequence[ShippedBuild]) -> None:
        """Ship the builds to the workers."""

    @abstractmethod
    def run(self, tasks: Sequence[Task]) -> Iterator[Outcome]:
        """The outcomes of ``tasks``, in the order they finish."""

    @abstractmethod
    def close(self) -> None:
        """Release the workers."""


class InProcess(Executor):
    """One run after the other in this process (``--workers 1``)."""

    def __init__(self) -> None:
        self.description = {"kind": "this process", "workers": 1}
        self._folder = tempfile.TemporaryDirectory(prefix="cablerobots-sweep-")

    def start(self, adapter, builds) -> None:
        self.adapter, self.builds = adapter, {b.index: b for b in builds}

    def run(self, tasks) -> Iterator[Outcome]:
        for task in tasks:
            yield execute(self.adapter, self.builds[task.build], task, Path(self._folder.name))

    def close(self) -> None:
        self._folder.cleanup()


# The state of a local worker process, set once by its initializer.
_WORKER: dict[str, Any] = {}


def _init_local_worker(adapter: StudyAdapter, builds: Sequence[ShippedBuild], folder: str) -> None:
    _WORKER.update(adapter=adapter, builds={b.index: b for b in builds}, folder=Path(folder), running=False)

    def interrupt_a_run(signum, frame):  # Ctrl-C reaches the whole process group: stop the run, not the worker
        if _WORKER["running"]:
            raise KeyboardInterrupt

    signal.signal(signal.SIGINT, interrupt_a_run)


INTERRUPTED = "interrupted"


def _run_in_local_worker(task: Task) -> Outcome:
    """:func:`execute` in a local worker; status ``interrupted`` when Ctrl-C stopped the run."""
    _WORKER["running"] = True
    started = time.perf_counter()
    try:
        return execute(_WORKER["adapter"], _WORKER["builds"][task.build], task, _WORKER["folder"])
    except KeyboardInterrupt:
        return Outcome(task.run, INTERRUPTED, {}, "interrupted", time.perf_counter() - started)
    finally:
        _WORKER["running"] = False


class LocalProcesses(Executor):
    """``workers`` local processes (forkserver, like the FMU builds: the main process may run threads).

    A worker that dies (an FMU crashing its process) breaks the pool and every run not yet
    finished with it. Those runs go to a new pool; a run that was unfinished at two breaks then
    runs alone, and fails only if it breaks a pool of its own: a crash fails its own run, not
    the runs beside it. A run that SIGINT stopped in its worker while this process goes on (a
    signal sent to the workers only, or to a process group whose leader ignores it) runs again."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self.description = {"kind": "local processes", "workers": workers}
        self._folder = tempfile.TemporaryDirectory(prefix="cablerobots-sweep-")
        self._pool: ProcessPoolExecutor | None = None

    def start(self, adapter, builds) -> None:
        self.adapter, self.builds = adapter, list(builds)

    def _new_pool(self, workers: int) -> ProcessPoolExecutor:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("forkserver"),
                                   initializer=_init_local_worker,
                                   initargs=(self.adapter, self.builds, self._folder.name))

    def run(self, tasks) -> Iterator[Outcome]:
        queue, breaks = list(tasks), Counter[int]()
        while queue:
            together = [t for t in queue if breaks[t.run] < 2]
            batches = [(together, self.workers)] if together else []
            batches += [([t], 1) for t in queue if breaks[t.run] >= 2]
            queue = []
            for batch, workers in batches:
                unfinished, interrupted = yield from self._run_batch(batch, workers)
                queue += interrupted
                for task in unfinished:
                    if len(batch) == 1:
                        yield Outcome(task.run, "failed", {}, "the worker process died running it (the FMU "
                                      "crashed the process)", 0.0)
                    else:
                        breaks[task.run] += 1
                        queue.append(task)

    def _run_batch(self, batch: list[Task], workers: int):
        """Yields the outcomes of ``batch`` in a pool of its own; returns the tasks a broken pool
        lost and those SIGINT stopped."""
        from concurrent.futures import as_completed
        from concurrent.futures.process import BrokenProcessPool

        pool = self._pool = self._new_pool(min(workers, len(batch)))
        futures = {pool.submit(_run_in_local_worker, task): task for task in batch}
        lost, interrupted = [], []
        try:
            for future in as_completed(futures):
                try:
                    outcome = future.result()
                except BrokenProcessPool:
                    lost.append(futures[future])
                    continue
                if outcome.status == INTERRUPTED:
                    interrupted.append(futures[future])
                else:
                    yield outcome
        finally:
            for future in futures:
                future.cancel()
        pool.shutdown(wait=True)
        self._pool = None
        return lost, interrupted

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
        self._folder.cleanup()


def _run_on_dask(adapter: StudyAdapter, build: ShippedBuild, task: Task) -> Outcome:
    """:func:`execute` on a Dask worker, in the worker's own folder (removed when it stops)."""
    from distributed import get_worker

    folder = Path(get_worker().local_directory) / "cablerobots-sweep"
    return execute(adapter, build, task, folder)


def _shipped(build: ShippedBuild) -> ShippedBuild:
    """A build as a task's result, which the cluster can recompute (:meth:`DaskCluster.start`)."""
    return build


def _probe(address: str, timeout_s: float) -> None:
    """Is a Dask scheduler at ``address``? A malformed address is bad input; a TCP port where
    nothing listens is refused at once (the Dask client would retry until its timeout, then take
    as long again to close); a server that is not a scheduler (one that never answers, or answers
    in another protocol) is refused within ``timeout_s`` (the client's handshake has no time limit,
    and a reply in another protocol can crash it)."""
    import socket

    from distributed.comm import parse_address
    from distributed.comm.addressing import parse_host_port

    try:
        scheme, location = parse_address(address)
        host, port = parse_host_port(location) if scheme in ("tcp", "tls") else (None, None)
    except (ValueError, TypeError) as err:
        raise InputError(f"--dask {address}: not a Dask scheduler address ({describe_error(err)}); "
                         "give tcp://HOST:PORT") from None
    if host is None:
        return
    try:
        socket.create_connection((host, port), timeout=timeout_s).close()
    except OSError as err:
        raise ClusterUnavailableError(
            f"no Dask scheduler answered at {address} within {timeout_s:g} s ({err.strerror or describe_error(err)}): "
            "start the cluster, or check the address (tcp://HOST:8786)") from None
    if scheme != "tcp":
        return  # tls: the handshake needs the cluster's certificates, which the client is given
    try:
        identity = _identify(address, timeout_s)
    except Exception as err:  # garbage read as a frame length gives MemoryError, silence TimeoutError
        reason = "no answer" if isinstance(err, TimeoutError) else f"a reply in another protocol: {type(err).__name__}"
        raise ClusterUnavailableError(
            f"{address} does not answer as a Dask scheduler within {timeout_s:g} s ({reason}): "
            "check the address (the scheduler's port, by default 8786)") from None
    if not isinstance(identity, dict) or identity.get("type") != "Scheduler":
        raise ClusterUnavailableError(f"{address} is not a Dask scheduler (it says it is "
                                      f"{identity.get('type') if isinstance(identity, dict) else identity!r})")


def _identify(address: str, timeout_s: float) -> object:
    """The reply of ``address`` to Dask's handshake and identity request, within ``timeout_s``."""
    import asyncio

    from distributed.comm import connect

    async def ask() -> object:
        comm = await connect(address, timeout=timeout_s)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()

    async def bounded() -> object:
        return await asyncio.wait_for(ask(), timeout_s)

    return asyncio.run(bounded())


class DaskCluster(Executor):
    """An existing Dask distributed cluster, reached through its scheduler's address."""

    def __init__(self, address: str, timeout_s: float = DASK_CONNECT_TIMEOUT_S) -> None:
        try:
            from distributed import Client
        except ImportError:
            raise ClusterUnavailableError("--dask needs the Dask client: pip install 'cablerobots[dask]' "
                                          "(the distributed package)") from None
        self.address = address
        _probe(address, timeout_s)
        try:
            self.client = Client(address, timeout=timeout_s, set_as_default=False)
        except (OSError, TimeoutError) as err:
            raise ClusterUnavailableError(
                f"no Dask scheduler answered at {address} within {timeout_s:g} s ({describe_error(err)}): "
                "start the cluster, or check the address (tcp://HOST:8786)") from None
        workers = self.client.scheduler_info(n_workers=-1).get("workers", {})
        self.description = {"kind": "dask", "address": address, "workers": len(workers)}
        self._builds: dict[int, Any] = {}

    def start(self, adapter, builds) -> None:
        # Each build is the result of a task, not scattered data: when every worker holding it dies
        # (a crashing FMU retried on the others), the scheduler makes it again from the task; the
        # copies of scattered data would be gone, and every run not yet finished cancelled with them.
        self.adapter = adapter
        self._builds = {b.index: self.client.submit(_shipped, b, key=f"cablerobots-build-{b.index}-{b.digest[:16]}")
                        for b in builds}

    def run(self, tasks) -> Iterator[Outcome]:
        """All runs at once; those the cluster lost (the workers running or holding them died too
        often: Dask counts every run queued on a dying worker, not only the one that crashed it)
        run again one at a time at the end, so that a crash fails its own run only."""
        lost = yield from self._run_together(tasks)
        for task in lost:
            yield from self._run_together([task], keep_lost=False)

    def _submit(self, task: Task):
        return self.client.submit(_run_on_dask, self.adapter, self._builds[task.build], task, pure=False)

    def _run_together(self, tasks: Sequence[Task], keep_lost: bool = True):
        """Yields the outcomes of ``tasks``; returns the tasks the cluster lost (with
        ``keep_lost``; otherwise they are failed runs with the cluster's reason)."""
        from distributed import as_completed

        futures = {self._submit(task): task for task in tasks}
        lost = []
        try:
            for future in as_completed(list(futures), loop=self.client.loop):
                try:
                    outcome = future.result()
                except Exception as err:  # the cluster lost the run (a worker died too often)
                    if keep_lost:
                        lost.append(futures[future])
                        continue
                    outcome = Outcome(futures[future].run, "failed", {},
                                      f"the cluster lost the run: {describe_error(err)}", 0.0)
                yield outcome
        finally:
            self.client.cancel([f for f in futures if not f.done()])
        return sorted(lost, key=lambda task: task.run)

    def close(self) -> None:
        self.client.close()


def make_executor(workers: int | None, dask: str | None) -> Executor:
    """The executor the command line asks for: a Dask cluster, else ``workers`` local processes
    (default: one per core); ``workers`` = 1 runs them in this process."""
    if dask:
        return DaskCluster(dask)
    workers = workers or os.cpu_count() or 1
    return InProcess() if workers == 1 else LocalProcesses(workers)
