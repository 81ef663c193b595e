"""Benchmarks (``cablerobots bench``): speed and memory, side by side in one run.

Every case runs in a fresh Python process (so its peak resident memory is its own) and is
repeated; the table reports the median wall time, the peak RSS and the ratios within each
group. ``bench.json`` also carries the headline numbers at its top level (real-time factors of
CABLAR in CS, ME and the 1 kHz closed loop, the build time by stage, the speed-up over the
numpy/scipy model of :mod:`cablerobots.robot.reference_model`, the cost against nElm, the
model's floating-point work and the CS solver's counters). ``--quick`` shortens the horizons
and the nElm sweep so that the whole run stays under two minutes once the FMUs exist.

bench.csv and bench.json are rewritten after every finished case (``"complete": false``, with
the cases still pending and any that failed, until the last case is in) and bench.png is drawn
at the end, all in the run's staging folder: the run's files reach ``--out`` together when it
ends (:func:`cablerobots.output.study_outputs`), and a run stopped with Ctrl-C leaves none of
them (an earlier run's files stay as they were). A failed case does not stop the others; the
run then ends with an error naming it, the files of the cases done written.
"""

from __future__ import annotations

import argparse
import ctypes
import json
import os
import platform
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import TypedDict

import numpy as np
import pandas as pd

from ..library import FMUS_HELP, resolve_fmu_dir
from ..stiffness import StiffnessRule
from . import build_bench

# name -> (group, description); sag_nelm_<n> cases are made by _sweep
CASES = {
    "export_sag": ("export", "export SagTest (builtin backend, forced rebuild, cold object cache)"),
    "export_cablar": ("export", "export Robots.CABLAR, 253 states (forced rebuild, cold object cache)"),
    "sag_me": ("sag test, 10 s", "SagTest, Model Exchange (fmpy CVode)"),
    "sag_cs": ("sag test, 10 s", "SagTest, Co-Simulation (FMU Rosenbrock)"),
    "hold_me": ("CABLAR hold, 2 s", "CABLARHold, Model Exchange (fmpy CVode)"),
    "hold_cs": ("CABLAR hold, 2 s", "CABLARHold, Co-Simulation (FMU Rosenbrock)"),
    "cablar_cs": ("CABLAR Table 4", "CABLAR Table 4, CS, paper stiffness rule"),
    "cablar_cs_series": ("CABLAR Table 4", "CABLAR Table 4, CS, series stiffness rule"),
    "cablar_me": ("CABLAR Table 4", "CABLAR Table 4, ME through fmpy's CVode"),
    "cosim_1khz": ("CABLAR closed loop", "CABLAR 1 kHz closed loop through FMU2Slave"),
    "scipy_reference": ("CABLAR Table 4", "numpy CABLAR model, scipy BDF (sparse), against the FMU in CS"),
    **build_bench.CASES,  # build_<nCables>x<nElm>: cold builds against robot size
}


class BenchSettings(TypedDict):
    """The options of a full or quick benchmark (SETTINGS)."""

    cs_horizon_s: float
    me_horizon_s: float
    scipy_horizon_s: float
    nelm: list[int]
    sag_accuracy: bool


# scipy_horizon_s: with its structural sparsity pattern the numpy/scipy model does the first 10 s
# of Table 4 in a few CPU minutes (BDF, ~31 000 steps of ~0.3 ms on the stiff cable modes;
# 0.5 s: 16 s, 2 s: 45-70 s), the FMU over the same 10 s in a few seconds.
SETTINGS: dict[str, BenchSettings] = {
    "full": {"cs_horizon_s": 70.0, "me_horizon_s": 10.0, "scipy_horizon_s": 10.0,
             "nelm": [1, 2, 5, 10, 20, 50], "sag_accuracy": True},
    "quick": {"cs_horizon_s": 5.0, "me_horizon_s": 0.5, "scipy_horizon_s": 0.5,
              "nelm": [2, 5, 10], "sag_accuracy": False},
}
QUICK_CASES = ["export_sag", "cablar_cs", "cablar_me", "cosim_1khz", "scipy_reference"]
SAG_LENGTH_M = 5.0  # the SagTest cable of the nElm sweep
SAG_HORIZON_S = 10.0  # the timed run of the nElm sweep (the settled sag is found separately)


