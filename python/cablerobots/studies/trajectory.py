"""Any cable robot on a trajectory (``cablerobots trajectory --robot NAME|FILE``).

The robot is a robot file (:mod:`cablerobots.robot.robot_file`) or a bundled robot; the
trajectory a CSV of waypoints in the robot file's world frame (columns x, y, z in m, optional
roll, pitch, yaw in degrees and duration_s; :mod:`cablerobots.robot.trajectory`), by default the
bundled robot's example. As ``cablerobots cablar`` does for CABLAR, the waypoints are joined by
rest-to-rest quintic moves, turned into feed-forward winch commands (inverse kinematics, a QP
tension distribution within the robot's bounds with the inertial wrench, elastic-stretch
compensation; :mod:`cablerobots.robot.winch`), and drive the FMU of ``Robots.CableRobot`` built
for the robot's cable count (``nCables``, with ``nElm`` and the stiffness rule the only export
modifiers): every other number of the robot file is set as a parameter of that FMU when it is
instantiated, so robots with the same cable count share one FMU.

- ``me``: fmpy's CVode on the Model Exchange FMU; ``cs``: the FMU's own Rosenbrock solver;
- ``cosim``: the Co-Simulation FMU stepped at 1 kHz with the feed-forward commands corrected from
  the measured position by :class:`~cablerobots.robot.controller.PoseController` (x, y, z fed back).

Writes ``results.csv`` (time, desired and simulated pose, T1..Tn, l1..ln, k1..kn, m1..mn),
``fig_position.png``, ``fig_orientation.png``, ``fig_tensions.png``, ``fig_lengths.png``,
``fig_interference.png`` (the closest approaches of the cables, straight and sagging,
:mod:`cablerobots.studies.run_interference`), ``robot.toml`` (the robot file that ran) and
``summary.json``. ``--tension-method`` chooses the feed-forward's tension distribution.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from ..animation import recorded_variables
from ..errors import InputError, SimulationError
from ..library import FMUS_HELP, add_backend_argument
from ..robot.cable_robot import CableRobot
from ..robot.controller import PoseController
from ..robot.kinematics import inverse_kinematics_many
from ..robot.robot_file import bundled_trajectory, parse_robot, robot_text
from ..robot.tension_methods import TENSION_METHODS, as_tension_method
from ..robot.trajectory import Trajectory
from ..stiffness import NAMES as STIFFNESS_RULES
from ..stiffness import StiffnessRule
from .parameters import element_count
from .run_interference import FIGURE as INTERFERENCE_FIGURE
from .run_interference import interference_figure, interference_summary, run_interference

ROBOT_MODEL = "CableRobots.Robots.CableRobot"
MODES = ("me", "cs", "cosim")
FEEDFORWARD_RATE_HZ = 100.0
OUTPUT_INTERVAL_S = 0.01
#: The relative tolerance of a robot's runs where nothing tighter or looser was measured (the
#: robot files' robots, the 1 kHz loop); CABLAR's open-loop runs take theirs from the
#: work-precision diagram (:func:`cablerobots.studies.cablar.study_tolerance`).
STUDY_RELATIVE_TOLERANCE = 1e-6
COSIM_STEP_S = 1e-3
SLACK_TENSION_N = 0.5  # a cable below this tension counts as slack
POSE = ("x", "y", "z", "roll", "pitch", "yaw")
#: How far above the tension floor the study's feed-forward distributes, as a fraction of the floor.
#: Length control sets a stiff robot's internal tension only roughly: with the floor itself, the
#: CableRobot Simulator's cables at 1000 N ran at 966 N (0.05 mm of length is 34 N there). A margin
#: of the bound range instead (650 N there) raised every tension with it, past the ceiling.
FLOOR_MARGIN = 0.05
#: The axes the closed loop feeds back: the position (the attitude modes are weakly damped).
COSIM_AXES = (1.0, 1.0, 1.0, 0.0, 0.0, 0.0)


@dataclass
class TrajectoryRun:
    """A finished run: the results table and its summary."""

    results: pd.DataFrame
    summary: dict


# --------------------------------------------------------------------------------------
# the FMU of a robot
# --------------------------------------------------------------------------------------
def robot_modifiers(n_cables: int, nelm: int = 5, rule: StiffnessRule | str = StiffnessRule.paper) -> dict:
    """The export modifiers of the FMU of a robot of ``n_cables`` cables: nCables always, nElm and
    the rule where they differ from the model's defaults (5, paper)."""
    rule, nelm = StiffnessRule.of(rule), element_count(nelm)
    modifiers: dict = {"nCables": int(n_cables)}
    if nelm != 5:
        modifiers["nElm"] = nelm
    if rule is not StiffnessRule.paper:
        modifiers["stiffnessRule"] = rule
    return modifiers


