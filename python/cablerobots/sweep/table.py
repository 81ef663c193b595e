"""The runs table of a sweep, ``runs.parquet`` and ``runs.csv``: one row per finished run, a
column per parameter and per metric under their own names, then ``status``, ``error`` and
``time_s``.

While a sweep runs, its rows go to its progress folder, ``--out/.sweep-progress/``: both files
rewritten atomically after every run, with ``sweep.json`` (what the runs were made from: the
spec's fingerprint and the FMUs' digests). That folder is what an interrupted sweep keeps and
the next invocation resumes from; it is not yet an output. When the sweep ends, the table joins
the summary and figures in the study's staging folder and they all reach ``--out`` together
(:func:`cablerobots.output.study_outputs`), after which the progress folder is removed. A sweep
resumes only from its own runs: those of its progress folder, else those of a finished sweep in
``--out``.
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError
from ..output import atomic_path, write_csv, write_json
from .sampling import RUN
from .workers import Outcome

STATUS, ERROR, TIME = "status", "error", "time_s"
PARQUET, CSV, STATE = "runs.parquet", "runs.csv", "sweep.json"
PROGRESS = ".sweep-progress"  # in --out: the rows of an unfinished sweep


class RunTable:
    """The finished runs of one sweep in ``out``; :meth:`record` adds one and writes both files
    into the progress folder, :meth:`publish` writes them for the study's outputs."""

    def __init__(self, out: Path, plan: pd.DataFrame, parameters: Sequence[str], metrics: Sequence[str],
                 identity: dict) -> None:
        self.out, self.plan = Path(out), plan.set_index(RUN, drop=False)
        self.progress = self.out / PROGRESS
        self.parameters, self.metrics, self.identity = list(parameters), list(metrics), identity
        self.columns = [RUN, *self.parameters, *self.metrics, STATUS, ERROR, TIME]
        self.rows: dict[int, dict] = {}
        self._identity_written = False

    def load(self) -> int:
        """The runs an earlier invocation finished: an interrupted one's (in the progress folder)
        or a finished one's (in ``out``); refused when they were made from another spec or other
        FMUs. How many."""
        folder = self.progress if (self.progress / PARQUET).is_file() else self.out
        parquet, state = folder / PARQUET, folder / STATE
        if not parquet.is_file():
            return 0
        if not state.is_file():
            raise InputError(f"{folder} has a {PARQUET} but no {STATE}: not a sweep's folder; "
                             "choose another --out")
        try:
            earlier = json.loads(state.read_text())
            frame = pd.read_parquet(parquet)
        except (OSError, ValueError) as err:
            raise InputError(f"{folder}: the runs of an earlier sweep cannot be read ({err}); "
                             f"remove {PARQUET} there to start over") from None
        if earlier.get("fingerprint") != self.identity["fingerprint"]:
            raise InputError(f"{folder} holds the runs of another spec: choose another --out, "
                             f"or remove {PARQUET} and {CSV} there to start over")
        if earlier.get("fmus") != self.identity["fmus"]:
            raise InputError(f"{folder} holds runs made with other FMUs (the library or the exporter changed "
                             f"since): choose another --out, or remove {PARQUET} and {CSV} there to start over")
        if earlier.get("inputs", {}) != self.identity.get("inputs", {}):
            raise InputError(f"{folder} holds runs made from other input files (the robot file or the trajectory "
                             f"changed since): choose another --out, or remove {PARQUET} and {CSV} there to start over")
        if list(frame.columns) != self.columns:
            raise InputError(f"{parquet} does not have the columns of this sweep; "
                             f"remove it and {CSV} to start over")
        for record in frame.to_dict("records"):
            run = int(record[RUN])
            planned = self.plan.loc[run, self.parameters].tolist() if run in self.plan.index else None
            if planned is None or planned != [record[p] for p in self.parameters]:
                raise InputError(f"{parquet}: run {run} has other parameter values than this spec "
                                 f"gives; remove it and {CSV} to start over")
            self.rows[run] = record
        return len(self.rows)

    def finished(self, retry_failed: bool = False) -> set[int]:
        """The runs not to run again: all recorded ones, or only the successful ones."""
        return {run for run, row in self.rows.items() if not retry_failed or row[STATUS] == "ok"}

    def record(self, outcome: Outcome) -> None:
        planned = self.plan.loc[outcome.run]
        row: dict[str, Any] = {RUN: int(outcome.run)}
        row.update({p: planned[p] for p in self.parameters})
        row.update({m: float(outcome.metrics.get(m, np.nan)) for m in self.metrics})
        row.update({STATUS: outcome.status, ERROR: outcome.error, TIME: float(outcome.time_s)})
        self.rows[outcome.run] = row
        self.write()

    def frame(self) -> pd.DataFrame:
        frame = pd.DataFrame([self.rows[run] for run in sorted(self.rows)], columns=self.columns)
        for p in self.parameters:  # the plan's types (integers stay integers)
            frame[p] = frame[p].astype(self.plan[p].dtype)
        frame[RUN] = frame[RUN].astype(np.int64)
        frame[[*self.metrics, TIME]] = frame[[*self.metrics, TIME]].astype(float)
        frame[[STATUS, ERROR]] = frame[[STATUS, ERROR]].astype(str)
        return frame

    def write(self) -> None:
        """The progress folder's runs.parquet (what a resume reads), then runs.csv, each renamed
        into place whole; sweep.json before the first row, so the rows are never without it."""
        if not self._identity_written:
            write_json(self.identity, self.progress / STATE)
            self._identity_written = True
        self._write_tables(self.progress)

    def publish(self, folder: Path) -> None:
        """The table and sweep.json as outputs, into the study's staging ``folder``."""
        write_json(self.identity, folder / STATE)
        self._write_tables(folder)

    def discard_progress(self) -> None:
        """Once the outputs are in ``out``: the progress folder holds nothing they do not."""
        shutil.rmtree(self.progress, ignore_errors=True)

    def _write_tables(self, folder: Path) -> None:
        frame = self.frame()
        with atomic_path(folder / PARQUET) as tmp:
            frame.to_parquet(tmp, index=False)
        write_csv(frame, folder / CSV, float_format="%.12g")