def _cablar_inputs(rule: StiffnessRule | str):
    from .cablar import FEEDFORWARD_RATE_HZ, feedforward, load_trajectory

    trajectory = load_trajectory(None)
    t = np.linspace(0.0, trajectory.total_duration_s,
                    int(round(trajectory.total_duration_s * FEEDFORWARD_RATE_HZ)) + 1)
    return trajectory, feedforward(trajectory, t, 5, rule)


def _solver_counters(path: Path) -> dict:
    lines = path.read_text().strip().splitlines() if path.is_file() else []
    return json.loads(lines[-1]) if lines else {}


def _model_info(fmu: Path) -> dict:
    """cablerobots_model_info of the FMU's binary (sizes and flops)."""
    from ..fmu.description import read_description  # fmpy is heavy (~0.4 s) and the CLI imports every study
    from ..fmu.instance import binary

    values = (ctypes.c_long * 5)()
    with binary(fmu, read_description(fmu)) as library:
        written = library.cablerobots_model_info(values)
    if written != 5:
        return {}
    return dict(zip(("states", "flops_per_rhs", "flops_per_jacobian", "jacobian_nonzeros", "lu_nonzeros"),
                    (int(v) for v in values)))


def _case(name: str, fmu_dir: Path, work: Path, options: BenchSettings | None = None) -> dict:
    """Runs one case in this process; returns its measurements."""
    from ..export import ensure_fmu, export_fmu_report
    from ..fmu.simulation import simulate  # fmpy is heavy (~0.4 s) and the CLI imports every study
    from ..library import default_library
    from .cablar import cablar_fmu

    options = options or SETTINGS["full"]
    if name in build_bench.CASES:
        return build_bench.measure(name, work)
    library = default_library()
    stats = Path(tempfile.mkdtemp(prefix="cablerobots-bench-")) / "solver.jsonl"
    os.environ["CABLEROBOTS_SOLVER_STATS"] = str(stats)
    extra: dict = {}
    started, cpu = time.perf_counter(), _cpu_s()
    if name.startswith("export_"):
        model = "CableRobots.Examples.SagTest" if name == "export_sag" else "CableRobots.Robots.CABLAR"
        os.environ["CABLEROBOTS_OBJECT_CACHE"] = str(stats.parent / "objects")  # cold: every object compiled
        started, cpu = time.perf_counter(), _cpu_s()
        report = export_fmu_report(library, model, work, backend="builtin")
        extra = {f"stage_{k.split(' ')[0]}_s": v for k, v in report.timings.items()}
        extra.update(c_bytes=report.c_bytes, model=model)
    elif name.startswith(("sag_", "hold_")) and not name.startswith("sag_nelm_"):
        model = "CableRobots.Examples.SagTest" if name.startswith("sag") else "CableRobots.Examples.CABLARHold"
        fmu = ensure_fmu(library, model, fmu_dir)
        started, cpu = time.perf_counter(), _cpu_s()
        simulate(fmu, name.split("_")[1], relative_tolerance=1e-6)
    elif name.startswith("sag_nelm_"):
        from .sag import default_parameters, sag_curve, sag_fmu, sag_start_values, settle_sag

        nelm = int(name.rsplit("_", 1)[1])
        fmu = sag_fmu(nelm, fmu_dir)
        parameters = default_parameters(fmu)
        start = sag_start_values(SAG_LENGTH_M, parameters)
        # timed: a fixed horizon (the cost per simulated second against nElm), as simulate_sag runs it
        started, cpu = time.perf_counter(), _cpu_s()
        simulate(fmu, "cs", stop_time=SAG_HORIZON_S, start_values=start, outputs=["sag"],
                 output_interval=0.05, relative_tolerance=1e-8)
        wall, cpu = time.perf_counter() - started, _cpu_s() - cpu
        # not timed with it: the settled sag (the horizon doubles until the sag is at rest)
        t0 = time.perf_counter()
        settled = settle_sag(fmu, SAG_LENGTH_M, parameters)
        extra.update(nelm=nelm, simulated_s=SAG_HORIZON_S, sag_mm=settled.sag_m * 1e3,
                     settle_stop_time_s=settled.stop_time_s, settle_simulated_s=settled.simulated_s,
                     settle_wall_s=time.perf_counter() - t0, **_model_info(fmu))
        if options.get("sag_accuracy"):
            from ..tables import sag_table

            table = sag_table()
            t0 = time.perf_counter()
            curve = sag_curve(fmu, table["length_m"].to_numpy(), parameters)
            error = curve - table["experiment_mm"].to_numpy()
            extra.update(sag_table6_rms_error_mm=float(np.sqrt(np.mean(error ** 2))),
                         sag_table6_wall_s=time.perf_counter() - t0)
        return {"wall_s": wall, "cpu_s": cpu, "peak_rss_mb": _rss_mb(), **extra}
    elif name in ("cablar_cs", "cablar_cs_series", "cablar_me"):
        from .cablar import run_open_loop, study_tolerance

        rule = StiffnessRule.series if name.endswith("series") else StiffnessRule.paper
        mode = "me" if name == "cablar_me" else "cs"
        horizon = options["me_horizon_s"] if mode == "me" else options["cs_horizon_s"]
        fmu = cablar_fmu(rule=rule, fmu_dir=fmu_dir)
        trajectory, commands = _cablar_inputs(rule)
        rtol = study_tolerance(mode, rule)  # the study's own: the loosest meeting the accuracy
        started, cpu = time.perf_counter(), _cpu_s()
        run_open_loop(fmu, trajectory, commands, mode, progress=False, stop_time=horizon, relative_tolerance=rtol)
        extra.update(simulated_s=horizon, relative_tolerance=rtol, **_solver_counters(stats))
        if name == "cablar_cs":
            extra.update(_model_info(fmu))
    elif name == "cosim_1khz":
        from ..robot.trajectory import Trajectory, Waypoint
        from .cablar import feedforward, run_cosim

        fmu = cablar_fmu(fmu_dir=fmu_dir)
        trajectory = Trajectory([Waypoint((0.4, -2.5, 1.36)), Waypoint((0.4, -2.45, 1.38), duration_s=0.5)],
                                dwell_s=0.25)
        t = np.linspace(0, trajectory.total_duration_s, 101)
        commands = feedforward(trajectory, t, 5, "paper")
        started, cpu = time.perf_counter(), _cpu_s()
        run_cosim(fmu, trajectory, commands, progress=False)
        extra["simulated_s"] = trajectory.total_duration_s
    elif name == "scipy_reference":
        extra = _scipy_reference(cablar_fmu(fmu_dir=fmu_dir), options["scipy_horizon_s"])
        return {"wall_s": extra.pop("scipy_wall_s"), "cpu_s": extra.pop("scipy_cpu_s"), "peak_rss_mb": _rss_mb(),
                **extra}
    else:
        raise ValueError(name)
    wall, cpu = time.perf_counter() - started, _cpu_s() - cpu
    return {"wall_s": wall, "cpu_s": cpu, "peak_rss_mb": _rss_mb(), **extra}


