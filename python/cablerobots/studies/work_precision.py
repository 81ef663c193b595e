"""Work-precision diagram of CABLAR (``cablerobots bench --work-precision``).

CPU time against the error reached, the way numerical-ODE work compares solvers: each solver
over a range of relative tolerances, its error the largest difference over the run from a tight
reference (the FMU's RODAS4 in Co-Simulation at rtol 1e-10) in platform position (mm),
orientation (degrees) and cable tension (N), at the 10 ms output points.

Solvers: the FMU's RODAS4 and ROS34PW2 in Co-Simulation on Table 4's 70 s, fmpy's CVode on the
Model Exchange FMU (exact dense Jacobian) on its first 10 s, and scipy's Radau and BDF on the
numpy model of :mod:`cablerobots.robot.reference_model` on its first 0.5 s (minutes of CPU
otherwise). Costs are compared per simulated second (CPU s per simulated s), and each figure is
the simulation call alone: the feed-forward, the FMU's extraction and loading and the imports
are outside it; the ``whole_process_*`` columns give the whole process of each point beside it.
The numpy model is not the FMU's model to the last digit (its own smoothing and kinematics), so
scipy's error flattens at their difference (``bench``'s scipy cross-check) however tight it runs.

Each point runs in a fresh process (as the bench cases do); its outputs go to ``work/`` and the
errors are computed there from the reference's outputs.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

#: The accuracy a study needs (README): the largest difference from the tight reference over the run.
ACCURACY = {"position_mm": 0.01, "orientation_deg": 0.001, "tension_n": 0.01}
REFERENCE_RTOL = 1e-10
TOLERANCES = (1e-3, 1e-4, 1e-5, 3e-6, 1e-6, 1e-7, 1e-8)  # 3e-6: between the decades where the accuracy is crossed
# solver -> (family, description, tolerances, horizon key)
SOLVERS = {
    "cs_rodas4": ("fmu_cs", "FMU Co-Simulation, RODAS4 (fresh Jacobian every step)", TOLERANCES, "cs"),
    "cs_ros34pw2": ("fmu_cs", "FMU Co-Simulation, ROS34PW2 (W-method, Jacobian kept up to 20 steps)",
                    TOLERANCES, "cs"),
    "me_cvode": ("fmu_me", "FMU Model Exchange, fmpy's CVode (BDF, exact dense Jacobian)",
                 (1e-4, 1e-5, 1e-6, 1e-7, 1e-8), "me"),
    "scipy_radau": ("scipy", "numpy model, scipy Radau (sparse Jacobian by differences)", (1e-4, 1e-6), "scipy"),
    "scipy_bdf": ("scipy", "numpy model, scipy BDF (sparse Jacobian by differences)", (1e-4, 1e-6), "scipy"),
}
HORIZONS = {"full": {"cs": 70.0, "me": 10.0, "scipy": 0.5}, "quick": {"cs": 5.0, "me": 0.5, "scipy": 0.1}}
OUTPUT_COLUMNS = [f"r[{i}]" for i in (1, 2, 3)] + [f"rpy[{i}]" for i in (1, 2, 3)] + [f"T[{i}]" for i in range(1, 9)]


def _cpu_s() -> float:
    from .bench import _cpu_s as cpu

    return cpu()


def point(solver: str, rtol: float, fmu_dir: Path, work: Path, horizon_s: float) -> dict:
    """One run of ``solver`` at ``rtol`` in this process: its outputs written to ``work`` (CSV),
    its CPU and wall time of the simulation call and, for the FMU in CS, the solver's counters."""
    from .bench import _cablar_inputs, _solver_counters
    from .cablar import cablar_fmu, run_open_loop

    family = SOLVERS[solver][0] if solver in SOLVERS else "fmu_cs"
    stats = Path(tempfile.mkdtemp(prefix="cablerobots-wp-")) / "solver.jsonl"
    os.environ["CABLEROBOTS_SOLVER_STATS"] = str(stats)
    trajectory, commands = _cablar_inputs("paper")
    fmu = cablar_fmu(fmu_dir=fmu_dir)
    extra: dict = {}
    if family == "scipy":
        from ..robot import reference_model as ref
        from .bench import _cablar_reference_model

        model = _cablar_reference_model(trajectory, commands)
        t_out = np.round(np.arange(0.0, horizon_s + 5e-3, 0.01), 10)
        started, cpu = time.perf_counter(), _cpu_s()
        outputs, solution = ref.simulate(model, t_out, rtol=rtol, atol=rtol * 1e-3,
                                         method="Radau" if solver == "scipy_radau" else "BDF")
        wall, cpu = time.perf_counter() - started, _cpu_s() - cpu
        result = pd.DataFrame({"time": t_out[:len(outputs["r"])],
                               **{f"r[{i + 1}]": outputs["r"][:, i] for i in range(3)},
                               **{f"rpy[{i + 1}]": outputs["rpy"][:, i] for i in range(3)},
                               **{f"T[{i + 1}]": outputs["T"][:, i] for i in range(outputs["T"].shape[1])}})
        extra.update(rhs_evaluations=int(solution.nfev), jacobians=int(solution.njev),
                     lu_factorisations=int(solution.nlu))
    else:
        mode = "me" if family == "fmu_me" else "cs"
        cs_solver = {"cs_rodas4": "rodas4", "cs_ros34pw2": "ros34pw2", "reference": "rodas4"}.get(solver)
        started, cpu = time.perf_counter(), _cpu_s()
        result = run_open_loop(fmu, trajectory, commands, mode, progress=False, stop_time=horizon_s,
                               relative_tolerance=rtol, cs_solver=cs_solver)
        wall, cpu = time.perf_counter() - started, _cpu_s() - cpu
        extra.update({k: v for k, v in _solver_counters(stats).items() if isinstance(v, (int, float))})
    result[["time"] + OUTPUT_COLUMNS].to_csv(work / f"{solver}_{rtol:.0e}.csv", index=False, float_format="%.17g")
    return {"wall_s": wall, "cpu_s": cpu, "simulated_s": horizon_s, **extra}


