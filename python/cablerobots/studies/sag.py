"""Static sag validation against the paper's Table 6 (``cablerobots sag``).

The SagTest FMU (a horizontal cable clamped at one end, its other end on a slider pulled by a
dead weight) is run to rest at each of the nine lengths of Table 6; the sag of the mid-span
mass is compared with the experiment. ``--fit`` identifies two global physical parameters
(the same for all rows) by least squares: the bending stiffness ``cRot`` and the
specific mass ``mSpec`` (with the dead weight held at the paper's 6 N; the sag depends on
mSpec/T only, so this is equivalent to fitting an effective tension). ``--fit-rows 1,3,5,7,9``
fits them to those rows of Table 6 only (1-based) and predicts the others, the held-out rows.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import InputError, SimulationError
from ..library import FMUS_HELP, add_backend_argument
from ..stiffness import StiffnessRule
from ..tables import sag_table
from .parameters import element_count

SAG_MODEL = "CableRobots.Examples.SagTest"
DEFAULT_NELM = 5
PAPER_MAX_ERROR_MM = 0.118  # the paper's own simulation against its experiment
FIT_PARAMETERS = ("cRot", "mSpec")
FIT_BOUNDS = {"cRot": (1e-3, 200.0), "mSpec": (1e-3, 0.05)}
SETTLE_TOL_M = 1e-7  # the sag may change by at most this over the last second
MAX_STOP_TIME_S = 80.0
# The slowest motion at rest is the cable masses swinging across the chord. The axial dampers
# act along the springs, nearly perpendicular to that swing, and dRot is small, so it decays
# through the drag on each mass alone: amplitude ~ exp(-t/tau), tau = 2·mElm/dDrag with
# mElm = mSpec·L/nElm. The drag is per mass, not per kg, so tau grows as the masses get
# heavier: 1.35 s for nElm = 5 at L = 5 m, but 6.7 s for nElm = 1 (one 67 g mass), which needs
# ~15 tau ~ 100 s to go from a 0.13 m start to the 1e-7 m criterion. The time limit is
# therefore SETTLE_TIME_CONSTANTS·tau where that exceeds MAX_STOP_TIME_S.
SETTLE_TIME_CONSTANTS = 25.0


def fit_row_numbers(rows, n_rows: int) -> list[int]:
    """The 1-based Table 6 rows to fit, checked: a non-empty list of distinct integers from 1 to
    ``n_rows``, more of them than there are fitted parameters (one row more than the parameters
    leaves a residual to estimate their standard errors from). ``rows`` is a list of integers or
    the command line's comma-separated text ("1,3,5,7,9")."""
    if isinstance(rows, str):
        items = [item.strip() for item in rows.split(",")]
        if rows.strip() == "":
            raise InputError("--fit-rows is empty: give 1-based Table 6 rows, e.g. --fit-rows 1,3,5,7,9")
        bad = [item for item in items if not item.isdigit()]
        if bad:
            raise InputError(f"--fit-rows {rows!r}: {bad[0]!r} is not a row number (give 1-based Table 6 rows "
                             f"from 1 to {n_rows}, separated by commas, e.g. 1,3,5,7,9)")
        rows = [int(item) for item in items]
    rows = list(rows)
    if any(isinstance(r, bool) or not isinstance(r, (int, np.integer)) for r in rows):
        raise InputError(f"fit rows must be integers (1-based Table 6 rows), got {rows!r}")
    outside = [int(r) for r in rows if not 1 <= r <= n_rows]
    if outside:
        raise InputError(f"fit row {outside[0]} is not a row of Table 6: its rows are 1 to {n_rows}")
    repeated = sorted({int(r) for r in rows if rows.count(r) > 1})
    if repeated:
        raise InputError(f"fit row {repeated[0]} is given twice: give each Table 6 row once")
    needed = len(FIT_PARAMETERS) + 1
    if len(rows) < needed:
        raise InputError(f"{len(rows)} fit row{'s' if len(rows) != 1 else ''} for {len(FIT_PARAMETERS)} fitted "
                         f"parameters ({', '.join(FIT_PARAMETERS)}): give at least {needed} rows")
    return sorted(int(r) for r in rows)