def _cpu_s() -> float:
    """CPU time of this process and its finished children (the compiler of an export), s."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


# the cross-check of the scipy model against the FMU: platform position (mm), orientation (deg),
# tensions (N), largest differences over the horizon
SCIPY_AGREEMENT = {"position_mm": 0.01, "orientation_deg": 0.001, "tension_n": 0.01}


def _cablar_reference_model(trajectory, commands):
    """The numpy/scipy model of CABLAR started where the FMU starts, driven by ``commands``
    (winch lengths, piecewise linear, their rates by finite differences)."""
    from ..robot import reference_model as ref
    from ..robot.robot_file import cablar
    from .cablar import _start_values

    start = _start_values(trajectory)
    rates = np.gradient(commands.commanded_lengths_m, commands.time_s, axis=0)
    return ref.ReferenceModel(
        cablar(), rB_0=np.array([start[f"rB_0[{i}]"] for i in (1, 2, 3)]),
        rpy_0_deg=np.array([start[f"rpy_0[{i}]"] for i in (1, 2, 3)]),
        inputs=ref.piecewise_linear_inputs(commands.time_s, commands.commanded_lengths_m, rates))


def _scipy_reference(fmu: Path, horizon: float) -> dict:
    """The numpy/scipy CABLAR model and the FMU (CS) over the same horizon, same tolerance."""
    from ..robot import reference_model as ref
    from .cablar import run_open_loop

    trajectory, commands = _cablar_inputs("paper")
    t0, c0 = time.perf_counter(), _cpu_s()
    # both at rtol 1e-6, as the cross-check was made (the study's CS tolerance is looser)
    result = run_open_loop(fmu, trajectory, commands, "cs", progress=False, stop_time=horizon,
                           relative_tolerance=1e-6)
    fmu_wall, fmu_cpu = time.perf_counter() - t0, _cpu_s() - c0
    model = _cablar_reference_model(trajectory, commands)
    t0, c0 = time.perf_counter(), _cpu_s()
    outputs, solution = ref.simulate(model, result["time"].to_numpy(), rtol=1e-6, atol=1e-9)
    scipy_wall, scipy_cpu = time.perf_counter() - t0, _cpu_s() - c0
    deviation = ref.deviation(outputs, result)
    agrees = all(deviation[k] <= v for k, v in SCIPY_AGREEMENT.items())
    return {"scipy_wall_s": scipy_wall, "scipy_cpu_s": scipy_cpu, "fmu_cs_wall_s": fmu_wall,
            "fmu_cs_cpu_s": fmu_cpu, "simulated_s": horizon,
            "scipy_rhs_evaluations": int(solution.nfev), "scipy_jacobians": int(solution.njev),
            "scipy_lu_factorisations": int(solution.nlu), "speedup_vs_scipy": scipy_wall / fmu_wall,
            "speedup_vs_scipy_cpu": scipy_cpu / fmu_cpu if fmu_cpu > 0 else None,
            **{f"deviation_{k}": v for k, v in deviation.items()}, "agrees_with_fmu": agrees}


def _in_subprocess(name: str, fmu_dir: Path, work: Path, options: BenchSettings) -> dict:
    code = ("import json, sys; from pathlib import Path; from cablerobots.studies.bench import _case; "
            f"print(json.dumps(_case({name!r}, Path({str(fmu_dir)!r}), Path({str(work)!r}), "
            f"json.loads({json.dumps(options)!r}))))")
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    if done.returncode != 0:
        lines = [ln for ln in done.stderr.strip().splitlines() if ln.strip()]
        raise CaseFailed(f"benchmark {name} failed: {lines[-1] if lines else 'no output'}")
    # the timed window is the simulation (or export) call; the whole process adds the imports,
    # the FMU's extraction and loading and the feed-forward
    return {**json.loads(done.stdout.strip().splitlines()[-1]), "whole_process_wall_s": time.perf_counter() - started}


class CaseFailed(RuntimeError):
    """A benchmark case's process failed (its last line of stderr is the message)."""


