"""The workspace of a cable robot on a grid (``cablerobots workspace --robot NAME|FILE``).

The poses of a regular grid over a box (default: the anchors' bounding box; a flat box, such as
CABLAR's pulley plane, gives a 2-D map) at one orientation are tested for membership of the
wrench-feasible, wrench-closure or static workspace within the robot file's tension bounds
(:func:`cablerobots.robot.workspace.evaluate_workspace`, vectorised over poses): the capacity
margin, the limiting cable and the range of the tensions the chosen distribution method
(:mod:`cablerobots.robot.tension_methods`) gives there. ``--slice x=0.4`` holds an axis at a
value. ``--wrench`` is the external wrench on the platform (default its weight; the cables must
apply its opposite); it makes the workspace ``wrench-feasible``. ``--interference`` adds the
straight cables' closest approaches at every pose (:mod:`cablerobots.robot.interference`).

Writes ``workspace.csv`` (one row per pose: x, y, z, feasible, margin, limiting_cable,
limiting_bound, tension_min, tension_max, and with ``--interference`` the smallest cable-cable
and cable-platform clearances and ``interference_free``), ``workspace.png`` (the map, or for a
3-D grid the three slices through the grid point nearest the robot's home, with the robot's
trajectory drawn on them, projected) and ``summary.json``.
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import cast

import numpy as np
import pandas as pd

from ..errors import InputError
from ..robot.cable_robot import CableRobot
from ..robot.interference import attachment_box, straight_cable_interference
from ..robot.robot_file import bundled_trajectory, parse_robot, robot_text
from ..robot.tension_methods import TensionMethod, as_tension_method
from ..robot.trajectory import Trajectory
from ..robot.workspace import (
    WORKSPACE_KINDS,
    WorkspaceKind,
    WorkspaceResult,
    anchor_box,
    evaluate_workspace,
    pose_rotations,
    position_grid,
)
from .trajectory import add_tension_method_argument

AXES = ("x", "y", "z")
#: Grids larger than this are refused unless forced.
MAX_GRID_POINTS = 100_000_000
DEFAULT_STEP_M = 0.02
#: The workspace's default distribution method: complete (tensions wherever the pose is
#: feasible) and vectorised; "qp" is complete too but one quadprog call per pose.
DEFAULT_METHOD = "barycentre"
# poses per interference chunk (the pair distances' temporaries stay small)
_INTERFERENCE_CHUNK = 8192


@dataclass(frozen=True)
class WorkspaceSettings:
    """What to compute, checked (:func:`settings`)."""

    kind: WorkspaceKind
    rpy_deg: np.ndarray
    external_wrench: np.ndarray | None
    lower_m: np.ndarray
    upper_m: np.ndarray
    step_m: float
    slices: dict[str, float]
    method: TensionMethod
    interference: bool


@dataclass
class WorkspaceRun:
    """A finished study: the table of poses and its summary."""

    table: pd.DataFrame
    summary: dict


# --------------------------------------------------------------------------------------
# input
# --------------------------------------------------------------------------------------
def optional_numbers(text: str | None, count: int, what: str) -> np.ndarray | None:
    """:func:`parse_numbers` of ``text``; None for None."""
    return None if text is None else parse_numbers(text, count, what)


def parse_numbers(text: str, count: int, what: str) -> np.ndarray:
    """``"a,b,c"`` -> array of ``count`` finite numbers."""
    parts = [p.strip() for p in str(text).split(",")]
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        raise InputError(f"{what} must be {count} comma-separated numbers, got {text!r}") from None
    if values.size != count:
        raise InputError(f"{what} must be {count} comma-separated numbers, got {values.size} in {text!r}")
    if not np.all(np.isfinite(values)):
        raise InputError(f"{what} must be finite, got {text!r}")
    return values


def parse_slices(texts: list[str] | None) -> dict[str, float]:
    """``["x=0.4", ...]`` -> {"x": 0.4}."""
    slices: dict[str, float] = {}
    for text in texts or []:
        axis, sep, value = str(text).partition("=")
        axis = axis.strip().lower()
        if not sep or axis not in AXES:
            raise InputError(f"a slice is AXIS=VALUE with AXIS x, y or z, got {text!r}")
        if axis in slices:
            raise InputError(f"slice {axis} given twice")
        number = parse_numbers(value, 1, f"slice {axis}")
        slices[axis] = float(number[0])
    if len(slices) == 3:
        raise InputError("three slices leave a single point: slice at most two axes")
    return slices


def grid_points(lower: np.ndarray, upper: np.ndarray, step_m: float, slices: dict[str, float]) -> int:
    """How many poses the grid has (as :func:`position_grid` lays it out)."""
    count = 1
    for k, axis in enumerate(AXES):
        if axis not in slices:
            count *= int(np.floor((upper[k] - lower[k]) / step_m + 1e-9)) + 1
    return count


def settings(robot: CableRobot, *, kind: str = "wrench-feasible", orientation: str | None = None,
             wrench: str | None = None, box: str | None = None, step_m: float = DEFAULT_STEP_M,
             slices: list[str] | None = None, tension_method: str = DEFAULT_METHOD, interference: bool = False,
             force: bool = False) -> WorkspaceSettings:
    """The study's settings from the command line's text, every problem an :class:`InputError`."""
    if kind not in WORKSPACE_KINDS:
        raise InputError(f"unknown workspace kind {kind!r}: choose one of {', '.join(WORKSPACE_KINDS)}")
    checked_kind = cast(WorkspaceKind, kind)
    method = as_tension_method(tension_method)
    rpy = optional_numbers(orientation, 3, "--orientation (roll,pitch,yaw in deg)")
    rpy = np.zeros(3) if rpy is None else rpy
    if np.any(np.abs(rpy) > 180.0) or abs(rpy[1]) >= 90.0:
        raise InputError(f"--orientation {orientation}: roll and yaw must lie in -180 .. 180 deg and "
                         "pitch strictly between -90 and 90 deg")
    external = optional_numbers(wrench, 6, "--wrench (Fx,Fy,Fz in N, Mx,My,Mz in N m)")
    if external is not None and kind != "wrench-feasible":
        raise InputError(f"--wrench applies to the wrench-feasible workspace, not to --kind {kind}")
    if box is None:
        lower, upper = anchor_box(robot.anchors_m)
    else:
        corners = parse_numbers(box, 6, "--box (xmin,xmax,ymin,ymax,zmin,zmax in m)")
        lower, upper = corners[0::2], corners[1::2]
        bad = [AXES[k] for k in range(3) if lower[k] >= upper[k]]
        if bad:
            k = AXES.index(bad[0])
            raise InputError(f"--box: {bad[0]}min {lower[k]:g} must be below {bad[0]}max {upper[k]:g}")
    if not (np.isfinite(step_m) and step_m > 0.0):
        raise InputError(f"--step must be > 0 m, got {step_m:g}")
    cut = parse_slices(slices)
    points = grid_points(lower, upper, step_m, cut)
    if points > MAX_GRID_POINTS and not force:
        raise InputError(f"the grid has {points:.3g} poses, more than {MAX_GRID_POINTS:.0e}: use a larger "
                         "--step, a --slice or a smaller --box, or --force")
    return WorkspaceSettings(kind=checked_kind, rpy_deg=rpy, external_wrench=external, lower_m=np.asarray(lower, float),
                             upper_m=np.asarray(upper, float), step_m=float(step_m), slices=cut, method=method,
                             interference=interference)


def load_robot(robot_arg: str | Path) -> tuple[CableRobot, Trajectory | None]:
    """The robot (checked) and its bundled example trajectory, if it has one."""
    text, where = robot_text(robot_arg)
    robot = parse_robot(text, where)
    example = bundled_trajectory(str(robot_arg)) if where.startswith("robot ") else None
    return robot, None if example is None else Trajectory.from_csv(example, x_offset_m=0.0)


# --------------------------------------------------------------------------------------
# computing
# --------------------------------------------------------------------------------------
def evaluate(robot: CableRobot, config: WorkspaceSettings, positions_m: np.ndarray,
             progress=None) -> WorkspaceResult:
    """The workspace of ``robot`` at ``positions_m`` (m, 3) with the study's settings."""
    wrenches = None if config.external_wrench is None else -config.external_wrench
    return evaluate_workspace(robot.anchors_m, robot.attachments_m, positions_m, kind=config.kind,
                              rpy_rad=np.radians(config.rpy_deg), mass_kg=robot.mass_kg,
                              t_min_n=robot.tension_min_n, t_max_n=robot.tension_max_n, wrenches=wrenches,
                              centre_of_mass_m=robot.centre_of_mass_m, method=config.method,
                              progress=progress)