@dataclass(frozen=True)
class SettledSag:
    """The sag at rest and what it took to get there."""

    sag_m: float
    stop_time_s: float  # the horizon of the run that settled
    simulated_s: float  # all runs together (the horizon doubles until it settles)
    time_limit_s: float  # the longest horizon that would have been tried


@dataclass
class FitResult:
    """A least-squares fit of global parameters to the nine rows of Table 6."""

    values: dict[str, float]
    standard_errors: dict[str, float]
    correlation: float
    rms_error_mm: float
    max_abs_error_mm: float
    evaluations: int
    start: dict[str, float] = field(default_factory=dict)


def sag_fmu(nelm: int = DEFAULT_NELM, fmu_dir: Path | str | None = None, backend: str = "auto",
            library: Path | None = None, stiffness_rule: StiffnessRule | str = StiffnessRule.paper) -> Path:
    """The SagTest FMU for ``nelm`` elements and a stiffness rule, built when missing or stale
    (both are structural: constants of the FMU)."""
    from ..export import ensure_fmu
    from ..library import default_library

    nelm, rule = element_count(nelm), StiffnessRule.of(stiffness_rule)
    modifiers: dict = {} if nelm == DEFAULT_NELM else {"nElm": nelm}
    if rule is not StiffnessRule.paper:
        modifiers["stiffnessRule"] = rule
    return ensure_fmu(library or default_library(), SAG_MODEL, fmu_dir, backend=backend, modifiers=modifiers)


def default_parameters(fmu: Path) -> dict[str, float | str]:
    """The SagTest parameters as the FMU's start values; the stiffness rule by its name (the FMU
    holds the enumeration's ordinal)."""
    from ..fmu.description import variables  # fmpy is heavy (~0.4 s) and the CLI imports every study

    names = ("nElm", "T", "cRot", "dRot", "mSpec", "E", "diam", "dAxial", "dDrag", "stiffnessRule")
    found = variables(fmu)
    parameters: dict[str, float | str] = {}
    for name in names:
        start = found[name].start if name in found else None
        if start is not None:
            parameters[name] = start
    if "stiffnessRule" in parameters:
        parameters["stiffnessRule"] = list(StiffnessRule)[int(parameters["stiffnessRule"]) - 1].name
    return parameters


def swing_time_constant_s(length_m: float, parameters: dict[str, float | str]) -> float | None:
    """tau = 2·mElm/dDrag (s), the decay time of the masses' swing at rest (see
    SETTLE_TIME_CONSTANTS); None without drag or without the parameters."""
    try:
        nelm, m_spec, drag = (float(parameters[k]) for k in ("nElm", "mSpec", "dDrag"))
    except KeyError:
        return None
    if not (drag > 0 and nelm >= 1 and m_spec > 0):
        return None
    return 2.0 * m_spec * float(length_m) / nelm / drag


def settle_time_limit_s(length_m: float, parameters: dict[str, float | str]) -> float:
    """The longest horizon :func:`settle_sag` tries: MAX_STOP_TIME_S, or SETTLE_TIME_CONSTANTS
    swing time constants where the swing decays more slowly than that allows."""
    tau = swing_time_constant_s(length_m, parameters)
    return MAX_STOP_TIME_S if tau is None else max(MAX_STOP_TIME_S, SETTLE_TIME_CONSTANTS * tau)


def sag_start_values(length_m: float, parameters: dict[str, float | str]) -> dict[str, float]:
    """The start values of one sag run: the cable length and, of ``parameters``, the fitted
    ones and the tension T."""
    start = {k: float(v) for k, v in parameters.items() if k in FIT_PARAMETERS or k == "T"}
    start["L"] = float(length_m)
    return start