def robot_fmu(n_cables: int, nelm: int = 5, rule: StiffnessRule | str = StiffnessRule.paper,
              fmu_dir: Path | str | None = None, backend: str = "auto", library: Path | None = None,
              progress: Callable[[str], None] | None = None) -> Path:
    """The ``Robots.CableRobot`` FMU for ``n_cables`` cables, built when needed."""
    from ..export import ensure_fmu
    from ..library import default_library

    return ensure_fmu(library or default_library(), ROBOT_MODEL, fmu_dir, backend=backend,
                      modifiers=robot_modifiers(n_cables, nelm, rule), progress=progress)


def _indexed(name: str, values: np.ndarray) -> dict[str, float]:
    """``name[i]`` / ``name[i,j]`` -> value, 1-based, as the FMU names array elements."""
    values = np.asarray(values, dtype=float)
    if values.ndim == 1:
        return {f"{name}[{i + 1}]": float(v) for i, v in enumerate(values)}
    return {f"{name}[{i + 1},{j + 1}]": float(values[i, j]) for i in range(values.shape[0])
            for j in range(values.shape[1])}


def pose_start_values(trajectory: Trajectory) -> dict[str, float]:
    """The start pose of a run (rB_0, rpy_0): the trajectory's first point."""
    start = trajectory.sample(np.array([0.0]))
    values = {f"rB_0[{i + 1}]": float(start.position_m[0, i]) for i in range(3)}
    values.update({f"rpy_0[{i + 1}]": float(np.degrees(start.rpy_rad[0, i])) for i in range(3)})
    return values


def robot_start_values(robot: CableRobot, trajectory: Trajectory, start_tensions_n: np.ndarray) -> dict[str, float]:
    """Every parameter of ``Robots.CableRobot`` that a robot file sets, the start pose, and the tensions
    T0 the default winch commands hold there."""
    cable = robot.cable
    values = {**_indexed("bB", robot.anchors_m), **_indexed("pP", robot.attachments_m),
              "mPlatform": robot.mass_kg, **_indexed("IPlatform", robot.inertia_kg_m2),
              **_indexed("rCM", robot.centre_of_mass_m), **_indexed("mSpec", cable.m_spec_kg_m),
              **_indexed("diam", cable.diameter_m), **_indexed("E", cable.youngs_modulus_pa),
              **_indexed("dAxial", cable.d_axial_n_s_m), **_indexed("cRot", cable.c_rot_n_m_rad),
              **_indexed("dRot", cable.d_rot_n_m_s_rad), **_indexed("T0", start_tensions_n)}
    values.update(pose_start_values(trajectory))
    return values


def output_names(n_cables: int) -> list[str]:
    names = [f"r[{i}]" for i in (1, 2, 3)] + [f"rpy[{i}]" for i in (1, 2, 3)]
    for quantity in ("l", "k", "m", "T"):
        names += [f"{quantity}[{i}]" for i in range(1, n_cables + 1)]
    return names