def interference_columns(robot: CableRobot, config: WorkspaceSettings, positions_m: np.ndarray,
                         progress=None) -> dict[str, np.ndarray]:
    """Per pose: the smallest cable-cable clearance (axis distance less the two radii), the
    smallest cable-platform clearance (less the radius) of straight cables, and whether both are >= 0."""
    diameters = np.asarray(robot.cable.diameter_m, dtype=float) * np.ones(robot.n_cables)
    box = attachment_box(robot.attachments_m)
    m = len(positions_m)
    pair_gap, platform_gap = np.empty(m), np.empty(m)
    for start in range(0, m, _INTERFERENCE_CHUNK):
        part = slice(start, min(start + _INTERFERENCE_CHUNK, m))
        rotations = pose_rotations(part.stop - part.start, np.radians(config.rpy_deg))
        report = straight_cable_interference(robot.anchors_m, robot.attachments_m, positions_m[part], rotations,
                                             0.0, box=box)
        i, j = report.pairs[:, 0], report.pairs[:, 1]
        pair_gap[part] = np.min(report.pair_distance_m - 0.5 * (diameters[i] + diameters[j]), axis=-1)
        platform_gap[part] = np.min(report.platform_distance_m - 0.5 * diameters, axis=-1)
        if progress is not None:
            progress(part.stop, m)
    return {"cable_clearance": pair_gap, "platform_clearance": platform_gap,
            "interference_free": ((pair_gap >= 0.0) & (platform_gap >= 0.0)).astype(int)}


