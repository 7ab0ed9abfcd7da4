"""Running a study's cases on Dask workers (``run_study(..., client=...)``).

The client plans the study and sends each worker chunks of case ids with the study's
spec (its TOML text and settings, so that workers need no study file) and the SHA-256
of its ``study.json``. A worker plans the study again (cached per spec), refuses if its
plan differs (another deasim version, a material file that differs on that machine),
runs the chunk with the GIL released and returns the cases' records as JSON text. The
client journals each chunk as it arrives (with ``out=``: an interrupted run resumes
with ``resume=True``) and assembles the result, which is the local run's to the bit.
"""

from __future__ import annotations

import functools
import math
from typing import Any, Callable, List, Optional

from . import _core


@functools.lru_cache(maxsize=4)
def _planned(spec: str) -> "_core.PlannedStudy":
    return _core.PlannedStudy.from_spec(spec)


def run_chunk(spec: str, sha256: str, ids: List[int], threads: int = 1) -> List[str]:
    """Runs the cases ``ids`` of the study ``spec`` on this worker; their records as
    JSON text. Refuses a study that plans differently here than on the client."""
    planned = _planned(spec)
    if planned.plan_sha256 != sha256:
        raise _core.DeasimError(
            f"this worker plans study '{planned.name}' differently from the client "
            f"(study.json SHA-256 {planned.plan_sha256[:16]} here, {sha256[:16]} there): "
            "install the same deasim on every worker and give them the same material files"
        )
    return planned.run_cases(list(ids), threads)


def _workers(client: Any) -> int:
    try:
        info = client.scheduler_info()
        return max(1, sum(int(w.get("nthreads", 1)) for w in info.get("workers", {}).values()))
    except Exception:  # pragma: no cover - a client without scheduler_info
        return 1


def run_on_client(
    planned: "_core.PlannedStudy",
    client: Any,
    out: Optional[str],
    resume: bool,
    force: bool,
    threads: int,
    chunk_size: Optional[int],
    progress: Optional[Callable[[int, int], Any]],
) -> "_core.StudyResult":
    """Runs ``planned`` on the workers of ``client``; see the module documentation."""
    try:
        from dask.distributed import as_completed
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("run_study(client=...) needs dask.distributed: pip install 'dask[distributed]'") from e
    folder = None if out is None else planned.open_folder(out, resume, force)
    todo = folder.todo() if folder is not None else list(range(len(planned)))
    total = len(planned)
    if chunk_size is None:
        # About four chunks per worker thread, at most 64 cases each: the load
        # balances and an interruption loses little.
        chunk_size = max(1, min(64, math.ceil(len(todo) / (4 * _workers(client)))))
    if chunk_size < 1:
        raise _core.DeasimError(f"chunk_size = {chunk_size}: expected a whole number >= 1")
    chunks = [todo[i : i + chunk_size] for i in range(0, len(todo), chunk_size)]
    spec, sha = planned.spec, planned.plan_sha256
    futures = [
        client.submit(run_chunk, spec, sha, chunk, threads, pure=False)
        for chunk in chunks
    ]
    records: List[str] = []
    done = total - len(todo)
    try:
        for future in as_completed(futures):  # type: ignore[no-untyped-call]
            lines = future.result()
            if folder is not None:
                folder.append(lines)
            else:
                records.extend(lines)
            done += len(lines)
            if progress is not None:
                progress(done, total)
    except KeyboardInterrupt:
        client.cancel(futures)
        if folder is not None:
            raise KeyboardInterrupt(
                f"interrupted: {done} of {total} cases saved in {out}; "
                f"run_study(..., out={out!r}, resume=True) continues"
            ) from None
        raise KeyboardInterrupt(
            f"interrupted after {done} of {total} cases; nothing is kept without out=: "
            "give out= to keep finished cases and resume"
        ) from None
    except BaseException:
        client.cancel(futures)
        raise
    if folder is not None:
        # Every case is journaled: this writes cases.csv and the manifest.
        return folder.run(1, False, None)
    return planned.result(records)