# --------------------------------------------------------------------------------------
# running it
# --------------------------------------------------------------------------------------
def feedforward(robot: CableRobot, trajectory: Trajectory, nelm: int, rule: StiffnessRule | str,
                sample_t: np.ndarray | None = None, floor_margin_n: float = 0.0, tension_method: str = "qp"):
    """Feed-forward winch commands for the robot's cables along ``trajectory`` (at 100 Hz by default),
    the tensions distributed in [min + floor_margin_n, max] by ``tension_method``
    (:data:`cablerobots.robot.tension_methods.TENSION_METHODS`)."""
    from ..robot.winch import feedforward_commands

    if sample_t is None:
        sample_t = np.linspace(0.0, trajectory.total_duration_s,
                               int(round(trajectory.total_duration_s * FEEDFORWARD_RATE_HZ)) + 1)
    return feedforward_commands(trajectory, sample_t, robot, nelm=nelm, rule=rule,
                                t_min_n=robot.tension_min_n + floor_margin_n, method=tension_method)


def study_feedforward(robot: CableRobot, trajectory: Trajectory, nelm: int, rule: StiffnessRule,
                      tension_method: str = "qp"):
    """The commands of a run and the floor they were distributed above: (1 + FLOOR_MARGIN) times the
    robot's floor where every pose allows it, else the floor itself (the bounds decide what is
    reachable; the margin only keeps the simulated tensions off the floor)."""
    as_tension_method(tension_method)  # refused before any run
    margin = FLOOR_MARGIN * robot.tension_min_n
    try:
        return (feedforward(robot, trajectory, nelm, rule, floor_margin_n=margin, tension_method=tension_method),
                robot.tension_min_n + margin)
    except InputError:
        return feedforward(robot, trajectory, nelm, rule, tension_method=tension_method), robot.tension_min_n


def progress_bar(total_s: float, label: str):
    from tqdm import tqdm

    bar = tqdm(total=round(total_s, 3), desc=label, unit="s sim", file=sys.stderr,
               bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.0f} s [{elapsed}<{remaining}]")
    state = {"last": 0.0}

    def update(t: float) -> None:
        if t - state["last"] >= 0.1 or t >= total_s:
            state["last"] = t
            bar.n = round(min(t, total_s), 3)  # set, not add: no rounding drift past the total
            bar.refresh()

    return bar, update


def run_open_loop(fmu: Path, trajectory: Trajectory, commands, mode: str, start_values: Mapping[str, float],
                  *, progress: bool = True, label: str = "robot", stop_time: float | None = None,
                  relative_tolerance: float = STUDY_RELATIVE_TOLERANCE, record: Sequence[str] = (),
                  cs_solver: str | None = None) -> pd.DataFrame:
    """ME or CS with the feed-forward commands as the input signal (to ``stop_time``, by default
    the end of the trajectory); ``record`` names variables to record beside the outputs (the
    animation's lumped masses); ``cs_solver`` as in :func:`cablerobots.fmu.simulate`."""
    from ..fmu.inputs import input_signal  # fmpy is heavy (~0.4 s) and the CLI imports every study
    from ..fmu.simulation import simulate

    n = commands.commanded_lengths_m.shape[1]
    rates = np.gradient(commands.commanded_lengths_m, commands.time_s, axis=0)
    columns = {f"lCmd[{i + 1}]": commands.commanded_lengths_m[:, i] for i in range(n)}
    columns.update({f"lCmdRate[{i + 1}]": rates[:, i] for i in range(n)})
    signal = input_signal(commands.time_s, columns)
    stop = trajectory.total_duration_s if stop_time is None else stop_time
    bar, update = progress_bar(stop, f"{label} {mode}") if progress else (None, None)
    try:
        return simulate(fmu, mode, stop_time=stop, start_values=dict(start_values), inputs=signal,
                        outputs=output_names(n) + list(record), output_interval=OUTPUT_INTERVAL_S,
                        relative_tolerance=relative_tolerance, progress=update, cs_solver=cs_solver,
                        jacobian=None)  # ME: the FMU's dense Jacobian where exported
    finally:
        if bar is not None:
            bar.close()