def _in_subprocess(solver: str, rtol: float, fmu_dir: Path, work: Path, horizon_s: float) -> dict:
    from .bench import CaseFailed
    from .bench import _cpu_s as cpu

    code = ("import json; from pathlib import Path; from cablerobots.studies.work_precision import point; "
            f"print(json.dumps(point({solver!r}, {rtol!r}, Path({str(fmu_dir)!r}), Path({str(work)!r}), "
            f"{horizon_s!r})))")
    started, cpu0 = time.perf_counter(), cpu()
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    if done.returncode != 0:
        lines = [ln for ln in done.stderr.strip().splitlines() if ln.strip()]
        raise CaseFailed(f"work-precision {solver} at rtol {rtol:g} failed: {lines[-1] if lines else 'no output'}")
    measured = json.loads(done.stdout.strip().splitlines()[-1])
    measured.update(whole_process_wall_s=time.perf_counter() - started, whole_process_cpu_s=cpu() - cpu0)
    return measured


def errors(result: pd.DataFrame, reference: pd.DataFrame) -> dict[str, float]:
    """Largest differences from the reference at the result's output times (matched to 1 µs):
    position (mm), orientation (deg), tension (N)."""
    ref = reference.set_index(np.round(reference["time"].to_numpy(), 6))
    times = np.round(result["time"].to_numpy(), 6)
    keep = np.isin(times, ref.index)
    if not keep.any():
        raise ValueError("no output time of the run is in the reference")
    mine, theirs = result[keep], ref.loc[times[keep]]

    def largest(columns: list[str], scale: float = 1.0) -> float:
        return float(np.max(np.abs(mine[columns].to_numpy() - theirs[columns].to_numpy()))) * scale

    return {"position_mm": largest([f"r[{i}]" for i in (1, 2, 3)], 1e3),
            "orientation_deg": largest([f"rpy[{i}]" for i in (1, 2, 3)]),
            "tension_n": largest([f"T[{i}]" for i in range(1, 9)])}


def meets_accuracy(row: dict) -> bool:
    return all(row[f"error_{k}"] <= v for k, v in ACCURACY.items())


def loosest_meeting_accuracy(table: pd.DataFrame) -> dict[str, float | None]:
    """Per solver, the loosest relative tolerance whose errors are all within :data:`ACCURACY`
    (tighter tolerances than it meet it too, checked: else None)."""
    chosen: dict[str, float | None] = {}
    for solver, rows in table.groupby("solver", sort=False):
        ordered = rows.sort_values("rtol").to_dict("records")  # tightest first
        best = None
        for row in ordered:
            if not meets_accuracy(row):
                break
            best = row["rtol"]
        chosen[str(solver)] = best
    return chosen


