"""The CABLAR robot on a trajectory (``cablerobots cablar``): the paper's Figures 7-9.

The preset of :mod:`cablerobots.studies.trajectory` for the robot of the paper: the bundled
CABLAR robot file, the FMU of ``Robots.CABLAR`` (``Robots.CableRobot`` with the same data as
defaults), the Table 4 trajectory by default, and today's conventions: Table 4 and a user CSV
give x relative to the platform's nominal plane, the pulley plane x = 0.4 m, and the results
report x relative to it, the y-z tracking error and the x deviation apart. The trajectory is
turned into feed-forward winch commands in Python (inverse kinematics, a QP tension distribution,
elastic-stretch compensation; see :mod:`cablerobots.robot.winch`) and drives the CABLAR FMU's
inputs ``lCmd[1..8]``:

- ``me``: fmpy's CVode on the Model Exchange FMU with the commands as an input signal;
- ``cs``: the FMU's own Rosenbrock solver (Co-Simulation) with the same input signal;
- ``cosim``: a closed loop: the Co-Simulation FMU stepped at 1 kHz
  (:func:`cablerobots.fmu.co_simulation`), the feed-forward commands corrected each step from
  the measured pose by the PID :class:`~cablerobots.robot.controller.PoseController` (y and z).
"""

from __future__ import annotations

import argparse
import dataclasses
import shutil
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..animation import DEFAULT_SPEED, recorded_variables
from ..errors import InputError, SimulationError, ToolUnavailableError
from ..library import FMUS_HELP, add_backend_argument
from ..robot.controller import PoseController
from ..robot.geometry import NOMINAL_PLANE_X_M
from ..robot.robot_file import cablar
from ..robot.tension_methods import as_tension_method
from ..robot.trajectory import Trajectory
from ..stiffness import NAMES as STIFFNESS_RULES
from ..stiffness import StiffnessRule
from . import trajectory as study
from .parameters import element_count
from .run_figures import CABLAR_PAPER
from .run_interference import FIGURE as INTERFERENCE_FIGURE
from .run_interference import interference_figure, interference_summary, run_interference

CABLAR_MODEL = "CableRobots.Robots.CABLAR"
N_CABLES = 8
MODES = study.MODES
FEEDFORWARD_RATE_HZ = study.FEEDFORWARD_RATE_HZ
OUTPUT_INTERVAL_S = study.OUTPUT_INTERVAL_S
COSIM_STEP_S = study.COSIM_STEP_S
SLACK_TENSION_N = study.SLACK_TENSION_N
POSE = study.POSE
# results.csv's cable columns, in today's order
_QUANTITIES = ("l", "k", "m", "T")
VIDEO_FORMATS = ("gif", "mp4")


@dataclass
class CablarRun:
    """A finished run: the results table and its summary."""

    results: pd.DataFrame
    summary: dict


def cablar_modifiers(nelm: int = 5, rule: StiffnessRule | str = StiffnessRule.paper) -> dict:
    """The export modifiers of the CABLAR FMU for ``nelm`` and ``rule``: only what differs from
    the model's defaults (so the default FMU is ``CableRobots_Robots_CABLAR.fmu``)."""
    rule, nelm = StiffnessRule.of(rule), element_count(nelm)
    modifiers: dict = {}
    if nelm != 5:
        modifiers["nElm"] = nelm
    if rule is not StiffnessRule.paper:
        modifiers["stiffnessRule"] = rule
    return modifiers


def cablar_fmu(nelm: int = 5, rule: StiffnessRule | str = StiffnessRule.paper, fmu_dir: Path | str | None = None,
               backend: str = "auto", library: Path | None = None,
               progress: Callable[[str], None] | None = None) -> Path:
    """The CABLAR FMU for ``nelm`` elements per cable and a stiffness rule, built when needed."""
    from ..export import ensure_fmu
    from ..library import default_library

    return ensure_fmu(library or default_library(), CABLAR_MODEL, fmu_dir, backend=backend,
                      modifiers=cablar_modifiers(nelm, rule), progress=progress)


def load_trajectory(path: Path | str | None) -> Trajectory:
    """Table 4 (70 s) or a user CSV (columns x, y, z [m], optional roll, pitch, yaw [deg], duration_s),
    x relative to the pulley plane."""
    return Trajectory.from_table4() if path is None else Trajectory.from_csv(path)


def _start_values(trajectory: Trajectory) -> dict[str, float]:
    """The start pose (rB_0, rpy_0); every other parameter is the CABLAR model's default (its robot file)."""
    return study.pose_start_values(trajectory)