def run_cosim(fmu: Path, robot: CableRobot, trajectory: Trajectory, commands, start_values: Mapping[str, float],
              *, progress: bool = True, label: str = "robot", controller: PoseController | None = None,
              step_s: float = COSIM_STEP_S, record: Sequence[str] = ()) -> pd.DataFrame:
    """Closed loop at 1 kHz: the Co-Simulation FMU stepped by :func:`cablerobots.fmu.co_simulation`,
    the feed-forward commands corrected by ``controller`` from the pose and the velocity of the platform
    frame's origin measured after each step (default: x, y, z fed back); ``record`` as in
    :func:`run_open_loop`."""
    from ..fmu.stepper import co_simulation  # fmpy is heavy (~0.4 s) and the CLI imports every study

    controller = controller or PoseController(axes=COSIM_AXES)
    n = robot.n_cables
    outputs = output_names(n) + list(record)
    length_inputs = [f"lCmd[{i + 1}]" for i in range(n)]
    stop = trajectory.total_duration_s
    n_steps = int(round(stop / step_s))
    record_every = max(1, int(round(OUTPUT_INTERVAL_S / step_s)))
    times = np.arange(n_steps + 1) * step_s
    desired = trajectory.sample(times)
    # the structure matrices of the desired poses, all at once (per step it cost ~0.3 ms)
    structure_matrices = inverse_kinematics_many(desired.position_m, desired.rpy_rad, robot).structure_matrix
    feedforward_lengths = np.column_stack([np.interp(times, commands.time_s, commands.commanded_lengths_m[:, i])
                                           for i in range(n)])
    start_values = {**dict(start_values), **dict(zip(length_inputs, feedforward_lengths[0].tolist()))}
    rows = []
    bar, update = progress_bar(stop, f"{label} cosim") if progress else (None, None)
    try:
        with co_simulation(fmu, stop_time=stop, start_values=start_values,
                           relative_tolerance=STUDY_RELATIVE_TOLERANCE) as loop:
            recorded, pose, velocity = (loop.reals(outputs), loop.reals(outputs[:6]),
                                        loop.reals([f"v[{i}]" for i in (1, 2, 3)]))
            lengths, length_rates = loop.inputs(length_inputs), loop.inputs([f"lCmdRate[{i + 1}]" for i in range(n)])
            previous = feedforward_lengths[0]
            rows.append([0.0] + list(recorded.get()))
            for k in range(n_steps):
                measured = pose.get()
                measured[3:] = np.radians(measured[3:])
                target = np.concatenate([desired.position_m[k], desired.rpy_rad[k]])
                rate_error = np.concatenate([desired.velocity_m_s[k] - velocity.get(), np.zeros(3)])
                command = feedforward_lengths[k + 1] + controller.correction(structure_matrices[k], target - measured,
                                                                             rate_error, step_s)
                lengths.set(command)
                length_rates.set((command - previous) / step_s)  # the winch speed over this step
                previous = command
                loop.step(times[k], step_s)
                if (k + 1) % record_every == 0:
                    rows.append([times[k + 1]] + list(recorded.get()))
                    if update is not None:
                        update(times[k + 1])
    finally:
        if bar is not None:
            bar.close()
    return pd.DataFrame(rows, columns=["time"] + outputs)


# --------------------------------------------------------------------------------------
# results
# --------------------------------------------------------------------------------------
def results_table(raw: pd.DataFrame, trajectory: Trajectory, n_cables: int, x_offset_m: float = 0.0,
                  quantities: tuple[str, ...] = ("T", "l", "k", "m")) -> pd.DataFrame:
    """time, desired and simulated pose (x less ``x_offset_m``), then the ``quantities`` of every cable."""
    t = raw["time"].to_numpy()
    desired = trajectory.sample(t)
    table = {"time": t}
    des = np.column_stack([desired.position_m, np.degrees(desired.rpy_rad)])
    des[:, 0] -= x_offset_m
    sim = np.column_stack([raw[f"r[{i}]"] for i in (1, 2, 3)] + [raw[f"rpy[{i}]"] for i in (1, 2, 3)])
    sim[:, 0] -= x_offset_m
    for j, name in enumerate(POSE):
        table[f"{name}_des"] = des[:, j]
    for j, name in enumerate(POSE):
        table[name] = sim[:, j]
    for quantity in quantities:
        for i in range(1, n_cables + 1):
            table[f"{quantity}{i}"] = raw[f"{quantity}[{i}]"].to_numpy()
    return pd.DataFrame(table)


