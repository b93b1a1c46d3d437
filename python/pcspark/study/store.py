"""The study store: many independent cases run on this machine or on a Dask cluster, resumably.

A study is a list of cases (JSON-serialisable dicts of parameters) and a function that turns one
case into a flat dict of results. Every finished case is appended at once to a JSON Lines store
(one line per case, flushed and fsynced), so a study that is interrupted — Ctrl-C, a crash, a
killed job — loses nothing it finished: run it again and only the missing cases are computed.
A case is identified by the SHA-256 of its canonical JSON, so reordering or extending the case
list is safe.

Parallelism: on one machine the cases run one after the other and each case uses the rayon
threads of the core (the embedded default). Beyond one machine pass a ``dask.distributed.Client``:
cases are mapped onto its workers and results written as they complete.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Iterable

import polars as pl

from ..errors import ConfigError


def case_key(case: dict) -> str:
    """Stable identifier of a case: SHA-256 of its canonical JSON (sorted keys)."""
    try:
        text = json.dumps(case, sort_keys=True, separators=(",", ":"))
    except TypeError as exc:
        raise ConfigError(f"case {case!r} is not JSON-serialisable: {exc}") from None
    return hashlib.sha256(text.encode()).hexdigest()[:16]


@dataclass
class Study:
    """A resumable set of cases.

    Parameters
    ----------
    cases : iterable of dict
        The parameters of each case.
    run_case : callable
        ``run_case(case) -> dict`` of results (numbers or strings). Must be a module-level
        function when a Dask client is used (it is pickled to the workers).
    store : path
        JSON Lines file where finished cases are appended.
    """

    cases: list[dict]
    run_case: Callable[[dict], dict]
    store: Path

    def __init__(self, cases: Iterable[dict], run_case: Callable[[dict], dict], store: str | Path):
        self.cases = list(cases)
        self.run_case = run_case
        self.store = Path(store)
        keys = [case_key(c) for c in self.cases]
        if len(set(keys)) != len(keys):
            raise ConfigError("the study lists the same case twice")

    def finished(self) -> dict[str, dict]:
        """Finished records by case key (a torn last line from an interruption is ignored)."""
        done: dict[str, dict] = {}
        if not self.store.exists():
            return done
        for line in self.store.read_text().splitlines():
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                continue
            done[record["key"]] = record
        return done

    def pending(self) -> list[dict]:
        """Cases not yet in the store."""
        done = self.finished()
        return [c for c in self.cases if case_key(c) not in done]

    def _append(self, case: dict, result: dict) -> None:
        record = {"key": case_key(case), "case": case, "result": result}
        self.store.parent.mkdir(parents=True, exist_ok=True)
        with self.store.open("a+b") as fh:
            # After an interruption in the middle of a write the file may end in a torn line:
            # start on a fresh line so that the torn one stays the only casualty.
            torn = False
            if fh.seek(0, os.SEEK_END) > 0:
                fh.seek(-1, os.SEEK_END)
                torn = fh.read(1) != b"\n"
            fh.write((("\n" if torn else "") + json.dumps(record, sort_keys=True) + "\n").encode())
            fh.flush()
            os.fsync(fh.fileno())

    def run(self, *, client=None, progress: Callable[[int, int], None] | None = None) -> pl.DataFrame:
        """Run every pending case and return :meth:`table`. ``client`` is an optional
        ``dask.distributed.Client``; ``progress(done, total)`` is called after each case."""
        todo = self.pending()
        total, done = len(self.cases), len(self.cases) - len(todo)
        if progress is not None:
            progress(done, total)
        if client is None:
            for case in todo:
                self._append(case, self.run_case(case))
                done += 1
                if progress is not None:
                    progress(done, total)
        else:
            from dask.distributed import as_completed

            futures = {client.submit(self.run_case, c, pure=False): c for c in todo}
            for future in as_completed(futures):
                self._append(futures[future], future.result())
                done += 1
                if progress is not None:
                    progress(done, total)
        return self.table()

    def table(self) -> pl.DataFrame:
        """Finished cases in the order of the case list: case parameters then results."""
        done = self.finished()
        rows = [
            {**done[k]["case"], **done[k]["result"]}
            for k in (case_key(c) for c in self.cases)
            if k in done
        ]
        return pl.DataFrame(rows)


__all__ = ["Study", "case_key"]