def study_tolerance(mode: str, rule: StiffnessRule | str) -> float:
    """The relative tolerance of CABLAR's Table 4 runs: the loosest of the work-precision diagram
    (``cablerobots bench --work-precision``, docs/benchmarks.md) whose run stays within the
    accuracy a study needs (0.01 mm, 0.001 deg, 0.01 N of an rtol-1e-10 run over the 70 s).
    CS, paper rule: 3e-6 (8.3e-3 N; 1e-5 gives 0.016 N). ME (CVode): 1e-7 (3.5e-3 N; 1e-6 gives
    0.062 N). CS, series rule: 1e-6 as before, which does NOT meet it (0.49 N from an rtol-1e-8
    run: its cables are 36x stiffer; the tolerance that would was not measured). The 1 kHz loop:
    not measured, the generic default."""
    if mode == "me":
        return 1e-7
    if mode == "cs" and StiffnessRule.of(rule) is StiffnessRule.paper:
        return 3e-6
    return study.STUDY_RELATIVE_TOLERANCE


def run_open_loop(fmu: Path, trajectory: Trajectory, commands, mode: str, progress: bool = True,
                  stop_time: float | None = None, relative_tolerance: float = study.STUDY_RELATIVE_TOLERANCE,
                  start_values: Mapping[str, float] | None = None, record: Sequence[str] = (),
                  cs_solver: str | None = None) -> pd.DataFrame:
    """ME or CS with the feed-forward commands as the input signal (to ``stop_time``, by default
    the end of the trajectory); ``start_values`` are set over the trajectory's start pose (a
    sweep's parameters: E, dAxial, ...); ``record`` names variables to record beside the outputs;
    ``cs_solver`` as in :func:`cablerobots.fmu.simulate`."""
    start = {**_start_values(trajectory), **dict(start_values or {})}
    return study.run_open_loop(fmu, trajectory, commands, mode, start, progress=progress, label="CABLAR",
                               stop_time=stop_time, relative_tolerance=relative_tolerance, record=record,
                               cs_solver=cs_solver)


def run_cosim(fmu: Path, trajectory: Trajectory, commands, progress: bool = True,
              controller: PoseController | None = None, step_s: float = COSIM_STEP_S,
              start_values: Mapping[str, float] | None = None, record: Sequence[str] = ()) -> pd.DataFrame:
    """Closed loop at 1 kHz (:func:`cablerobots.studies.trajectory.run_cosim`) with the y-z
    :class:`PoseController`. ``start_values`` are set over the trajectory's start pose (e.g.
    ``mPlatform``: a payload the feed-forward does not know); ``record`` as in :func:`run_open_loop`."""
    start = {**_start_values(trajectory), **dict(start_values or {})}
    return study.run_cosim(fmu, cablar(), trajectory, commands, start, progress=progress, label="CABLAR",
                           controller=controller or PoseController(), step_s=step_s, record=record)


def results_table(raw: pd.DataFrame, trajectory: Trajectory) -> pd.DataFrame:
    """results.csv: time, desired and simulated pose (x relative to the pulley plane), l, k, m, T."""
    return study.results_table(raw, trajectory, N_CABLES, NOMINAL_PLANE_X_M, _QUANTITIES)


slack_events = study.slack_events


def summarize(results: pd.DataFrame, wall_time_s: float, mode: str, rule: StiffnessRule, nelm: int,
              fmu: Path) -> dict:
    tensions = results[[f"T{i}" for i in range(1, N_CABLES + 1)]].to_numpy()
    pose_err = {n: results[n].to_numpy() - results[f"{n}_des"].to_numpy() for n in POSE}
    duration = float(results["time"].iloc[-1])
    numbers = results.drop(columns=["time"]).to_numpy()
    kl = results[[f"k{i}" for i in range(1, 9)]].to_numpy() * results[[f"l{i}" for i in range(1, 9)]].to_numpy()
    ml = results[[f"m{i}" for i in range(1, 9)]].to_numpy() / results[[f"l{i}" for i in range(1, 9)]].to_numpy()
    return {
        "duration_s": duration,
        "max_abs_x_dev_m": float(np.max(np.abs(pose_err["x"]))),
        "max_abs_yz_tracking_error_m": float(np.max(np.hypot(pose_err["y"], pose_err["z"]))),
        "max_abs_orientation_deg": float(max(np.max(np.abs(pose_err[n])) for n in ("roll", "pitch", "yaw"))),
        "min_tension_N": float(tensions.min()),
        "max_tension_N": float(tensions.max()),
        "slack_events": slack_events(tensions),
        "slack_threshold_N": SLACK_TENSION_N,
        "wall_time_s": wall_time_s,
        "real_time_factor": duration / wall_time_s if wall_time_s > 0 else None,
        "kl_relative_spread": float(np.max(np.ptp(kl, axis=0) / np.mean(kl, axis=0))),
        "m_per_l_relative_spread": float(np.max(np.ptp(ml, axis=0) / np.mean(ml, axis=0))),
        "any_nan": bool(not np.all(np.isfinite(numbers))),
        "mode": mode,
        "stiffness_rule": rule.name,
        "nElm": nelm,
        "x_reference_plane_m": NOMINAL_PLANE_X_M,
        "paper": dataclasses.asdict(CABLAR_PAPER),  # what the paper states of this run, for the report
        "fmu": str(fmu),
    }