def _describe(name: str) -> tuple[str, str]:
    if name.startswith("sag_nelm_"):
        return "sag test against nElm", f"SagTest, nElm = {name.rsplit('_', 1)[1]}, CS, 10 s at L = {SAG_LENGTH_M} m"
    return CASES[name]


def _scaling_exponent(table: pd.DataFrame, column: str = "median_wall_s") -> float | None:
    """Slope of log(time per simulated second) against log(nElm) over the sag sweep."""
    if "case" not in table or column not in table:
        return None
    rows = table[table["case"].str.startswith("sag_nelm_")]
    if len(rows) < 2 or rows[column].isna().any():
        return None
    return float(np.polyfit(np.log(rows["nelm"].astype(float)),
                            np.log(rows[column] / rows["simulated_s"]), 1)[0])


def _error_at_accuracy(work_precision: dict | None) -> dict | None:
    """The error the CS study tolerance reaches (the RODAS4 point of the work-precision diagram at
    it, paper rule), None without that run. The series rule and the 1 kHz loop have no reference
    run of their own: their errors are not measured (None)."""
    from .cablar import study_tolerance

    if not work_precision:
        return None
    rtol = study_tolerance("cs", StiffnessRule.paper)
    points = [p for p in work_precision.get("points", [])
              if p["solver"] == "cs_rodas4" and abs(p["rtol"] - rtol) < 1e-15]
    if not points:
        return None
    point = points[0]
    return {"cs": {"rtol": rtol, "horizon_s": point["simulated_s"],
                   **{k: point[f"error_{k}"] for k in ("position_mm", "orientation_deg", "tension_n")}},
            "cs_series": None, "cosim_1khz": None, "accuracy_needed": work_precision.get("accuracy_needed")}


