"""A plan of independent tasks, run in-process or as Ray tasks on a cluster (docs/cluster.md).

    from soccer_env.plan import run_plan
    results = run_plan(specs, fn)                       # a plain loop, in this process
    results = run_plan(specs, fn, ray="local")          # Ray on this machine (start or join)
    results = run_plan(specs, fn, ray="HOST:6379", store="out/store", progress=print)

A **plan** is a list of task specs; each spec is picklable and carries everything its task
needs, its seeds included, so a task's result depends on the spec alone: never on which
worker runs it, in which order, or how often. ``fn(spec)`` returns a picklable result;
`run_plan` returns the results in plan order, the same list whichever way it ran.

**Ray** (``ray`` not None; the ``cluster`` extra, imported only then): ``"local"`` starts
a private Ray instance with all cores of this machine (stopped at the end), or joins the
cluster of the environment variable ``RAY_ADDRESS`` when it is set; any other string is an
address to join (``"auto"``: the cluster ``ray start --head`` runs on this machine,
``"HOST:PORT"``, ``"ray://HOST:PORT"``). When Ray is already initialised in this process (a test, a notebook) that
session is used as it is. Every task is a Ray task of one CPU, retried up to ``retries``
times when its worker process dies (a crash, a killed process, a lost node); an exception
raised by ``fn`` itself is not retried and is raised here. Results are collected as they
finish (``ray.wait``).

**Store** (``store``, a directory): every finished task's result is written there as it
arrives (atomically: a temporary file renamed), named by the task's place in the plan and a
hash of its spec (``task-00042-<hash>.pkl``). A rerun with the same store loads the finished
tasks and runs only the others (resume after an interrupted run); a spec that changed has
another hash, so a stale result is never used.

**Progress**: ``progress(done, total)`` after every finished task (loaded ones first, in
one call).
"""

from __future__ import annotations

import hashlib
import os
import pathlib
import pickle
import tempfile
from typing import Any, Callable, Sequence

__all__ = ["run_plan", "task_key", "connect", "atomic_write", "RAY_HELP"]

RAY_HELP = ("run the tasks on Ray: without ADDRESS on a private Ray of this machine's cores (or the "
            "cluster of $RAY_ADDRESS), with ADDRESS join that cluster (auto: the one `ray start --head` runs here; "
            "HOST:PORT; ray://HOST:PORT); "
            "needs the `cluster` extra (pip install 'soccer_env[cluster]'), see docs/cluster.md")
"""Help text of the ``--ray [ADDRESS]`` flag of the command lines."""


def task_key(index: int, spec: Any) -> str:
    """The store file name of task ``index`` with ``spec``: its place and a hash of the spec."""
    digest = hashlib.sha256(pickle.dumps(spec, protocol=4)).hexdigest()[:16]
    return f"task-{index:05d}-{digest}.pkl"


def _load(path: pathlib.Path) -> tuple[bool, Any]:
    try:
        with path.open("rb") as fh:
            return True, pickle.load(fh)
    except (OSError, EOFError, pickle.UnpicklingError):
        return False, None


def atomic_write(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to a temporary file beside ``path``, then `os.replace` it onto
    ``path``: readers see the old file or the whole new one, never a partial one (task
    results here, checkpoints in `agents.learned` and `training.train`)."""
    path = pathlib.Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp's 0600 -> what open() would have given
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def connect(address: str | None = "local") -> bool:
    """Initialise Ray for ``address`` (see the module doc) unless it already is; returns
    whether this call initialised it (the caller then shuts it down)."""
    try:
        import ray
    except ImportError as err:
        raise ImportError("--ray needs Ray: pip install 'soccer_env[cluster]' (or 'ray>=2.9')") from err
    if ray.is_initialized():
        return False
    if address in (None, "", "local"):
        if os.environ.get("RAY_ADDRESS"):  # the cluster this shell points at
            ray.init(log_to_driver=False)
        else:  # a private one; not address="auto", which may join another driver's instance as it shuts down
            ray.init(address="local", num_cpus=os.cpu_count(), include_dashboard=False, log_to_driver=False)
    else:
        ray.init(address=address, log_to_driver=False)
    return True


def run_plan(tasks: Sequence[Any], fn: Callable[[Any], Any], ray: str | None = None,
             store: str | os.PathLike | None = None, progress: Callable[[int, int], None] | None = None,
             retries: int = 3) -> list[Any]:
    """The results of ``fn(spec)`` for every spec of ``tasks``, in plan order.

    Args:
        tasks: picklable task specs, each carrying its own seeds.
        fn: the task function (module level, or picklable by cloudpickle for Ray).
        ray: None runs a plain loop in this process; ``"local"`` or an address runs Ray tasks.
        store: a directory for finished results (written as they arrive; loaded on a rerun).
        progress: called with (tasks done, total) as tasks finish.
        retries: Ray retries of a task whose worker died.
    """
    tasks = list(tasks)
    total = len(tasks)
    results: list[Any] = [None] * total
    todo = list(range(total))
    paths: list[pathlib.Path | None] = [None] * total
    if store is not None:
        root = pathlib.Path(store)
        root.mkdir(parents=True, exist_ok=True)
        todo = []
        for i, spec in enumerate(tasks):
            paths[i] = root / task_key(i, spec)
            ok, value = _load(paths[i]) if paths[i].is_file() else (False, None)
            if ok:
                results[i] = value
            else:
                todo.append(i)
    done = total - len(todo)
    if progress is not None and done:
        progress(done, total)

    def finish(i: int, value: Any) -> None:
        nonlocal done
        results[i] = value
        if paths[i] is not None:
            atomic_write(paths[i], pickle.dumps(value, protocol=4))
        done += 1
        if progress is not None:
            progress(done, total)

    if not todo:
        return results
    if ray is None:
        for i in todo:
            finish(i, fn(tasks[i]))
        return results
    started = connect(ray)
    import ray as ray_

    try:
        remote = ray_.remote(num_cpus=1, max_retries=retries, retry_exceptions=False)(fn)
        pending = {remote.remote(tasks[i]): i for i in todo}
        try:
            while pending:
                ready, _ = ray_.wait(list(pending), num_returns=1)
                for ref in ready:
                    finish(pending.pop(ref), ray_.get(ref))
        except BaseException:
            for ref in pending:
                ray_.cancel(ref, force=True)
            raise
    finally:
        if started:
            ray_.shutdown()
    return results