def _bar(total: int, label: str):
    from tqdm import tqdm

    bar = tqdm(total=total, desc=label, unit="pose", file=sys.stderr, unit_scale=True, leave=False)

    def update(done: int, _: int) -> None:
        bar.n = done
        bar.refresh()

    return bar, update


def run(robot: str | Path, *, kind: str = "wrench-feasible", orientation: str | None = None,
        wrench: str | None = None, box: str | None = None, step_m: float = DEFAULT_STEP_M,
        slices: list[str] | None = None, tension_method: str = DEFAULT_METHOD, interference: bool = False,
        force: bool = False, out: Path | str = "results/workspace", progress: bool = True) -> WorkspaceRun:
    """The whole study (module docstring); the arguments are the command line's, as text where it
    takes text (``orientation="0,0,10"``, ``box``, ``wrench``, ``slices=["x=0.4"]``)."""
    from ..output import prepare_output_dir, study_outputs, write_csv, write_json

    the_robot, trajectory = load_robot(robot)
    config = settings(the_robot, kind=kind, orientation=orientation, wrench=wrench, box=box, step_m=step_m,
                      slices=slices, tension_method=tension_method, interference=interference, force=force)
    out = prepare_output_dir(out)
    grid = position_grid(config.lower_m, config.upper_m, config.step_m, config.slices, max_points=None)
    positions = grid.positions_m
    started = time.perf_counter()
    bar, update = _bar(len(positions), f"{the_robot.name} workspace") if progress else (None, None)
    try:
        result = evaluate(the_robot, config, positions, update)
    finally:
        if bar is not None:
            bar.close()
    columns = result.columns()
    if config.interference:
        bar, update = _bar(len(positions), f"{the_robot.name} interference") if progress else (None, None)
        try:
            columns.update(interference_columns(the_robot, config, positions, update))
        finally:
            if bar is not None:
                bar.close()
    elapsed = time.perf_counter() - started
    table = pd.DataFrame(columns)
    summary = summarize(the_robot, config, grid, result, table, elapsed)
    if trajectory is not None:
        summary["trajectory"] = trajectory_summary(the_robot, config, trajectory)
    with study_outputs(out) as stage:
        write_csv(table, stage / "workspace.csv")
        workspace_figure(the_robot, config, grid, result, trajectory, stage / "workspace.png")
        write_json(summary, stage / "summary.json")
    return WorkspaceRun(table, summary)