def write_figures(results: pd.DataFrame, out: Path, label: str, trajectory: Trajectory | None = None,
                  commands=None, waypoint_label: str = "waypoints") -> list[Path]:
    """The run's figures (:data:`run_figures.FIGURES`) in ``out``: Figures 7-9 beside the paper's
    statements, the tracking error, the tensions against the feed-forward's plan."""
    from . import run_figures as rf

    waypoints = None
    if trajectory is not None:
        positions = trajectory.positions_m - [NOMINAL_PLANE_X_M, 0.0, 0.0]  # as results_table reports x
        waypoints = rf.Waypoints(trajectory.arrival_times_s, positions, waypoint_label)
    plane = f"the pulley plane x = {NOMINAL_PLANE_X_M} m"
    return [
        rf.plot_position(results, out / "fig7_position.png", f"Platform position ({label})", plane, waypoints,
                         CABLAR_PAPER),
        rf.plot_orientation(results, out / "fig8_orientation.png", f"Platform orientation ({label})",
                            CABLAR_PAPER),
        rf.plot_cables(results, out / "fig9_cable_lkm.png", f"Cables 1-4: length, stiffness, mass ({label})"),
        rf.plot_tracking(results, out / "tracking.png", f"Tracking error ({label})"),
        rf.plot_tensions(results, out / "tensions.png", f"Cable tensions ({label})",
                         None if commands is None else commands.time_s,
                         None if commands is None else commands.tensions_n, SLACK_TENSION_N),
    ]


def run(trajectory_file: Path | str | None = None, rule: StiffnessRule | str = StiffnessRule.paper, nelm: int = 5,
        mode: str = "cs",
        out: Path | str = "results/cablar", fmu_dir: Path | str | None = None, backend: str = "auto",
        progress: bool = True, animate: bool = False, speed: float = DEFAULT_SPEED,
        video: str = "gif", tension_method: str = "qp") -> CablarRun:
    """The whole study; writes results.csv, the figures (:data:`FIGURES` and the interference's
    fig_interference.png) and summary.json into ``out``; with ``animate`` also animation.html and
    animation.<video> (played ``speed`` times real time), from the lumped-mass positions recorded
    along the run. The feed-forward's tensions are distributed by ``tension_method``."""
    from ..output import prepare_output_dir, study_outputs, write_csv, write_json

    if mode not in MODES:
        raise InputError(f"unknown mode {mode!r} (choose {', '.join(MODES)})")
    rule = StiffnessRule.of(rule)
    if animate:
        check_animation_options(speed, video)
    nelm = element_count(nelm)
    as_tension_method(tension_method)  # refused before any run
    trajectory = load_trajectory(trajectory_file)
    sample_t = np.linspace(0.0, trajectory.total_duration_s,
                           int(round(trajectory.total_duration_s * FEEDFORWARD_RATE_HZ)) + 1)
    commands = feedforward(trajectory, sample_t, nelm, rule, tension_method)
    out = prepare_output_dir(out)
    fmu = cablar_fmu(nelm, rule, fmu_dir, backend,
                     progress=(lambda s: print(s, file=sys.stderr, flush=True)) if progress else None)
    record = recorded_variables(N_CABLES, nelm)  # the lumped masses: interference, animation
    started = time.perf_counter()
    if mode == "cosim":
        raw = run_cosim(fmu, trajectory, commands, progress, record=record)
    else:
        raw = run_open_loop(fmu, trajectory, commands, mode, progress, record=record,
                            relative_tolerance=study_tolerance(mode, rule))
    wall = time.perf_counter() - started
    results = results_table(raw, trajectory)
    summary = summarize(results, wall, mode, rule, nelm, fmu)
    summary["feedforward_tension_range_N"] = [float(commands.tensions_n.min()), float(commands.tensions_n.max())]
    summary["tension_method"] = tension_method
    if summary["any_nan"]:
        raise SimulationError(f"the CABLAR {mode} run produced NaN values")
    clearances = run_interference(raw, N_CABLES, nelm, cablar().cable.diameter_m)
    summary["interference"] = interference_summary(clearances)
    label = f"CABLAR, {rule.name} stiffness, nElm = {nelm}, {mode}"
    with study_outputs(out) as stage:
        write_csv(results, stage / "results.csv")
        write_figures(results, stage, label, trajectory, commands,
                      "Table 4 waypoints" if trajectory_file is None else "waypoints")
        interference_figure(clearances, f"Cable interference, straight vs sagging ({label})",
                            stage / INTERFERENCE_FIGURE)
        if animate:
            from ..animation import scene_from_recording, write_animation

            scene = scene_from_recording(raw, N_CABLES, nelm, f"CABLAR on {trajectory_name(trajectory_file)}: "
                                                            f"{rule.name} stiffness, nElm = {nelm}, {mode}")
            write_animation(scene, stage, speed, video,
                            description=f"{summary['duration_s']:g} s simulated by the {mode.upper()} FMU.")
        write_json(summary, stage / "summary.json")
    return CablarRun(results, summary)