def summary(table: pd.DataFrame, quick: bool, work_precision: dict | None = None) -> dict:
    """The top-level keys of bench.json (None where the case was not run); ``work_precision``:
    the section of a ``--work-precision`` run, for the error at the study tolerance."""
    from .cablar import study_tolerance

    by = {row["case"]: row for row in table.to_dict("records")}

    def rtf(case: str, column: str = "median_wall_s") -> float | None:
        row = by.get(case)
        return None if row is None or pd.isna(row.get(column)) else float(row["simulated_s"] / row[column])

    export = by.get("export_cablar") or by.get("export_sag")
    build = None
    if export is not None:
        build = {"model": export["model"], "front_end_s": export["stage_flatten_s"],
                 "code_generation_s": export["stage_translate_s"] + export["stage_generate_s"],
                 "compilation_s": export["stage_compile_s"], "total_s": export["median_wall_s"]}
    cs = by.get("cablar_cs", {})
    scipy_row = by.get("scipy_reference")
    flops = cs.get("flops_per_rhs")
    return {
        "real_time_factor_cs": rtf("cablar_cs"),
        "real_time_factor_cs_series": rtf("cablar_cs_series"),
        "real_time_factor_me": rtf("cablar_me"),
        "real_time_factor_cosim_1khz": rtf("cosim_1khz"),
        # the cases run at the studies' tolerance, the loosest meeting the accuracy a study needs
        # (work_precision.ACCURACY, from the work-precision diagram)
        "study_relative_tolerance": {"cs": study_tolerance("cs", "paper"),
                                     "cs_series": study_tolerance("cs", "series"),
                                     "me": study_tolerance("me", "paper"),
                                     "cosim_1khz": study_tolerance("cosim", "paper")},
        "real_time_factor_cs_at_accuracy": rtf("cablar_cs"),
        # None: the series rule's study tolerance (1e-6) misses the accuracy (0.49 N, cablar.study_tolerance)
        "real_time_factor_cs_series_at_accuracy": None,
        "at_accuracy_note": "cs_series: at its study tolerance 1e-6 the tensions are 0.49 N from an rtol-1e-8 run "
                            "(needed: 0.01 N), see real_time_factor_cs_series; cosim_1khz: its error not measured",
        "error_at_accuracy": _error_at_accuracy(work_precision),
        "real_time_factors_cpu": {case: rtf(case, "median_cpu_s") for case in
                                  ("cablar_cs", "cablar_cs_series", "cablar_me", "cosim_1khz")},
        "whole_process_wall_s": {case: float(row["median_whole_process_wall_s"]) for case, row in by.items()
                                 if not pd.isna(row.get("median_whole_process_wall_s", np.nan))},
        "build_time_s": build,
        **build_bench.summary(by),
        "speedup_vs_scipy": None if scipy_row is None else float(scipy_row["speedup_vs_scipy"]),
        "scipy_cross_check": None if scipy_row is None or "agrees_with_fmu" not in scipy_row else {
            "agrees": bool(scipy_row["agrees_with_fmu"]), "limits": SCIPY_AGREEMENT,
            **{k: scipy_row.get(f"deviation_{k}") for k in SCIPY_AGREEMENT}},
        "scaling_exponent": _scaling_exponent(table),
        "scaling_exponent_cpu": _scaling_exponent(table, "median_cpu_s"),
        "flops_per_rhs": None if flops is None or pd.isna(flops) else int(flops),
        "solver_steps": _int_or_none(cs.get("steps")),
        "jacobians": _int_or_none(cs.get("jacobians")),
        "lu_factorisations": _int_or_none(cs.get("lu_factorisations")),
        "horizons_s": {case: float(by[case]["simulated_s"]) for case in by if "simulated_s" in by[case]
                       and not pd.isna(by[case]["simulated_s"])},
        "quick": quick,
        "machine": {"cpus": os.cpu_count(), "load_average_1min": os.getloadavg()[0],
                    "python": platform.python_version(), "processor": platform.processor() or platform.machine()},
    }