def settle_sag(fmu: Path, length_m: float, parameters: dict[str, float | str], mode: str = "cs",
               overrides: Mapping[str, float] | None = None) -> SettledSag:
    """Run the sag test from the straight start until the sag moves by at most SETTLE_TOL_M over
    the last second: 10 s, then twice as long each time, up to :func:`settle_time_limit_s`.
    ``overrides`` are start values set over the run's own (a sweep's parameters: E, dAxial, ...);
    ``parameters`` should hold them too, so that the time limit sees the run's mSpec and dDrag."""
    from ..fmu.simulation import simulate  # fmpy is heavy (~0.4 s) and the CLI imports every study

    if not np.isfinite(length_m) or length_m <= 0:
        raise InputError(f"cable length must be positive, got {length_m}")
    start = {**sag_start_values(length_m, parameters), **dict(overrides or {})}
    limit = settle_time_limit_s(length_m, parameters)
    stop, simulated = 10.0, 0.0
    while True:
        result = simulate(fmu, mode, stop_time=stop, start_values=start, outputs=["sag"],
                          output_interval=0.05, relative_tolerance=1e-8)
        simulated += stop
        t, sag = result["time"].to_numpy(), result["sag"].to_numpy()
        if not np.all(np.isfinite(sag)):
            raise SimulationError(f"sag test at L = {length_m} m gave NaN")
        last_second = sag[t >= t[-1] - 1.0]
        if np.ptp(last_second) <= SETTLE_TOL_M:
            return SettledSag(float(sag[-1]), stop, simulated, limit)
        if stop >= limit:
            tau = swing_time_constant_s(length_m, parameters)
            raise SimulationError(
                f"sag test at L = {length_m} m did not settle within {stop:g} s "
                f"(still moving by {np.ptp(last_second) * 1e3:.2g} mm over the last second"
                + (f"; swing time constant 2·mElm/dDrag = {tau:.3g} s)" if tau else ")"))
        stop = min(2 * stop, limit)


def simulate_sag(fmu: Path, length_m: float, parameters: dict[str, float | str], mode: str = "cs") -> float:
    """Sag (m) of the mid-span mass at rest for one cable length (:func:`settle_sag`)."""
    return settle_sag(fmu, length_m, parameters, mode).sag_m


def settle_curve(fmu: Path, lengths_m: np.ndarray, parameters: dict[str, float | str], mode: str = "cs",
                 progress: bool = False, overrides: Mapping[str, float] | None = None) -> list[SettledSag]:
    """The settled sag at each length (:func:`settle_sag`)."""
    iterator = lengths_m
    if progress:
        from tqdm import tqdm

        iterator = tqdm(lengths_m, desc="sag test", unit="length", file=sys.stderr, leave=False)
    return [settle_sag(fmu, float(length), parameters, mode, overrides) for length in iterator]


def sag_curve(fmu: Path, lengths_m: np.ndarray, parameters: dict[str, float | str], mode: str = "cs",
              progress: bool = False) -> np.ndarray:
    """Sag (mm) at each length."""
    return np.array([s.sag_m * 1e3 for s in settle_curve(fmu, lengths_m, parameters, mode, progress)])