def trajectory_name(path: Path | str | None) -> str:
    return "the Table 4 trajectory" if path is None else Path(path).name


def check_animation_options(speed: float, video: str) -> None:
    """Refuse a speed-up or a video format the animation cannot use, before the run."""
    if not (np.isfinite(speed) and speed > 0):
        raise InputError(f"animation speed must be a positive factor, got {speed}")
    if video not in VIDEO_FORMATS:
        raise InputError(f"unknown animation video {video!r} (choose {' or '.join(VIDEO_FORMATS)})")
    if video == "mp4" and shutil.which("ffmpeg") is None:
        raise ToolUnavailableError("--video mp4 needs ffmpeg on PATH (apt-get install ffmpeg); "
                                   "--video gif needs nothing more")


def feedforward(trajectory: Trajectory, sample_t: np.ndarray, nelm: int, rule: StiffnessRule | str,
                tension_method: str = "qp"):
    """Feed-forward winch commands for CABLAR's cables (its robot file, the defaults of the FMU) along
    ``trajectory``, the tensions distributed by ``tension_method``."""
    return study.feedforward(cablar(), trajectory, nelm, rule, sample_t, tension_method=tension_method)


def format_summary(summary: dict) -> str:
    s = summary
    return "\n".join([
        f"CABLAR {s['mode']} ({s['stiffness_rule']} stiffness, nElm = {s['nElm']}): {s['duration_s']:.1f} s simulated "
        f"in {s['wall_time_s']:.1f} s (real-time factor {s['real_time_factor']:.2f})",
        f"  max |x deviation| {s['max_abs_x_dev_m'] * 100:.3f} cm, max |yz error| "
        f"{s['max_abs_yz_tracking_error_m'] * 100:.3f} cm, max |orientation| {s['max_abs_orientation_deg']:.3f} deg",
        f"  tensions {s['min_tension_N']:.2f} .. {s['max_tension_N']:.2f} N, slack events {s['slack_events']}; "
        f"k*l and m/l constant to {max(s['kl_relative_spread'], s['m_per_l_relative_spread']):.1e}",
    ])


def _command(args: argparse.Namespace) -> int:
    from .run_figures import FIGURES

    run_result = run(args.trajectory, args.stiffness, args.nelm, args.mode, args.out, args.fmus, args.backend,
                     animate=args.animate, speed=args.speed, video=args.video, tension_method=args.tension_method)
    print(format_summary(run_result.summary))
    written = ["results.csv", *FIGURES, INTERFERENCE_FIGURE, "summary.json"]
    if args.animate:
        written += ["animation.html", f"animation.{args.video}"]
    print(f"wrote {Path(args.out) / written[0]}, " + ", ".join(written[1:]))
    return 0


def add_animation_arguments(p: argparse.ArgumentParser) -> None:
    """--animate, --speed, --video: the options of every trajectory study."""
    p.add_argument("--animate", action="store_true",
                   help="also write animation.html (interactive 3-D) and a video of the run")
    p.add_argument("--speed", type=float, default=DEFAULT_SPEED,
                   help=f"how many times real time the animation plays (default {DEFAULT_SPEED:g})")
    p.add_argument("--video", default="gif", choices=VIDEO_FORMATS,
                   help="the animation's video: gif (default) or mp4 (needs ffmpeg)")


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("cablar", help="the CABLAR robot on the Table 4 trajectory (Figures 7-9)")
    p.add_argument("--trajectory", help="CSV with columns x,y,z [m], optional roll,pitch,yaw [deg], duration_s")
    p.add_argument("--stiffness", default=StiffnessRule.paper.name, choices=STIFFNESS_RULES,
                   help="element stiffness rule (CableRobots.Types.StiffnessRule)")
    p.add_argument("--nelm", type=int, default=5, help="elements per cable (default 5)")
    p.add_argument("--mode", default="cs", choices=MODES, help="me, cs or cosim (closed loop at 1 kHz)")
    study.add_tension_method_argument(p)
    p.add_argument("--out", default="results/cablar", help="output directory")
    p.add_argument("--fmus", help=FMUS_HELP)
    add_backend_argument(p)
    add_animation_arguments(p)
    p.set_defaults(func=_command)
