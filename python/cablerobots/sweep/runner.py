"""A whole sweep: spec → runs → builds → runs executed → table, figures, summary.json."""

from __future__ import annotations

import difflib
import re
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..errors import InputError, StudyInterrupted
from .adapters import StudyAdapter, make_adapter
from .analysis import metric_statistics, plot_metric, plot_sensitivity, sensitivity
from .sampling import RUN, plain, sample_runs
from .spec import SweepSpec, load_spec
from .table import CSV, PARQUET, STATUS, TIME, RunTable
from .workers import Executor, ShippedBuild, Task, make_executor

SETTABLE_VARIABILITIES = ("fixed", "tunable")


@dataclass
class SweepResult:
    table: pd.DataFrame
    summary: dict


def checked_metrics(spec: SweepSpec, adapter: StudyAdapter) -> tuple[str, ...]:
    """The metrics to keep: the spec's, each one the study gives; by default all of them."""
    for metric in spec.metrics:
        if metric not in adapter.metric_names:
            raise InputError(f"{spec.path.name}: metric {metric!r} is not one the {spec.study} study gives "
                             f"(it gives: {', '.join(adapter.metric_names)})")
    return spec.metrics or adapter.metric_names


def structures(spec: SweepSpec, adapter: StudyAdapter, plan: pd.DataFrame) -> tuple[list[str], pd.Series]:
    """The structural parameters of the spec and, per run, the index of its build."""
    names = [p.name for p in spec.parameters if p.name in adapter.structure_defaults]
    for name in names:
        if spec.parameter(name).is_range:
            raise InputError(f"{spec.path.name}: parameter {name} is structural (a constant of the FMU: one build "
                             f"per value): give {name} = {{ values = [...] }}, not a range")
        for value in spec.parameter(name).choices:
            adapter.check_structure({name: value}, spec.path.name)
    if not names:
        return names, pd.Series(0, index=plan.index)
    keys = plan[names].apply(tuple, axis=1)
    order = {key: k for k, key in enumerate(dict.fromkeys(keys))}
    return names, keys.map(order)


def check_parameters(spec: SweepSpec, fmu: Path, names: list[str]) -> dict[str, list[str]]:
    """Each swept parameter is one the FMU lets a run set (a fixed or tunable parameter), or an
    array of them (``E`` for ``E[1]`` ... ``E[n]``, every element the run's value). The FMU
    variables each name sets."""
    from ..fmu.description import variables

    found = variables(fmu)
    settable = sorted(n for n, v in found.items()
                      if v.causality == "parameter" and v.variability in SETTABLE_VARIABILITIES)
    sets = {}
    for name in names:
        elements = [n for n in found if re.fullmatch(re.escape(name) + r"\[[0-9,]+\]", n)]
        if name not in found and elements:
            for element in elements:
                if element not in settable:
                    raise InputError(f"{spec.path.name}: parameter {name!r} of {fmu.name}: its element {element} "
                                     "cannot be set per run")
            sets[name] = elements
            continue
        variable = found.get(name)
        if variable is None:
            close = difflib.get_close_matches(name, settable, n=3)
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            raise InputError(f"{spec.path.name}: parameter {name!r}: {fmu.name} has no parameter of that name{hint}")
        if name not in settable:
            raise InputError(f"{spec.path.name}: parameter {name!r} of {fmu.name} cannot be set per run: it is a "
                             f"{variable.causality} {variable.variability} variable (computed from other "
                             "parameters or fixed when the FMU was built)")
        sets[name] = [name]
    return sets


def _say(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def _progress_bar(total: int, done: int, label: str, enabled: bool):
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=done, desc=label, unit="run", file=sys.stderr, dynamic_ncols=True)