def fit_parameters(fmu: Path, table: pd.DataFrame, parameters: dict[str, float | str], mode: str = "cs",
                   progress: bool = False) -> FitResult:
    """Least-squares fit of (cRot, mSpec) to the experiment column; the same values for all rows.

    Standard errors come from the Jacobian at the optimum: cov = s^2 (J^T J)^-1 with
    s^2 = RSS/(n - p).
    """
    from scipy.optimize import least_squares

    lengths = table["length_m"].to_numpy()
    measured = table["experiment_mm"].to_numpy()
    start = {n: float(parameters[n]) for n in FIT_PARAMETERS}
    scale = np.array([start[n] for n in FIT_PARAMETERS])
    evaluations = 0

    def residuals(theta: np.ndarray) -> np.ndarray:
        nonlocal evaluations
        evaluations += 1
        trial = dict(parameters)
        trial.update({n: float(v) for n, v in zip(FIT_PARAMETERS, theta * scale)})
        if progress:
            print(f"  fit evaluation {evaluations}: " +
                  ", ".join(f"{n} = {trial[n]:.5g}" for n in FIT_PARAMETERS), file=sys.stderr, flush=True)
        return sag_curve(fmu, lengths, trial, mode) - measured

    lower = np.array([FIT_BOUNDS[n][0] for n in FIT_PARAMETERS]) / scale
    upper = np.array([FIT_BOUNDS[n][1] for n in FIT_PARAMETERS]) / scale
    solution = least_squares(residuals, np.ones(len(FIT_PARAMETERS)), bounds=(lower, upper),
                             diff_step=1e-4, x_scale="jac", xtol=1e-10, ftol=1e-12)
    values = solution.x * scale
    jac = solution.jac / scale  # d residual / d parameter, in mm per unit
    dof = max(len(measured) - len(values), 1)
    s2 = float(solution.fun @ solution.fun) / dof
    try:
        cov = s2 * np.linalg.inv(jac.T @ jac)
        errors = np.sqrt(np.diag(cov))
        corr = float(cov[0, 1] / (errors[0] * errors[1])) if len(values) == 2 else float("nan")
    except np.linalg.LinAlgError:
        errors, corr = np.full(len(values), np.nan), float("nan")
    return FitResult(
        values={n: float(v) for n, v in zip(FIT_PARAMETERS, values)},
        standard_errors={n: float(e) for n, e in zip(FIT_PARAMETERS, errors)},
        correlation=corr,
        rms_error_mm=float(np.sqrt(np.mean(solution.fun ** 2))),
        max_abs_error_mm=float(np.max(np.abs(solution.fun))),
        evaluations=evaluations,
        start=start,
    )


def compare(table: pd.DataFrame, model_mm: np.ndarray, fit_rows: list[int] | None = None) -> pd.DataFrame:
    """The sag.csv table: experiment, the paper's simulation, ours and our error; after a fit
    also ``fitted``, whether a row was fitted (False: held out, predicted)."""
    frame = pd.DataFrame({
        "length_m": table["length_m"],
        "experiment_mm": table["experiment_mm"],
        "paper_sim_mm": table["paper_sim_mm"],
        "model_mm": model_mm,
        "abs_error_mm": np.abs(model_mm - table["experiment_mm"].to_numpy()),
    })
    if fit_rows is not None:
        frame["fitted"] = np.isin(np.arange(1, len(frame) + 1), fit_rows)
    return frame


def error_summary(frame: pd.DataFrame) -> dict[str, float | bool]:
    """The numbers of summary.json that a :func:`compare` table gives (also the metrics of a
    ``cablerobots sweep`` of the sag study): the errors against the experiment and the sag itself
    (max_sag_mm is the sag at the longest length)."""
    errors = frame["abs_error_mm"].to_numpy()
    model = frame["model_mm"].to_numpy()
    return {
        "max_abs_error_mm": float(errors.max()),
        "rms_error_mm": float(np.sqrt(np.mean(errors ** 2))),
        "max_sag_mm": float(model.max()),
        "mean_sag_mm": float(model.mean()),
        "passed": bool(errors.max() <= PAPER_MAX_ERROR_MM),
    }


def plot(frame: pd.DataFrame, path: Path, title: str) -> Path:
    """sag.png: sag against length (experiment, paper, ours) and the errors."""
    from ..output import save_figure
    from .figure_style import slide_style

    with slide_style() as plt:
        fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7.5), sharex=True,
                                          gridspec_kw={"height_ratios": [2.2, 1]})
        _draw_sag(frame, top, bottom, title)
        fig.tight_layout()
        return save_figure(fig, path)