def slack_events(tensions: np.ndarray, threshold: float = SLACK_TENSION_N) -> int:
    """How many times any cable's tension falls below ``threshold`` from above."""
    below = tensions < threshold
    return int(np.sum(below[1:] & ~below[:-1]))


def cable_columns(results: pd.DataFrame, quantity: str) -> np.ndarray:
    """The (time, cable) array of one per-cable quantity (T, l, k, m) of a results table."""
    n = sum(1 for c in results.columns if c[0] == quantity and c[1:].isdigit())
    return results[[f"{quantity}{i}" for i in range(1, n + 1)]].to_numpy()


def summarize(results: pd.DataFrame, robot: CableRobot, wall_time_s: float, mode: str, rule: StiffnessRule,
              nelm: int, fmu: Path) -> dict:
    tensions = cable_columns(results, "T")
    position_error = np.linalg.norm(results[["x", "y", "z"]].to_numpy()
                                    - results[["x_des", "y_des", "z_des"]].to_numpy(), axis=1)
    orientation_error = np.abs(results[["roll", "pitch", "yaw"]].to_numpy()
                               - results[["roll_des", "pitch_des", "yaw_des"]].to_numpy())
    duration = float(results["time"].iloc[-1])
    numbers = results.drop(columns=["time"]).to_numpy()
    low, high = robot.tension_min_n, robot.tension_max_n
    return {
        "robot": robot.name,
        "nCables": robot.n_cables,
        "duration_s": duration,
        "max_abs_position_error_m": float(np.max(position_error)),
        "rms_position_error_m": float(np.sqrt(np.mean(position_error**2))),
        "max_abs_orientation_error_deg": float(np.max(orientation_error)),
        "min_tension_N": float(tensions.min()),
        "max_tension_N": float(tensions.max()),
        "tension_bounds_N": [low, high],
        "tensions_within_bounds": bool(tensions.min() >= low and tensions.max() <= high),
        "slack_events": slack_events(tensions),
        "slack_threshold_N": SLACK_TENSION_N,
        "wall_time_s": wall_time_s,
        "real_time_factor": duration / wall_time_s if wall_time_s > 0 else None,
        "any_nan": bool(not np.all(np.isfinite(numbers))),
        "mode": mode,
        "stiffness_rule": rule.name,
        "nElm": nelm,
        "fmu": str(fmu),
    }


def pose_figure(results: pd.DataFrame, names: tuple[str, ...], unit: str, title: str, path: Path,
                label: Callable[[str], str] = str) -> Path:
    """Desired (dashed) and simulated (red) pose components, one panel each."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..output import save_figure

    fig, axes = plt.subplots(len(names), 1, figsize=(9, 2.4 * len(names)), sharex=True)
    for ax, name in zip(axes, names):
        ax.plot(results["time"], results[f"{name}_des"], "k--", lw=1, label="desired")
        ax.plot(results["time"], results[name], color="tab:red", lw=1, label="simulated")
        ax.set_ylabel(f"{label(name)} ({unit})")
        ax.grid(alpha=0.3)
    axes[0].set_title(title)
    axes[0].legend(loc="upper right", fontsize=8)
    axes[-1].set_xlabel("time (s)")
    return save_figure(fig, path)


def cable_figure(results: pd.DataFrame, quantity: str, ylabel: str, title: str, path: Path,
                 bounds: tuple[float, float] | None = None) -> Path:
    """One line per cable of a per-cable quantity, with the tension bounds dotted."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..output import save_figure

    values = cable_columns(results, quantity)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    for i in range(values.shape[1]):
        ax.plot(results["time"], values[:, i], lw=1, label=f"{quantity}{i + 1}")
    if bounds is not None:
        for bound in bounds:
            ax.axhline(bound, color="k", ls=":", lw=1)
    ax.set_xlabel("time (s)")
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend(ncol=min(values.shape[1], 6), fontsize=7, loc="best")
    return save_figure(fig, path)