def _int_or_none(value) -> int | None:
    return None if value is None or pd.isna(value) else int(value)


def _table(rows: list[dict]) -> pd.DataFrame:
    """The bench table of the finished cases, with the ratios within each group: of the wall
    time per simulated second where the case simulates (its horizons differ within a group:
    70 s of CS beside 10 s of ME), else of the wall time."""
    table = pd.DataFrame(rows)
    if table.empty:
        return table
    cost = table["median_wall_s"]
    if "simulated_s" in table:
        table["real_time_factor"] = table["simulated_s"] / table["median_wall_s"]
        table["wall_s_per_simulated_s"] = table["median_wall_s"] / table["simulated_s"]
        cost = table["wall_s_per_simulated_s"].fillna(table["median_wall_s"])
        if "median_cpu_s" in table:
            table["real_time_factor_cpu"] = table["simulated_s"] / table["median_cpu_s"]
    table["ratio_to_fastest_in_group"] = cost / cost.groupby(table["group"]).transform("min")
    return table


def _write(out: Path, table: pd.DataFrame, quick: bool, planned: list[str], failed: dict[str, str],
           work_precision: dict | None = None) -> dict:
    """bench.csv and bench.json of the cases finished so far (each written atomically); the
    ``work_precision`` section of an earlier ``--work-precision`` run is kept."""
    from ..output import write_csv, write_json

    done = [] if table.empty else list(table["case"])
    pending = [c for c in planned if c not in done and c not in failed]
    headline = summary(table, quick, work_precision)
    write_csv(table, out / "bench.csv")
    kept = {} if work_precision is None else {"work_precision": work_precision}
    write_json({**headline, "complete": not pending and not failed, "cases_planned": planned,
                "cases_pending": pending, "cases_failed": failed, "cases": table.to_dict("records"), **kept},
               out / "bench.json")
    return headline


def run(out: Path | str = "results/bench", fmu_dir: Path | str | None = None, repeat: int = 3,
        cases: list[str] | None = None, quick: bool = False) -> tuple[pd.DataFrame, dict]:
    """Run the cases one after the other; bench.csv and bench.json are rewritten after each
    (``complete`` false until the last), bench.png at the end, all in a staging folder that is
    moved into ``out`` when the run ends (:func:`..output.study_outputs`: an interrupted run
    leaves nothing). A case that fails is recorded in ``cases_failed`` and the others still
    run; the run then raises SimulationError, its files written."""
    from ..errors import InputError, SimulationError
    from ..output import prepare_output_dir, study_outputs

    if repeat < 1:
        raise InputError(f"--repeat must be at least 1, got {repeat}")
    out, fmu_dir = prepare_output_dir(out), resolve_fmu_dir(fmu_dir)
    options = SETTINGS["quick" if quick else "full"]
    if cases is None:
        names = QUICK_CASES if quick else [c for c in CASES if c not in ("sag_me", "sag_cs", "hold_me", "hold_cs")]
        if not quick:
            names.remove("export_sag")
        cases = names + [f"sag_nelm_{n}" for n in options["nelm"]]
    planned = list(cases)
    earlier = _earlier_work_precision(out)
    with study_outputs(out) as stage:
        failed, table = _run_cases(stage, fmu_dir, planned, repeat, options, quick, earlier)
    if failed:
        raise SimulationError(f"{len(failed)} of {len(planned)} benchmark cases failed ({'; '.join(failed.values())}); "
                              f"the other cases are in {out / 'bench.json'} (complete: false)")
    return table, summary(table, quick, earlier)