def _draw_sag(frame: pd.DataFrame, top, bottom, title: str) -> None:
    L = frame["length_m"]
    held_out = ~frame["fitted"] if "fitted" in frame and not frame["fitted"].all() else None
    top.plot(L, frame["experiment_mm"], "ko", label="experiment (Table 6)")
    top.plot(L, frame["paper_sim_mm"], "s", mfc="none", color="tab:blue", label="paper simulation (Dymola)")
    top.plot(L, frame["model_mm"], "-x", color="tab:red", label="this model (FMU)")
    if held_out is not None:
        top.plot(L[held_out], frame["model_mm"][held_out], "D", ms=9, mfc="none", mew=1.5, color="tab:orange",
                 label="held out: predicted, not fitted")
    top.set_ylabel("sag (mm)")
    top.set_title(title, fontsize=12)
    top.grid(alpha=0.3)
    top.legend()
    bottom.plot(L, (frame["paper_sim_mm"] - frame["experiment_mm"]).abs(), "s", mfc="none",
                color="tab:blue", label="paper |error|")
    bottom.plot(L, frame["abs_error_mm"], "-x", color="tab:red", label="this model |error|")
    if held_out is not None:
        bottom.plot(L[held_out], frame["abs_error_mm"][held_out], "D", ms=9, mfc="none", mew=1.5,
                    color="tab:orange", label="held-out rows")
    bottom.axhline(PAPER_MAX_ERROR_MM, color="tab:blue", ls=":", lw=1, label="paper max 0.118 mm")
    bottom.set_xlabel("cable length (m)")
    bottom.set_ylabel("|error| (mm)")
    bottom.grid(alpha=0.3)
    top_error = max(PAPER_MAX_ERROR_MM, float(frame["abs_error_mm"].max()),
                    float((frame["paper_sim_mm"] - frame["experiment_mm"]).abs().max()))
    bottom.set_ylim(0, 1.6 * top_error)  # room for the legend above the points
    bottom.legend(loc="upper left", ncol=3, fontsize=10)


@dataclass
class SagReport:
    table: pd.DataFrame
    summary: dict
    passed: bool


def run(nelm: int = DEFAULT_NELM, out: Path | str = "results/sag", fit: bool = False, mode: str = "cs",
        fmu_dir: Path | str | None = None, backend: str = "auto", progress: bool = True,
        fit_rows: list[int] | str | None = None) -> SagReport:
    """The whole study: (fit,) simulate the nine lengths, write sag.csv, sag.png, summary.json.
    ``fit_rows`` (1-based rows of Table 6, with ``fit``) fits those rows only; the errors on the
    fitted and on the held-out rows are reported apart."""
    from ..output import prepare_output_dir, study_outputs, write_csv, write_json

    if mode not in ("me", "cs"):
        raise InputError(f"unknown mode {mode!r} (choose me or cs)")
    nelm = element_count(nelm)
    table = sag_table()
    if fit_rows is not None and not fit:
        raise InputError("--fit-rows chooses the rows that --fit fits: add --fit")
    rows = fit_row_numbers(fit_rows, len(table)) if fit_rows is not None else list(range(1, len(table) + 1))
    out = prepare_output_dir(out)
    started = time.perf_counter()
    fmu = sag_fmu(nelm, fmu_dir, backend)
    parameters = default_parameters(fmu)
    fit_result = None
    if fit:
        fit_result = fit_parameters(fmu, table.iloc[[r - 1 for r in rows]], parameters, mode, progress)
        parameters.update(fit_result.values)
    settled = settle_curve(fmu, table["length_m"].to_numpy(), parameters, mode, progress)
    frame = compare(table, np.array([s.sag_m * 1e3 for s in settled]), rows if fit else None)
    checked = error_summary(frame)
    errors = frame["abs_error_mm"].to_numpy()
    summary: dict[str, Any] = {
        "max_abs_error_mm": checked["max_abs_error_mm"],
        "rms_error_mm": checked["rms_error_mm"],
        "max_sag_mm": checked["max_sag_mm"],
        "mean_sag_mm": checked["mean_sag_mm"],
        "paper_max_abs_error_mm": float((table["paper_sim_mm"] - table["experiment_mm"]).abs().max()),
        "paper_rms_error_mm": float(np.sqrt(np.mean((table["paper_sim_mm"] - table["experiment_mm"]) ** 2))),
        "threshold_mm": PAPER_MAX_ERROR_MM,
        "passed": checked["passed"],
        "parameters": {**parameters, "nElm": int(nelm)},
        "mode": mode,
        "fmu": str(fmu),
        "simulated_s": float(sum(s.simulated_s for s in settled)),
        "wall_time_s": time.perf_counter() - started,
    }
    if fit_result is not None:
        fitted = frame["fitted"].to_numpy()
        held_out = [r for r in range(1, len(table) + 1) if r not in rows]
        summary["max_abs_error_fit_rows_mm"] = float(errors[fitted].max())
        summary["max_abs_error_heldout_mm"] = float(errors[~fitted].max()) if held_out else None
        summary["fit"] = {
            "parameters": fit_result.values,
            "standard_errors": fit_result.standard_errors,
            "correlation": fit_result.correlation,
            "start": fit_result.start,
            "evaluations": fit_result.evaluations,
            "rows": rows,
            "heldout_rows": held_out,
            "method": f"scipy.optimize.least_squares (trust-region reflective) on Table 6 rows "
                      f"{', '.join(map(str, rows))} (1-based), global parameters, dead weight fixed at T",
        }
    with study_outputs(out) as stage:
        write_csv(frame, stage / "sag.csv")
        title = (f"Cable sag, nElm = {nelm}, cRot = {parameters['cRot']:.3g} N·m/rad, "
                 f"mSpec = {parameters['mSpec']:.4g} kg/m")
        if fit and len(rows) < len(table):
            title += f"\nfitted to Table 6 rows {','.join(map(str, rows))}; the others held out"
        plot(frame, stage / "sag.png", title)
        write_json(summary, stage / "summary.json")
    return SagReport(frame, summary, summary["passed"])