# --------------------------------------------------------------------------------------
# the study
# --------------------------------------------------------------------------------------
def load_robot_and_trajectory(robot_arg: str | Path,
                              trajectory_file: Path | str | None) -> tuple[CableRobot, str, Trajectory]:
    """The robot (checked), its file's text and the trajectory: the given CSV, else the bundled
    robot's example."""
    text, where = robot_text(robot_arg)
    robot = parse_robot(text, where)
    if trajectory_file is None:
        example = bundled_trajectory(str(robot_arg)) if where.startswith("robot ") else None
        if example is None:
            raise InputError(f"{where} has no example trajectory: give one with --trajectory FILE.csv "
                             "(columns x, y, z in m, optional roll, pitch, yaw in deg, duration_s)")
        trajectory_file = example
    return robot, text, Trajectory.from_csv(trajectory_file, x_offset_m=0.0)


def run(robot: str | Path, trajectory_file: Path | str | None = None, mode: str = "cs", nelm: int | None = None,
        rule: StiffnessRule | str | None = None, out: Path | str = "results/trajectory",
        fmu_dir: Path | str | None = None, backend: str = "auto", progress: bool = True,
        tension_method: str = "qp") -> TrajectoryRun:
    """The whole study (module docstring); ``nelm`` and ``rule`` default to the robot file's, the
    feed-forward's tensions are distributed by ``tension_method``."""
    from ..output import prepare_output_dir, study_outputs, write_csv, write_json

    if mode not in MODES:
        raise InputError(f"unknown mode {mode!r} (choose {', '.join(MODES)})")
    # everything that can be wrong with the input is found before anything is written
    the_robot, text, trajectory = load_robot_and_trajectory(robot, trajectory_file)
    rule = StiffnessRule.of(the_robot.cable.stiffness_rule if rule is None else rule)
    nelm = element_count(the_robot.cable.n_elm if nelm is None else nelm)
    commands, floor = study_feedforward(the_robot, trajectory, nelm, rule, tension_method)
    out = prepare_output_dir(out)
    say = (lambda s: print(s, file=sys.stderr, flush=True)) if progress else None
    fmu = robot_fmu(the_robot.n_cables, nelm, rule, fmu_dir, backend, progress=say)
    start = robot_start_values(the_robot, trajectory, commands.tensions_n[0])
    record = recorded_variables(the_robot.n_cables, nelm)  # the lumped masses, for the interference
    started = time.perf_counter()
    if mode == "cosim":
        raw = run_cosim(fmu, the_robot, trajectory, commands, start, progress=progress, label=the_robot.name,
                        record=record)
    else:
        raw = run_open_loop(fmu, trajectory, commands, mode, start, progress=progress, label=the_robot.name,
                            record=record)
    wall = time.perf_counter() - started
    results = results_table(raw, trajectory, the_robot.n_cables)
    summary = summarize(results, the_robot, wall, mode, rule, nelm, fmu)
    summary["feedforward_tension_range_N"] = [float(commands.tensions_n.min()), float(commands.tensions_n.max())]
    summary["feedforward_floor_N"] = floor
    summary["tension_method"] = tension_method
    if summary["any_nan"]:
        raise SimulationError(f"the {the_robot.name} {mode} run produced NaN values")
    clearances = run_interference(raw, the_robot.n_cables, nelm, the_robot.cable.diameter_m)
    summary["interference"] = interference_summary(clearances)
    label = f"{the_robot.name}, {rule.name} stiffness, nElm = {nelm}, {mode}"
    with study_outputs(out) as stage:
        write_csv(results, stage / "results.csv")
        pose_figure(results, ("x", "y", "z"), "m", f"Platform position: desired vs simulated ({label})",
                    stage / "fig_position.png")
        pose_figure(results, ("roll", "pitch", "yaw"), "deg", f"Platform orientation ({label})",
                    stage / "fig_orientation.png")
        cable_figure(results, "T", "tension (N)", f"Cable tensions and their bounds ({label})",
                     stage / "fig_tensions.png", (the_robot.tension_min_n, the_robot.tension_max_n))
        cable_figure(results, "l", "unstretched length (m)", f"Cable lengths ({label})", stage / "fig_lengths.png")
        interference_figure(clearances, f"Cable interference, straight vs sagging ({label})",
                            stage / INTERFERENCE_FIGURE)
        (stage / "robot.toml").write_text(text, encoding="utf-8")
        write_json(summary, stage / "summary.json")
    return TrajectoryRun(results, summary)


