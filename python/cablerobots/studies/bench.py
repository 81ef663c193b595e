"""Benchmarks (``cablerobots bench``): speed and memory, side by side in one run.

Every case runs in a fresh Python process (so its peak resident memory is its own) and is
repeated; the table reports the median wall time, the peak RSS and the ratios within each
group (Model Exchange with fmpy's CVode against the FMU's own Co-Simulation solver, and the
stages of an export).
"""

from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd

from ..library import FMUS_HELP, resolve_fmu_dir

# name -> (group, description)
CASES = {
    "export_sag": ("export", "export SagTest (builtin backend, forced rebuild)"),
    "export_cablar": ("export", "export Robots.CABLAR, 253 states (forced rebuild)"),
    "sag_me": ("sag test, 10 s", "SagTest, Model Exchange (fmpy CVode)"),
    "sag_cs": ("sag test, 10 s", "SagTest, Co-Simulation (FMU Rosenbrock)"),
    "hold_me": ("CABLAR hold, 2 s", "CABLARHold, Model Exchange (fmpy CVode)"),
    "hold_cs": ("CABLAR hold, 2 s", "CABLARHold, Co-Simulation (FMU Rosenbrock)"),
    "cosim_1khz": ("CABLAR closed loop, 1 s", "CABLAR 1 kHz closed loop through FMU2Slave"),
}


def _case(name: str, fmu_dir: Path, work: Path) -> dict:
    """Runs one case in this process; returns its measurements."""
    from ..export import export_fmu_report
    from ..fmu import simulate
    from ..library import default_library
    from .cablar import cablar_fmu

    library = default_library()
    started = time.perf_counter()
    extra: dict = {}
    if name.startswith("export_"):
        model = "CableRobots.Examples.SagTest" if name == "export_sag" else "CableRobots.Robots.CABLAR"
        report = export_fmu_report(library, model, work, backend="builtin")
        extra = {f"stage_{k.split(' ')[0]}_s": v for k, v in report.timings.items()}
        extra["c_bytes"] = report.c_bytes
    elif name.startswith(("sag_", "hold_")):
        from ..export import ensure_fmu

        model = "CableRobots.Examples.SagTest" if name.startswith("sag") else "CableRobots.Examples.CABLARHold"
        fmu = ensure_fmu(library, model, fmu_dir)
        started = time.perf_counter()
        simulate(fmu, name.split("_")[1], relative_tolerance=1e-6)
    elif name == "cosim_1khz":
        from ..robot.trajectory import Trajectory, Waypoint
        from .cablar import feedforward, run_cosim

        fmu = cablar_fmu(fmu_dir=fmu_dir)
        trajectory = Trajectory([Waypoint((0.4, -2.5, 1.36)), Waypoint((0.4, -2.45, 1.38), duration_s=0.5)],
                                dwell_s=0.25)
        t = np.linspace(0, trajectory.total_duration_s, 101)
        commands = feedforward(fmu, trajectory, t, 5, "paper")
        started = time.perf_counter()
        run_cosim(fmu, trajectory, commands, progress=False)
        extra["simulated_s"] = trajectory.total_duration_s
    else:
        raise ValueError(name)
    wall = time.perf_counter() - started
    return {"wall_s": wall, "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, **extra}


def _in_subprocess(name: str, fmu_dir: Path, work: Path) -> dict:
    code = ("import json, sys; from pathlib import Path; from cablerobots.studies.bench import _case; "
            f"print(json.dumps(_case({name!r}, Path({str(fmu_dir)!r}), Path({str(work)!r}))))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    if done.returncode != 0:
        lines = [ln for ln in done.stderr.strip().splitlines() if ln.strip()]
        raise RuntimeError(f"benchmark {name} failed: {lines[-1] if lines else 'no output'}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def run(out: Path | str = "results/bench", fmu_dir: Path | str | None = None, repeat: int = 3,
        cases: list[str] | None = None) -> pd.DataFrame:
    from ..errors import InputError
    from ..output import prepare_output_dir, save_figure, write_csv, write_json

    if repeat < 1:
        raise InputError(f"--repeat must be at least 1, got {repeat}")
    out, fmu_dir = prepare_output_dir(out), resolve_fmu_dir(fmu_dir)
    work = out / "work"
    rows = []
    for name in cases or list(CASES):
        group, description = CASES[name]
        times = (1 if name.startswith("export_") else repeat)
        measured = []
        for k in range(times):
            print(f"{name} ({k + 1}/{times})", file=sys.stderr, flush=True)
            measured.append(_in_subprocess(name, fmu_dir, work))
        walls = [m["wall_s"] for m in measured]
        row = {"case": name, "group": group, "description": description, "repeats": times,
               "median_wall_s": statistics.median(walls), "min_wall_s": min(walls),
               "peak_rss_mb": max(m["peak_rss_mb"] for m in measured)}
        row.update({k: v for k, v in measured[-1].items() if k not in ("wall_s", "peak_rss_mb")})
        rows.append(row)
    table = pd.DataFrame(rows)
    fastest = table.groupby("group")["median_wall_s"].transform("min")
    table["ratio_to_fastest_in_group"] = table["median_wall_s"] / fastest
    if "simulated_s" in table:
        table["real_time_factor"] = table["simulated_s"] / table["median_wall_s"]
    write_csv(table, out / "bench.csv")
    write_json({"cases": table.to_dict("records")}, out / "bench.json")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 0.5 * len(table) + 1.5))
    ax.barh(table["case"], table["median_wall_s"], color="tab:blue")
    for y, (wall, ratio) in enumerate(zip(table["median_wall_s"], table["ratio_to_fastest_in_group"])):
        ax.text(wall, y, f" {wall:.2f} s (x{ratio:.1f})", va="center", fontsize=8)
    ax.set_xscale("log")
    ax.invert_yaxis()
    ax.set_xlabel("median wall time (s), ratio to the fastest of its group")
    save_figure(fig, out / "bench.png")
    return table


def _command(args: argparse.Namespace) -> int:
    table = run(args.out, args.fmus, args.repeat, args.case)
    with pd.option_context("display.width", 160, "display.max_columns", 12):
        print(table[["case", "group", "median_wall_s", "ratio_to_fastest_in_group", "peak_rss_mb"]]
              .to_string(index=False, float_format=lambda v: f"{v:.3g}"))
    print(f"wrote {Path(args.out) / 'bench.csv'}, bench.json, bench.png")
    return 0


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("bench", help="benchmarks: export stages, ME vs CS, the 1 kHz closed loop")
    p.add_argument("--out", default="results/bench")
    p.add_argument("--fmus", help=FMUS_HELP)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--case", action="append", choices=list(CASES), help="only this case (repeatable)")
    p.set_defaults(func=_command)