def summarize(robot: CableRobot, config: WorkspaceSettings, grid, result: WorkspaceResult, table: pd.DataFrame,
              elapsed_s: float) -> dict:
    free_axes = [axis for axis, values in zip(AXES, grid.axes) if values.size > 1]
    cell = config.step_m ** len(free_axes)
    inside = int(result.feasible.sum())
    margins = result.margin[result.feasible]
    summary = {
        "robot": robot.name,
        "kind": config.kind,
        "orientation_rpy_deg": config.rpy_deg.tolist(),
        "external_wrench": None if config.external_wrench is None else config.external_wrench.tolist(),
        "wrench_default": "the platform's weight" if config.external_wrench is None else None,
        "tension_bounds_N": [robot.tension_min_n, robot.tension_max_n],
        "tension_method": config.method,
        "box_m": [[float(lo), float(hi)] for lo, hi in zip(config.lower_m, config.upper_m)],
        "step_m": config.step_m,
        "slices_m": config.slices,
        "grid_shape": list(grid.shape),
        "dimensions": len(free_axes),
        "points_tested": int(len(result.feasible)),
        "points_inside": inside,
        "share_inside": inside / max(1, len(result.feasible)),
        # each grid point stands for one cell of step^d
        ("volume_m3" if len(free_axes) == 3 else "area_m2" if len(free_axes) == 2 else "length_m"): inside * cell,
        "margin_range_inside": [float(margins.min()), float(margins.max())] if inside else None,
        "tensions_found_inside": int(np.sum(np.isfinite(result.tension_min_n) & result.feasible)),
        "time_s": elapsed_s,
    }
    if config.interference:
        free = table["interference_free"].to_numpy().astype(bool)
        summary["interference"] = {
            "geometry": "straight cables",
            "cable_diameter_m": np.asarray(robot.cable.diameter_m, dtype=float).tolist(),
            "points_inside_and_interference_free": int(np.sum(free & result.feasible)),
            "min_cable_clearance_inside_m": float(table["cable_clearance"][result.feasible].min()) if inside else None,
            "min_platform_clearance_inside_m": (float(table["platform_clearance"][result.feasible].min())
                                                if inside else None),
        }
    return summary


def trajectory_summary(robot: CableRobot, config: WorkspaceSettings, trajectory: Trajectory) -> dict:
    """Whether the trajectory's waypoints (each at its own orientation, the study's wrench) lie in the workspace."""
    points = trajectory.positions_m
    wrenches = None if config.external_wrench is None else -config.external_wrench
    result = evaluate_workspace(robot.anchors_m, robot.attachments_m, points, kind=config.kind,
                                rpy_rad=trajectory.rpy_rad, mass_kg=robot.mass_kg, t_min_n=robot.tension_min_n,
                                t_max_n=robot.tension_max_n, wrenches=wrenches,
                                centre_of_mass_m=robot.centre_of_mass_m, method=None)
    return {
        "waypoints": int(len(points)),
        "waypoints_inside": int(result.feasible.sum()),
        "margins": result.margin.tolist(),
        "note": "each waypoint at its own orientation, not the map's",
    }


# --------------------------------------------------------------------------------------
# figure
# --------------------------------------------------------------------------------------
def _panels(grid, home: np.ndarray) -> list[tuple[int, int, tuple]]:
    """(horizontal axis, vertical axis, index of the grid) of each slice to draw."""
    free = [k for k in range(3) if grid.axes[k].size > 1]
    if len(free) < 3:
        if len(free) == 1:
            free = free + [next(k for k in range(3) if k not in free)]
        return [(free[0], free[1], tuple(slice(None) if k in free else 0 for k in range(3)))]
    nearest = [int(np.argmin(np.abs(grid.axes[k] - home[k]))) for k in range(3)]
    panels = []
    for h, v in ((0, 1), (0, 2), (1, 2)):
        fixed = 3 - h - v
        panels.append((h, v, tuple(slice(None) if k != fixed else nearest[k] for k in range(3))))
    return panels