def format_summary(summary: dict) -> str:
    s = summary
    return "\n".join([
        f"{s['robot']} ({s['nCables']} cables) {s['mode']} ({s['stiffness_rule']} stiffness, nElm = {s['nElm']}): "
        f"{s['duration_s']:.1f} s simulated in {s['wall_time_s']:.1f} s (real-time factor {s['real_time_factor']:.2f})",
        f"  max position error {s['max_abs_position_error_m'] * 1e3:.2f} mm, max orientation error "
        f"{s['max_abs_orientation_error_deg']:.3f} deg",
        f"  tensions {s['min_tension_N']:.2f} .. {s['max_tension_N']:.2f} N (bounds {s['tension_bounds_N'][0]:g} .. "
        f"{s['tension_bounds_N'][1]:g} N), slack events {s['slack_events']}",
    ])


def _command(args: argparse.Namespace) -> int:
    run_result = run(args.robot, args.trajectory, args.mode, args.nelm, args.stiffness, args.out, args.fmus,
                     args.backend, tension_method=args.tension_method)
    print(format_summary(run_result.summary))
    print(f"wrote {Path(args.out) / 'results.csv'}, fig_position.png, fig_orientation.png, fig_tensions.png, "
          f"fig_lengths.png, {INTERFERENCE_FIGURE}, robot.toml, summary.json")
    return 0


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("trajectory", help="any cable robot (a robot file or a bundled robot) on a trajectory")
    p.add_argument("--robot", required=True,
                   help="a bundled robot's name (cablerobots robot list) or a robot file (TOML)")
    p.add_argument("--trajectory", help="CSV with columns x,y,z [m], optional roll,pitch,yaw [deg], duration_s, "
                   "in the robot file's world frame (default: the bundled robot's example)")
    p.add_argument("--mode", default="cs", choices=MODES, help="me, cs or cosim (closed loop at 1 kHz)")
    p.add_argument("--nelm", type=int, help="elements per cable (default: the robot file's [cable] nElm)")
    p.add_argument("--stiffness", choices=STIFFNESS_RULES,
                   help="element stiffness rule (default: the robot file's [cable] stiffnessRule)")
    add_tension_method_argument(p)
    p.add_argument("--out", default="results/trajectory", help="output directory")
    p.add_argument("--fmus", help=FMUS_HELP)
    add_backend_argument(p)
    p.set_defaults(func=_command)


def add_tension_method_argument(p: argparse.ArgumentParser, default: str = "qp") -> None:
    """--tension-method of the feed-forward (and the workspace's tensions). Any text is taken here
    so that an unknown name is bad input of the study (exit 3, naming the known methods)."""
    p.add_argument("--tension-method", default=default, metavar="METHOD",
                   help=f"tension distribution: {', '.join(TENSION_METHODS)} (default {default})")