def format_report(report: SagReport) -> str:
    lines = [report.table.to_string(index=False, float_format=lambda v: f"{v:.3f}")]
    s = report.summary
    lines.append(f"max |error| {s['max_abs_error_mm']:.3f} mm, RMS {s['rms_error_mm']:.3f} mm "
                 f"(paper: {s['paper_max_abs_error_mm']:.3f} / {s['paper_rms_error_mm']:.3f} mm)")
    if "fit" in s:
        f = s["fit"]
        lines.append("fit: " + ", ".join(
            f"{n} = {v:.5g} ± {f['standard_errors'][n]:.2g}" for n, v in f["parameters"].items())
            + f" (correlation {f['correlation']:.2f}, {f['evaluations']} evaluations)")
        if f["heldout_rows"]:
            lines.append(f"fitted rows {','.join(map(str, f['rows']))}: max |error| "
                         f"{s['max_abs_error_fit_rows_mm']:.3f} mm; held-out rows "
                         f"{','.join(map(str, f['heldout_rows']))}: max |error| {s['max_abs_error_heldout_mm']:.3f} mm")
    lines.append("PASS" if report.passed else f"FAIL: max error above {PAPER_MAX_ERROR_MM} mm")
    return "\n".join(lines)


def _command(args: argparse.Namespace) -> int:
    report = run(args.nelm, args.out, args.fit, args.mode, args.fmus, args.backend, fit_rows=args.fit_rows)
    print(format_report(report))
    print(f"wrote {Path(args.out) / 'sag.csv'}, sag.png, summary.json")
    return 0 if report.passed else 1


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("sag", help="static sag validation against the paper's Table 6")
    p.add_argument("--nelm", type=int, default=DEFAULT_NELM, help="number of cable elements (default 5)")
    p.add_argument("--out", default="results/sag", help="output directory")
    p.add_argument("--fit", action="store_true", help="fit cRot and mSpec (global) to the experiment first")
    p.add_argument("--fit-rows", metavar="ROWS",
                   help="with --fit: fit only these 1-based rows of Table 6 (e.g. 1,3,5,7,9; at least 3) and "
                        "report the held-out rows apart")
    p.add_argument("--mode", default="cs", choices=["me", "cs"], help="FMI mode (default cs)")
    p.add_argument("--fmus", help=FMUS_HELP)
    add_backend_argument(p)
    p.set_defaults(func=_command)