def run_sweep(spec_path: Path | str, out: Path | str = "results/sweep", workers: int | None = None,
              dask: str | None = None, fmu_dir: Path | str | None = None, backend: str = "auto",
              progress: bool = True, retry_failed: bool = False, executor: Executor | None = None) -> SweepResult:
    """Run the sweep of ``spec_path`` into ``out`` (resuming the runs an interrupted one finished)."""
    from ..output import prepare_output_dir, study_outputs, write_json

    started = time.perf_counter()
    spec = load_spec(spec_path)
    where = spec.path.name
    adapter = make_adapter(spec.study, spec.options, where, spec.path.resolve().parent)
    metrics = checked_metrics(spec, adapter)
    plan = sample_runs(spec)
    structural, build_of = structures(spec, adapter, plan)
    settable = [p.name for p in spec.parameters if p.name not in structural]
    for name in settable:
        if spec.parameter(name).is_names:
            raise InputError(f"{where}: parameter {name} takes numbers (an FMI start value); a list of names "
                             f"is for the structural {', '.join(adapter.structure_defaults)} only")
    out = prepare_output_dir(out)
    executor = executor or make_executor(workers, dask)  # an unreachable cluster fails here, before any build
    if progress and executor.description["kind"] == "dask":
        count = executor.description["workers"]
        _say(f"sweep: Dask scheduler {executor.description['address']}, {count} worker(s)"
             + ("; the runs wait until workers join it" if count == 0 else ""))
    try:
        builds, shipped, sets = [], [], []
        for index, key_run in enumerate(plan.groupby(build_of, sort=True)[RUN].first()):
            structure = adapter.check_structure({n: plain(plan.loc[key_run, n]) for n in structural}, where)
            if progress:
                _say(f"sweep: FMU of {adapter.model}" + (f" ({', '.join(f'{k} = {v}' for k, v in structure.items())})"
                                                         if structural else ""))
            fmu = adapter.build(structure, fmu_dir, backend)
            sets.append(check_parameters(spec, fmu, settable))
            shipped.append(ShippedBuild.of(index, structure, fmu, adapter.prepare(fmu, structure)))
            builds.append({"structure": structure, "fmu": fmu.name, "sha256": shipped[-1].digest})
        identity = {"fingerprint": spec.fingerprint(), "spec": spec.canonical(),
                    "fmus": {str(b["structure"]): b["sha256"] for b in builds}, "inputs": adapter.inputs}
        table = RunTable(out, plan, [p.name for p in spec.parameters], metrics, identity)
        resumed = table.load()
        skip = table.finished(retry_failed)
        tasks = [Task(int(run), int(build_of.loc[run]),
                      {variable: plain(plan.loc[run, n]) for n in settable for variable in sets[build_of.loc[run]][n]})
                 for run in plan[RUN] if int(run) not in skip]
        if progress and resumed:
            _say(f"sweep: {resumed} of {len(plan)} runs already done: {len(tasks)} to go")
        bar = _progress_bar(len(plan), len(plan) - len(tasks), f"sweep {spec.study}", progress)
        failed = 0
        try:
            if tasks:
                executor.start(adapter, shipped)
                for outcome in executor.run(tasks):
                    table.record(outcome)
                    failed += outcome.status != "ok"
                    if bar is not None:
                        bar.update(1)
                        bar.set_postfix(failed=failed, refresh=False)
        except KeyboardInterrupt:
            done = len(table.rows)
            raise StudyInterrupted(f"{done} of {len(plan)} runs are in {table.progress / PARQUET} ({CSV}); "
                                   "run the same command again to resume") from None
        finally:
            if bar is not None:
                bar.close()
        executor_description = dict(executor.description)
    finally:
        executor.close()
    frame = table.frame()
    summary = summarize(spec, frame, metrics, builds, executor_description, resumed,
                        len(tasks), time.perf_counter() - started)
    with study_outputs(out) as stage:  # the table, summary and figures reach out together
        table.publish(stage)
        summary["figures"] = write_figures(spec, frame, metrics, summary["sensitivity"], stage)
        write_json(summary, stage / "summary.json")
    table.discard_progress()
    return SweepResult(frame, summary)


def summarize(spec: SweepSpec, frame: pd.DataFrame, metrics, builds, executor: dict, resumed: int,
              ran: int, wall_time_s: float) -> dict:
    ok = frame[frame[STATUS] == "ok"]
    failed = frame[frame[STATUS] != "ok"]
    return {
        "study": spec.study,
        "spec": str(spec.path),
        "method": spec.method,
        "samples": spec.samples,
        "seed": spec.seed,
        "options": spec.options,
        "parameters": {p.name: p.describe() for p in spec.parameters},
        "runs": int(len(frame)),
        "ok": int(len(ok)),
        "failed": int(len(failed)),
        "resumed_runs": resumed,
        "ran_now": ran,
        "executor": executor,
        "wall_time_s": wall_time_s,
        "run_time_s": float(frame[TIME].sum()),
        "builds": builds,
        "metrics": {m: metric_statistics(ok, m) for m in metrics},
        "sensitivity": {m: sensitivity(ok, spec.parameters, m) for m in metrics},
        "failed_runs": [{"run": int(r[RUN]), "error": r["error"]} for _, r in failed.head(20).iterrows()],
    }


def write_figures(spec: SweepSpec, frame: pd.DataFrame, metrics, found: dict, out: Path) -> list[str]:
    """sensitivity.png (every metric) and metric_<name>.png (each against each parameter)."""
    ok = frame[frame[STATUS] == "ok"]
    if ok.empty:
        return []
    label = f"{spec.study} sweep, {spec.method}, {len(ok)} runs"
    written = []
    ranked = {m: found[m] for m in metrics if found[m]["parameters"]}
    if ranked:
        written.append(plot_sensitivity(ranked, out / "sensitivity.png", label).name)
    for metric in metrics:
        if np.isfinite(ok[metric].to_numpy(dtype=float)).any():
            written.append(plot_metric(ok, spec.parameters, metric, found[metric],
                                       out / f"metric_{metric}.png", f"{metric} ({label})").name)
    return written


def format_summary(summary: dict) -> str:
    lines = [f"{summary['study']} sweep: {summary['runs']} runs ({summary['ok']} ok, {summary['failed']} failed"
             + (f", {summary['resumed_runs']} from before" if summary["resumed_runs"] else "")
             + f") in {summary['wall_time_s']:.1f} s on {summary['executor']['kind']}"]
    for metric, found in summary["sensitivity"].items():
        stats = summary["metrics"][metric]
        if not stats.get("runs"):
            continue
        ranked = [f"{n} {found['parameters'][n]['effect']:+.3g}" for n in found["ranking"]
                  if found["parameters"][n]["effect"] is not None]
        lines.append(f"  {metric}: {stats['min']:.4g} .. {stats['max']:.4g}"
                     + (f"; across each range: {', '.join(ranked)}" if ranked else ""))
    for failure in summary["failed_runs"][:3]:
        lines.append(f"  run {failure['run']} failed: {failure['error']}")
    return "\n".join(lines)
