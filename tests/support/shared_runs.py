"""Long deterministic runs computed once per pytest session and shared by every test that asserts on
them, across the pytest-xdist workers of ``make test``.

A run is a call ``fn(*args, **kwargs)`` of a module-level function (an offline twin, a force
experiment): lockstep runs are deterministic, so the result a test reads back is bit for bit the one
it would compute itself. Results live in one folder of the session's base temp directory (the
controller's, which every xdist worker's own base temp sits in: fresh for each session, so a code
change never meets an old result and no code hash is needed); a file lock per run makes one process
compute it while any other that needs it waits for the file. A worker that needs several runs
computes those nobody has claimed in a pool of ``jobs`` processes, and picks up the ones another
worker claimed when they land, so two workers that need the same runs share the work.

A run that raises is stored as its exception: :meth:`SharedRuns.run_all` returns it in place of the
result (the test that needs it raises it), :meth:`SharedRuns.run` raises it.
"""
from __future__ import annotations

import concurrent.futures
import fcntl
import hashlib
import inspect
import os
import pickle
import sys
import traceback
from collections.abc import Callable, Hashable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

POLL_S = 0.5  # how often a worker with its own runs in flight looks for the ones another worker makes


@dataclass(frozen=True)
class Run:
    """``fn(*args, **kwargs)``; ``fn`` a module-level function (it is sent to a pool process)."""

    fn: Callable
    args: tuple = ()
    kwargs: dict = field(default_factory=dict)

    def key(self) -> str:
        """The run's name in the cache: the function's qualified name and the repr of every argument, defaults
        included (``offline(n, c)`` and ``offline(n, c, None)`` are one run), floats and arrays to the last bit."""
        import numpy as np

        bound = inspect.signature(self.fn).bind(*self.args, **self.kwargs)
        bound.apply_defaults()
        with np.printoptions(threshold=sys.maxsize, floatmode="unique"):  # arrays in full, every bit
            text = repr((self.fn.__module__, self.fn.__qualname__, sorted(bound.arguments.items())))
        return hashlib.sha256(text.encode()).hexdigest()[:32]


def _call(run: Run):
    """Run ``run`` (in a pool process); ("ok", result) or ("error", the exception, traceback attached)."""
    try:
        return "ok", run.fn(*run.args, **run.kwargs)
    except Exception as exc:  # handed to the test that needs the run
        exc.add_note("".join(traceback.format_exception(exc)))
        try:
            pickle.loads(pickle.dumps(exc))
        except Exception:
            exc = RuntimeError("".join(traceback.format_exception(exc)))
        return "error", exc


class SharedRuns:
    """The session's shared runs in ``folder`` (see the module docstring)."""

    def __init__(self, folder: Path, jobs: int = 2):
        self.folder = Path(folder)
        self.jobs = jobs
        self.folder.mkdir(parents=True, exist_ok=True)

    # ------------------------------------------------------------------ files
    def _result(self, key: str) -> Path:
        return self.folder / f"{key}.pkl"

    def _load(self, key: str):
        path = self._result(key)
        if not path.exists():
            return None
        with open(path, "rb") as f:
            return pickle.load(f)

    def _store(self, key: str, outcome) -> None:
        tmp = self.folder / f"{key}.{os.getpid()}.tmp"
        with open(tmp, "wb") as f:
            pickle.dump(outcome, f, protocol=pickle.HIGHEST_PROTOCOL)
        os.replace(tmp, self._result(key))  # atomic: a reader sees the whole result or none

    def _lock(self, key: str, block: bool) -> int | None:
        fd = os.open(self.folder / f"{key}.lock", os.O_CREAT | os.O_RDWR, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | (0 if block else fcntl.LOCK_NB))
        except OSError:
            os.close(fd)
            return None
        return fd

    @staticmethod
    def _unlock(fd: int) -> None:
        fcntl.flock(fd, fcntl.LOCK_UN)
        os.close(fd)

    # ------------------------------------------------------------------ runs
    def run_all(self, runs: Mapping[Hashable, Run]) -> dict:
        """Every run of ``runs`` (name -> Run): name -> its result, or the exception it raised.
        Those nobody computes yet are computed here, in the order given (put the longest first)."""
        return {name: value for name, (_, value) in self._outcomes(runs).items()}

    def run(self, run: Run):
        """One run's result; the exception it raised is raised."""
        status, value = self._outcomes({0: run})[0]
        if status != "ok":
            raise value
        return value

    def _outcomes(self, runs: Mapping[Hashable, Run]) -> dict:
        """name -> ("ok", result) or ("error", exception) for every run of ``runs``."""
        keys = {name: run.key() for name, run in runs.items()}
        out, waiting = {}, []
        for name in runs:
            found = self._load(keys[name])
            if found is None:
                waiting.append(name)
            else:
                out[name] = found
        pool, flying = None, {}  # future -> (name, lock fd)
        try:
            while waiting or flying:
                for name in list(waiting):  # claim what nobody computes, as far as the pool has room
                    if len(flying) >= self.jobs:
                        break
                    fd = self._lock(keys[name], block=False)
                    if fd is None:
                        continue  # another worker computes it
                    found = self._load(keys[name])
                    waiting.remove(name)
                    if found is not None:  # it landed between the look and the lock
                        self._unlock(fd)
                        out[name] = found
                        continue
                    if pool is None:
                        pool = concurrent.futures.ProcessPoolExecutor(max_workers=self.jobs)
                    flying[pool.submit(_call, runs[name])] = (name, fd)
                if flying:
                    done, _ = concurrent.futures.wait(flying, timeout=POLL_S,
                                                      return_when=concurrent.futures.FIRST_COMPLETED)
                    for future in done:
                        name, fd = flying.pop(future)
                        outcome = future.result()
                        self._store(keys[name], outcome)
                        self._unlock(fd)
                        out[name] = outcome
                elif waiting:  # all the rest is being computed elsewhere: wait for the first of it
                    name = waiting[0]
                    fd = self._lock(keys[name], block=True)
                    found = self._load(keys[name])
                    self._unlock(fd)
                    if found is not None:  # else its maker died without a result: claimed next round
                        waiting.remove(name)
                        out[name] = found
                for name in list(waiting):  # what others finished meanwhile
                    found = self._load(keys[name])
                    if found is not None:
                        waiting.remove(name)
                        out[name] = found
        except BaseException:  # a Ctrl-C or an error: no run is left computing in an orphaned process
            if pool is not None:
                for proc in list(getattr(pool, "_processes", {}).values()):
                    proc.terminate()
            raise
        finally:
            for _, fd in flying.values():
                self._unlock(fd)
            if pool is not None:
                pool.shutdown(cancel_futures=True)
        return {name: out[name] for name in runs}