def workspace_figure(robot: CableRobot, config: WorkspaceSettings, grid, result: WorkspaceResult,
                     trajectory: Trajectory | None, path: Path) -> Path:
    """The margin on each slice (grey outside), the border of the workspace, the anchors and the
    trajectory (projected onto the slice)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..output import save_figure

    shape = grid.shape
    margin = result.margin.reshape(shape)
    feasible = result.feasible.reshape(shape)
    panels = _panels(grid, np.asarray(robot.home_position_m, dtype=float))
    fig, axes = plt.subplots(1, len(panels), figsize=(6.5 * len(panels), 5.5), squeeze=False)
    unit = "N/N" if config.kind == "wrench-closure" else "N"
    finite = result.margin[np.isfinite(result.margin)]
    top = float(np.max(finite)) if finite.size and np.max(finite) > 0 else 1.0
    for ax, (h, v, index) in zip(axes[0], panels):
        values = np.where(feasible[index], margin[index], np.nan)
        inside = feasible[index].astype(float)
        if h > v:
            values, inside = values.T, inside.T
        xs, ys = grid.axes[h], grid.axes[v]
        if len(panels) == 1 and grid.axes[v].size == 1:
            values, inside = values.reshape(-1, 1), inside.reshape(-1, 1)
        ax.pcolormesh(xs, ys, np.where(inside.T > 0, np.nan, 1.0), cmap="Greys", vmin=0, vmax=2, shading="nearest")
        image = ax.pcolormesh(xs, ys, values.T, cmap="viridis", vmin=0.0, vmax=top, shading="nearest")
        if xs.size > 1 and ys.size > 1:
            ax.contour(xs, ys, inside.T, levels=[0.5], colors="k", linewidths=0.8)
        anchors = np.asarray(robot.anchors_m)
        ax.plot(anchors[:, h], anchors[:, v], "rv", ms=6, label="anchors")
        if trajectory is not None:
            path_points = trajectory.sample(trajectory.sample_times(0.05)).position_m
            ax.plot(path_points[:, h], path_points[:, v], color="tab:orange", lw=1.2, label="trajectory (projected)")
            ax.plot(trajectory.positions_m[:, h], trajectory.positions_m[:, v], "o", color="tab:orange", ms=4,
                    mec="k")
        fixed = [AXES[k] + f" = {grid.axes[k][index[k]]:.3g} m" for k in range(3)
                 if not isinstance(index[k], slice)]
        ax.set_title(", ".join(fixed) if fixed else "")
        ax.set_xlabel(f"{AXES[h]} (m)")
        ax.set_ylabel(f"{AXES[v]} (m)")
        ax.set_aspect("equal", adjustable="box")
        ax.legend(loc="upper right", fontsize=7)
        fig.colorbar(image, ax=ax, shrink=0.8, label=f"margin ({unit}); grey: outside")
    rpy = ", ".join(f"{a:g}" for a in config.rpy_deg)
    fig.suptitle(f"{robot.name}: {config.kind} workspace, rpy ({rpy}) deg, tensions "
                 f"[{robot.tension_min_n:g}, {robot.tension_max_n:g}] N, {config.step_m * 100:g} cm grid")
    return save_figure(fig, path)


# --------------------------------------------------------------------------------------
# command line
# --------------------------------------------------------------------------------------
def format_summary(summary: dict) -> str:
    s = summary
    size = next((f"{key.split('_')[0]} {s[key]:.4g} {key.split('_')[1]}"
                 for key in ("volume_m3", "area_m2", "length_m") if key in s), "")
    lines = [f"{s['robot']} {s['kind']} workspace: {s['points_inside']} of {s['points_tested']} poses inside "
             f"({100 * s['share_inside']:.1f} %), {size}, in {s['time_s']:.1f} s"]
    if "trajectory" in s:
        t = s["trajectory"]
        lines.append(f"  trajectory: {t['waypoints_inside']} of {t['waypoints']} waypoints inside")
    return "\n".join(lines)


def _command(args: argparse.Namespace) -> int:
    done = run(args.robot, kind=args.kind, orientation=args.orientation, wrench=args.wrench, box=args.box,
               step_m=args.step, slices=args.slice, tension_method=args.tension_method, interference=args.interference,
               force=args.force, out=args.out)
    print(format_summary(done.summary))
    print(f"wrote {Path(args.out) / 'workspace.csv'}, workspace.png, summary.json")
    return 0


def add_command(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("workspace", help="a robot's workspace on a grid: margin, limiting cable, tensions, "
                       "interference")
    p.add_argument("--robot", required=True, help="a bundled robot's name (cablerobots robot list) or a robot file")
    p.add_argument("--kind", default="wrench-feasible", metavar="KIND",
                   help=f"{', '.join(WORKSPACE_KINDS)} (default wrench-feasible)")
    p.add_argument("--orientation", metavar="ROLL,PITCH,YAW", help="platform orientation, deg (default 0,0,0)")
    p.add_argument("--wrench", metavar="FX,FY,FZ,MX,MY,MZ",
                   help="external wrench on the platform, N and N m about its frame's origin "
                   "(default: its weight)")
    p.add_argument("--box", metavar="XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX",
                   help="the grid's box, m (default: the anchors' bounding box)")
    p.add_argument("--step", type=float, default=DEFAULT_STEP_M, help="grid spacing, m (default 0.02)")
    p.add_argument("--slice", action="append", metavar="AXIS=VALUE",
                   help="hold an axis at a value, e.g. x=0.4 (repeatable: two slices give a line)")
    add_tension_method_argument(p, DEFAULT_METHOD)
    p.add_argument("--interference", action="store_true",
                   help="also the straight cables' cable-cable and cable-platform clearances at every pose")
    p.add_argument("--force", action="store_true", help=f"allow a grid of more than {MAX_GRID_POINTS:.0e} poses")
    p.add_argument("--out", default="results/workspace", help="output directory")
    p.set_defaults(func=_command)