def _earlier_work_precision(out: Path) -> dict | None:
    """The ``work_precision`` section of ``out/bench.json`` (a ``--work-precision`` run), if any."""
    path = out / "bench.json"
    try:
        return json.loads(path.read_text()).get("work_precision") if path.is_file() else None
    except (OSError, ValueError):
        return None


def _run_cases(out: Path, fmu_dir: Path, planned: list[str], repeat: int, options: BenchSettings,
               quick: bool, work_precision: dict | None = None) -> tuple[dict[str, str], pd.DataFrame]:
    """The cases one after the other, bench.csv and bench.json rewritten in ``out`` after each,
    bench.png at the end: the failed cases (name: reason) and the table of the others."""
    from ..output import save_figure

    work = out / "work"
    rows: list[dict] = []
    failed: dict[str, str] = {}
    table = _table(rows)
    _write(out, table, quick, planned, failed, work_precision)  # an empty, incomplete bench.json from the start
    for name in planned:
        group, description = _describe(name)
        times = 1 if name.startswith(("export_", "build_")) or name == "scipy_reference" else repeat
        measured = []
        try:
            for k in range(times):
                print(f"{name} ({k + 1}/{times})", file=sys.stderr, flush=True)
                measured.append(_in_subprocess(name, fmu_dir, work, options))
        except CaseFailed as err:
            print(str(err), file=sys.stderr, flush=True)
            failed[name] = str(err)
            _write(out, table, quick, planned, failed, work_precision)
            continue
        walls = [m["wall_s"] for m in measured]
        row = {"case": name, "group": group, "description": description, "repeats": times,
               "median_wall_s": statistics.median(walls), "min_wall_s": min(walls),
               "peak_rss_mb": max(m["peak_rss_mb"] for m in measured)}
        if all("cpu_s" in m for m in measured):
            row["median_cpu_s"] = statistics.median(m["cpu_s"] for m in measured)
        if all("whole_process_wall_s" in m for m in measured):
            row["median_whole_process_wall_s"] = statistics.median(m["whole_process_wall_s"] for m in measured)
        row.update({k: v for k, v in measured[-1].items()
                    if k not in ("wall_s", "cpu_s", "peak_rss_mb", "whole_process_wall_s")})
        rows.append(row)
        table = _table(rows)
        _write(out, table, quick, planned, failed, work_precision)
    if not table.empty:
        save_figure(_figure(table), out / "bench.png")
    return failed, table


def _figure(table: pd.DataFrame):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sweep = table[table["case"].str.startswith("sag_nelm_")]
    fig, axes = plt.subplots(1, 2 if len(sweep) else 1, figsize=(13 if len(sweep) else 8, 0.5 * len(table) + 2),
                             squeeze=False)
    ax = axes[0, 0]
    per_second = table.get("wall_s_per_simulated_s", pd.Series(np.nan, index=table.index))
    simulates = per_second.notna()
    cost = per_second.where(simulates, table["median_wall_s"])
    ax.barh(table["case"], cost, color=np.where(simulates, "tab:blue", "tab:gray"))
    for y, row in enumerate(table.to_dict("records")):
        if simulates.iloc[y]:
            label = (f" {cost.iloc[y]:.3g} s per simulated s (x{row['ratio_to_fastest_in_group']:.1f}),"
                     f" {row['real_time_factor']:.1f}x real time")
        else:
            label = f" {row['median_wall_s']:.2f} s (x{row['ratio_to_fastest_in_group']:.1f})"
        ax.text(cost.iloc[y], y, label, va="center", fontsize=8)
    ax.set_xscale("log")
    ax.invert_yaxis()
    ax.set_xlabel("median wall time of the timed call: per simulated second (blue; ratios per simulated second "
                  "within a group) or whole (grey: exports)", fontsize=8)
    if len(sweep):
        ax = axes[0, 1]
        per_second = sweep["median_wall_s"] / sweep["simulated_s"]
        ax.loglog(sweep["nelm"], per_second, "o-", label="SagTest CS")
        n = sweep["nelm"].to_numpy(float)
        ax.loglog(n, per_second.iloc[0] * (n / n[0]) ** 1.2, "k--", lw=0.8, label="nElm^1.2 (target bound)")
        ax.set_xlabel("nElm")
        ax.set_ylabel("wall time per simulated second (s)")
        ax.legend()
    fig.tight_layout()
    return fig