def run(work: Path, fmu_dir: Path, quick: bool = False, solvers: list[str] | None = None) -> pd.DataFrame:
    """The reference, then every solver at each of its tolerances; the table of points."""
    horizons = HORIZONS["quick" if quick else "full"]
    work.mkdir(parents=True, exist_ok=True)
    print(f"work-precision reference (RODAS4, rtol {REFERENCE_RTOL:g}, {horizons['cs']:g} s)", file=sys.stderr,
          flush=True)
    reference_point = _in_subprocess("reference", REFERENCE_RTOL, fmu_dir, work, horizons["cs"])
    reference = pd.read_csv(work / f"reference_{REFERENCE_RTOL:.0e}.csv")
    rows = []
    for solver in solvers or list(SOLVERS):
        family, description, tolerances, horizon_key = SOLVERS[solver]
        for rtol in tolerances:
            print(f"work-precision {solver} rtol {rtol:g}", file=sys.stderr, flush=True)
            measured = _in_subprocess(solver, rtol, fmu_dir, work, horizons[horizon_key])
            result = pd.read_csv(work / f"{solver}_{rtol:.0e}.csv")
            row = {"solver": solver, "family": family, "description": description, "rtol": rtol, **measured,
                   **{f"error_{k}": v for k, v in errors(result, reference).items()}}
            row["cpu_s_per_simulated_s"] = row["cpu_s"] / row["simulated_s"]
            row["real_time_factor"] = row["simulated_s"] / row["wall_s"]
            row["real_time_factor_cpu"] = row["simulated_s"] / row["cpu_s"] if row["cpu_s"] > 0 else None
            row["meets_accuracy"] = meets_accuracy(row)
            rows.append(row)
    table = pd.DataFrame(rows)
    table.attrs["reference"] = {"solver": "FMU CS RODAS4", "rtol": REFERENCE_RTOL, **reference_point}
    return table


def summary(table: pd.DataFrame) -> dict:
    """The work-precision part of bench.json: the accuracy, the reference, the loosest
    tolerance meeting it per solver and the cost there, and the points."""
    chosen = loosest_meeting_accuracy(table)
    at_accuracy: dict[str, dict[str, float] | None] = {}
    for solver, rtol in chosen.items():
        if rtol is None:
            at_accuracy[solver] = None
            continue
        row = table[(table["solver"] == solver) & (table["rtol"] == rtol)].iloc[0]
        at_accuracy[solver] = {"rtol": rtol, "cpu_s_per_simulated_s": float(row["cpu_s_per_simulated_s"]),
                               "real_time_factor": float(row["real_time_factor"]),
                               **{k: float(row[f"error_{k}"]) for k in ACCURACY}}
    return {"accuracy_needed": ACCURACY, "reference": table.attrs.get("reference"),
            "loosest_rtol_meeting_accuracy": chosen, "at_accuracy": at_accuracy,
            "horizons_s": {s: float(r["simulated_s"].iloc[0]) for s, r in table.groupby("solver", sort=False)},
            "points": table.to_dict("records")}


def figure(table: pd.DataFrame):
    """Log-log: CPU s per simulated s against the largest error, one panel per quantity, the
    accuracy a study needs as a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    labels = {"position_mm": "platform position error (mm)", "orientation_deg": "orientation error (deg)",
              "tension_n": "tension error (N)"}
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8), sharey=True)
    for ax, (key, label) in zip(axes, labels.items()):
        for solver, rows in table.groupby("solver", sort=False):
            rows = rows.sort_values("rtol")
            horizon = rows["simulated_s"].iloc[0]
            ax.loglog(np.maximum(rows[f"error_{key}"], 1e-14), rows["cpu_s_per_simulated_s"], "o-",
                      label=f"{solver} ({horizon:g} s)")
            for row in rows.to_dict("records"):
                ax.annotate(f"{row['rtol']:.0e}", (max(row[f"error_{key}"], 1e-14), row["cpu_s_per_simulated_s"]),
                            fontsize=6, xytext=(3, 3), textcoords="offset points")
        ax.axvline(ACCURACY[key], color="k", ls="--", lw=0.8)
        ax.set_xlabel(f"{label}, max over the run")
        ax.grid(True, which="both", lw=0.3)
    axes[0].set_ylabel("CPU s per simulated s (simulation call)")
    axes[0].legend(fontsize=7)
    fig.suptitle(f"CABLAR Table 4: work against precision (reference: FMU RODAS4 at rtol {REFERENCE_RTOL:g}; "
                 "dashed: the accuracy a study needs)", fontsize=9)
    fig.tight_layout()
    return fig