def format_table(table: pd.DataFrame, headline: dict) -> str:
    columns = [c for c in ("case", "group", "median_wall_s", "wall_s_per_simulated_s", "real_time_factor",
                           "real_time_factor_cpu", "ratio_to_fastest_in_group", "median_whole_process_wall_s",
                           "peak_rss_mb") if c in table]
    with pd.option_context("display.width", 160, "display.max_columns", 12):
        text = table[columns].to_string(index=False, float_format=lambda v: f"{v:.3g}")
    keys = {k: v for k, v in headline.items() if k not in ("horizons_s", "machine", "whole_process_wall_s")}
    return text + "\n" + "\n".join(f"{k}: {v if not isinstance(v, float) else f'{v:.3g}'}" for k, v in keys.items())


def run_work_precision(out: Path | str = "results/bench", fmu_dir: Path | str | None = None, quick: bool = False,
                       robot: str = "cablar") -> dict:
    """``bench --work-precision``: the diagram (work_precision.png), its points
    (work_precision.csv) and ``work_precision`` in bench.json (an earlier bench run's other
    keys kept), all reaching ``out`` together when the run ends."""
    from ..errors import InputError
    from ..output import prepare_output_dir, save_figure, study_outputs, write_csv, write_json
    from . import work_precision

    if robot != "cablar":
        raise InputError(f"bench --work-precision runs on CABLAR only so far, got --robot {robot}")
    out, fmu_dir = prepare_output_dir(out), resolve_fmu_dir(fmu_dir)
    earlier = out / "bench.json"
    bench = json.loads(earlier.read_text()) if earlier.is_file() else {}
    with study_outputs(out) as stage:
        table = work_precision.run(stage / "work", fmu_dir, quick)
        section = work_precision.summary(table)
        write_csv(table, stage / "work_precision.csv")
        save_figure(work_precision.figure(table), stage / "work_precision.png")
        bench["error_at_accuracy"] = _error_at_accuracy(section)
        write_json({**bench, "work_precision": section}, stage / "bench.json")
    return section


def _command(args: argparse.Namespace) -> int:
    from .index_page import refresh_index

    if args.work_precision:
        section = run_work_precision(args.out, args.fmus, args.quick, args.robot)
        print(json.dumps({k: section[k] for k in ("loosest_rtol_meeting_accuracy", "at_accuracy")}, indent=1))
        print(f"wrote {Path(args.out) / 'work_precision.png'}, work_precision.csv, bench.json (work_precision)")
        return 0
    table, headline = run(args.out, args.fmus, args.repeat, args.case, args.quick)
    print(format_table(table, headline))
    print(f"wrote {Path(args.out) / 'bench.csv'}, bench.json, bench.png")
    index = refresh_index(args.out)
    if index is not None:
        print(f"updated {index}")
    return 0


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="benchmarks: CABLAR real-time factors, build time, nElm scaling, scipy")
    p.add_argument("--out", default="results/bench")
    p.add_argument("--fmus", help=FMUS_HELP)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--quick", action="store_true", help="short horizons and a small nElm sweep (CI)")
    p.add_argument("--case", action="append", choices=list(CASES) + [f"sag_nelm_{n}" for n in (1, 2, 5, 10, 20, 50)],
                   help="only this case (repeatable)")
    p.add_argument("--work-precision", action="store_true",
                   help="CPU time against the error reached, per solver and tolerance (work_precision.png)")
    p.add_argument("--robot", default="cablar", help="the robot of --work-precision (CABLAR only so far)")
    p.set_defaults(func=_command)
