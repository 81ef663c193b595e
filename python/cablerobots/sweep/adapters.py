"""The studies a sweep can run, each behind the same small interface (:class:`StudyAdapter`):

1. :meth:`~StudyAdapter.build`: the FMU(s) of one structure (the values of the structural
   parameters, such as nElm, which are constants of an FMU), once, in the main process;
2. :meth:`~StudyAdapter.prepare`: what every run of that build shares (a feed-forward), once;
3. :meth:`~StudyAdapter.run`: one run, in a worker, given its parameters as FMI start values;
   returns the metrics (the keys of the study's summary.json).

An adapter holds only its checked options, so it pickles small and can go to any worker.
Adding a study is a subclass and a line in :data:`ADAPTERS`.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from ..errors import InputError
from ..stiffness import NAMES as STIFFNESS_RULES
from ..stiffness import StiffnessRule
from ..studies.parameters import element_count


class StudyAdapter(ABC):
    """One study as a sweep runs it."""

    name: ClassVar[str]
    model: ClassVar[str]  # the Modelica class of the FMU whose parameters the spec names
    #: structural parameters (constants of the FMU: a build of their own per value) and their defaults
    #: (an adapter whose defaults come from its options, a robot file's, sets its own)
    structure_defaults: dict[str, int | str] = {}
    metric_names: ClassVar[tuple[str, ...]]
    #: options: name -> (default, one-line help); checked by :meth:`check_option`
    option_defaults: ClassVar[dict[str, tuple[Any, str]]] = {}

    def __init__(self, options: Mapping[str, Any] | None = None, where: str = "spec",
                 base_dir: Path | None = None) -> None:
        self.base_dir = base_dir or Path.cwd()  # relative file names in options: from the spec's folder
        options = dict(options or {})
        for key in options:
            if key not in self.option_defaults:
                known = ", ".join(self.option_defaults) or "none"
                raise InputError(f"{where}: unknown option {key!r} of the {self.name} study (its options: {known})")
        self.options = {key: self.check_option(key, options.get(key, default), where)
                        for key, (default, _) in self.option_defaults.items()}
        #: the files the runs read beyond the options, by their SHA-256 (a resume checks them)
        self.inputs: dict[str, str] = {}

    def check_option(self, key: str, value: Any, where: str) -> Any:
        """``value`` of option ``key``, checked (an :class:`InputError` naming it otherwise)."""
        return value

    def check_structure(self, structure: Mapping[str, Any], where: str) -> dict[str, int | str]:
        """The structural values of one build, checked; the defaults for those not swept."""
        checked = dict(self.structure_defaults)
        for name, value in structure.items():
            if name == "nElm":
                checked[name] = element_count(value)
            elif name == "stiffnessRule":  # by name, as the Modelica enumeration: a number is no rule
                if value not in STIFFNESS_RULES:
                    raise InputError(f"{where}: stiffnessRule is {' or '.join(map(repr, STIFFNESS_RULES))} "
                                     f"(CableRobots.Types.StiffnessRule), got {value!r}")
                checked[name] = value
            else:
                checked[name] = value
        return checked

    @abstractmethod
    def build(self, structure: dict[str, int | str], fmu_dir: Path | str | None, backend: str,
              progress=None) -> Path:
        """The FMU of one structure, built when missing or stale."""

    def prepare(self, fmu: Path, structure: dict[str, int | str]) -> Any:
        """What every run of this build shares (computed once, shipped with the FMU)."""
        return None

    @abstractmethod
    def run(self, fmu: Path, context: Any, structure: dict[str, int | str],
            values: dict[str, float]) -> dict[str, float]:
        """One run with ``values`` as start values; its metrics."""


#: the cable properties a feed-forward reads (the stretch it compensates), FMU name -> CableProperties field
FEEDFORWARD_CABLE = {"E": "youngs_modulus_pa", "diam": "diameter_m"}


def with_cables_of_run(robot, values: Mapping[str, float]):
    """``robot`` with a run's cable E and diam (``E[i]``: the FMU's per-cable start values), for a
    feed-forward that knows the cables of the run."""
    import dataclasses

    changed = {}
    for name, field in FEEDFORWARD_CABLE.items():
        per_cable = np.array(getattr(robot.cable, field), dtype=float)
        for i in range(robot.n_cables):
            per_cable[i] = float(values.get(f"{name}[{i + 1}]", per_cable[i]))
        changed[field] = per_cable
    return dataclasses.replace(robot, cable=dataclasses.replace(robot.cable, **changed))


def _mode(value: Any, where: str, choices: tuple[str, ...]) -> str:
    if value not in choices:
        raise InputError(f"{where}: options.mode must be one of {', '.join(map(repr, choices))}, got {value!r}")
    return value


def _positive_seconds(value: Any, where: str, key: str) -> float | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) or value <= 0:
        raise InputError(f"{where}: options.{key} must be a positive number of seconds, got {value!r}")
    return float(value)


class SagAdapter(StudyAdapter):
    """The static sag test of Table 6 (``cablerobots sag``): each run settles the SagTest cable at
    the chosen Table 6 lengths and compares with the experiment."""

    name = "sag"
    model = "CableRobots.Examples.SagTest"
    structure_defaults = {"nElm": 5, "stiffnessRule": "paper"}
    metric_names = ("max_abs_error_mm", "rms_error_mm", "max_sag_mm", "mean_sag_mm", "simulated_s", "wall_time_s")
    option_defaults = {
        "lengths": (None, "the Table 6 lengths (m) to settle at; default all nine"),
        "mode": ("cs", "FMI mode: cs (the FMU's Rosenbrock solver) or me (CVode)"),
    }

    def check_option(self, key: str, value: Any, where: str) -> Any:
        if key == "mode":
            return _mode(value, where, ("cs", "me"))
        if value is None:
            return None
        from ..tables import sag_table

        table = sag_table()["length_m"].to_numpy()
        if not isinstance(value, list) or not value:
            raise InputError(f"{where}: options.lengths must be a list of Table 6 lengths (m), got {value!r}")
        for length in value:
            if isinstance(length, bool) or not isinstance(length, (int, float)) \
                    or not np.any(np.isclose(table, length, rtol=0, atol=1e-9)):
                raise InputError(f"{where}: options.lengths: {length!r} is not a length of Table 6 "
                                 f"({', '.join(f'{x:g}' for x in table)} m): the errors need its experiment")
        return sorted(float(x) for x in value)

    def build(self, structure, fmu_dir, backend, progress=None) -> Path:
        from ..studies.sag import sag_fmu

        return sag_fmu(structure["nElm"], fmu_dir, backend, stiffness_rule=structure["stiffnessRule"])

    def run(self, fmu, context, structure, values) -> dict[str, float]:
        import time

        from ..studies.sag import compare, default_parameters, error_summary, settle_curve
        from ..tables import sag_table

        started = time.perf_counter()
        table = sag_table()
        if self.options["lengths"] is not None:
            chosen = np.isclose(table["length_m"].to_numpy()[:, None], self.options["lengths"], atol=1e-9).any(axis=1)
            table = table[chosen].reset_index(drop=True)
        parameters = {**default_parameters(fmu), **values}
        settled = settle_curve(fmu, table["length_m"].to_numpy(), parameters, self.options["mode"],
                               overrides=values)
        summary = error_summary(compare(table, np.array([s.sag_m * 1e3 for s in settled])))
        return {**{k: v for k, v in summary.items() if k in self.metric_names},
                "simulated_s": float(sum(s.simulated_s for s in settled)),
                "wall_time_s": time.perf_counter() - started}


class HoldAdapter(StudyAdapter):
    """CABLAR holding its start pose (the CABLARHold example): how far the platform and the
    tensions move from the pose and the static tensions T0 it was set to hold."""

    name = "hold"
    model = "CableRobots.Examples.CABLARHold"
    structure_defaults = {"nElm": 5, "stiffnessRule": "paper"}
    metric_names = ("max_position_deviation_mm", "final_position_deviation_mm", "max_orientation_deviation_deg",
                    "max_tension_deviation_N", "final_tension_deviation_N", "min_tension_N", "max_tension_N",
                    "wall_time_s")
    option_defaults = {
        "stop_time": (None, "seconds to hold (default the FMU's experiment, 2 s)"),
        "mode": ("cs", "FMI mode: cs or me"),
    }

    def check_option(self, key: str, value: Any, where: str) -> Any:
        if key == "mode":
            return _mode(value, where, ("cs", "me"))
        return _positive_seconds(value, where, key)

    def build(self, structure, fmu_dir, backend, progress=None) -> Path:
        from ..export import ensure_fmu
        from ..library import default_library

        modifiers = {k: StiffnessRule.of(v) if k == "stiffnessRule" else v
                     for k, v in structure.items() if v != self.structure_defaults[k]}
        return ensure_fmu(default_library(), self.model, fmu_dir, backend=backend,
                          modifiers={f"robot.{k}": v for k, v in modifiers.items()}, progress=progress)

    def run(self, fmu, context, structure, values) -> dict[str, float]:
        import time

        from ..fmu.description import variables
        from ..fmu.simulation import simulate

        started = time.perf_counter()
        names = [f"r[{i}]" for i in (1, 2, 3)] + [f"rpy[{i}]" for i in (1, 2, 3)] + [f"T[{i}]" for i in range(1, 9)]
        result = simulate(fmu, self.options["mode"], stop_time=self.options["stop_time"], start_values=values,
                          outputs=names, output_interval=0.01, relative_tolerance=1e-6)
        found = variables(fmu)
        t0 = np.array([float(values.get(f"T0[{i}]", found[f"T0[{i}]"].start)) for i in range(1, 9)])
        r = result[names[:3]].to_numpy()
        rpy = result[names[3:6]].to_numpy()
        tensions = result[names[6:]].to_numpy()
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(tensions))):
            from ..errors import SimulationError

            raise SimulationError(f"{fmu.name} gave values that are not finite")
        position_mm = np.linalg.norm(r - r[0], axis=1) * 1e3
        tension_dev = np.abs(tensions - t0).max(axis=1)
        return {
            "max_position_deviation_mm": float(position_mm.max()),
            "final_position_deviation_mm": float(position_mm[-1]),
            "max_orientation_deviation_deg": float(np.abs(rpy - rpy[0]).max()),
            "max_tension_deviation_N": float(tension_dev.max()),
            "final_tension_deviation_N": float(tension_dev[-1]),
            "min_tension_N": float(tensions.min()),
            "max_tension_N": float(tensions.max()),
            "wall_time_s": time.perf_counter() - started,
        }


#: The options of a run along a trajectory (the cablar and trajectory studies).
RUN_OPTIONS = ("mode", "stop_time", "feedforward")


def _run_option(key: str, value: Any, where: str) -> Any:
    """One of :data:`RUN_OPTIONS`, checked."""
    if key == "mode":
        return _mode(value, where, ("me", "cs", "cosim"))
    if key == "stop_time":
        return _positive_seconds(value, where, key)
    if value not in ("nominal", "sample"):
        raise InputError(f"{where}: options.feedforward must be 'nominal' or 'sample', got {value!r}")
    return value


def _in_folder(name: str, folder: Path) -> Path:
    """A file name of the spec: relative ones are in the spec's folder."""
    path = Path(name).expanduser()
    return path if path.is_absolute() else folder / path


class CablarAdapter(StudyAdapter):
    """CABLAR on the Table 4 trajectory (``cablerobots cablar``); the metrics of its summary.json.

    The feed-forward is computed once per build from the FMU's nominal cable (``feedforward =
    "nominal"``: the controller does not know the sample's E, as a real one would not) or per run
    from the sample's E and diam (``"sample"``: a controller that knows the cable)."""

    name = "cablar"
    model = "CableRobots.Robots.CABLAR"
    structure_defaults = {"nElm": 5, "stiffnessRule": "paper"}
    metric_names = ("max_abs_x_dev_m", "max_abs_yz_tracking_error_m", "max_abs_orientation_deg", "min_tension_N",
                    "max_tension_N", "slack_events", "kl_relative_spread", "m_per_l_relative_spread",
                    "duration_s", "wall_time_s", "real_time_factor")
    option_defaults = {
        "trajectory": (None, "a trajectory CSV (x, y, z [m], optional roll, pitch, yaw [deg], duration_s); "
                             "default Table 4"),
        "mode": ("cs", "me, cs or cosim (the 1 kHz closed loop)"),
        "stop_time": (None, "seconds to run (default the whole trajectory, 70 s for Table 4)"),
        "feedforward": ("nominal", "nominal (once, from the FMU's cable) or sample (per run, from its E, diam)"),
    }

    def __init__(self, options: Mapping[str, Any] | None = None, where: str = "spec",
                 base_dir: Path | None = None) -> None:
        import hashlib

        from ..studies.cablar import load_trajectory

        super().__init__(options, where, base_dir)
        # read once, here (a bad file is an error before any build), and carried to the workers,
        # which may be on machines without the file
        self.trajectory = load_trajectory(self.options["trajectory"])
        if self.options["trajectory"] is not None:
            self.inputs = {"trajectory": hashlib.sha256(Path(self.options["trajectory"]).read_bytes()).hexdigest()}

    def check_option(self, key: str, value: Any, where: str) -> Any:
        if key in RUN_OPTIONS:
            return _run_option(key, value, where)
        if value is None:
            return None
        if not isinstance(value, str) or not value:
            raise InputError(f"{where}: options.trajectory must be the name of a CSV file, got {value!r}")
        path = _in_folder(value, self.base_dir)
        return str(path.resolve())

    def build(self, structure, fmu_dir, backend, progress=None) -> Path:
        from ..studies.cablar import cablar_fmu

        return cablar_fmu(structure["nElm"], structure["stiffnessRule"], fmu_dir, backend,
                          progress=progress)

    def _commands(self, fmu: Path, trajectory, structure, values: Mapping[str, float]):
        """The feed-forward for CABLAR's cables as its robot file (the FMU's defaults) has them, or
        with this run's E and diam."""
        from ..robot.robot_file import cablar
        from ..robot.winch import feedforward_commands
        from ..studies.cablar import FEEDFORWARD_RATE_HZ

        sample_t = np.linspace(0.0, trajectory.total_duration_s,
                               int(round(trajectory.total_duration_s * FEEDFORWARD_RATE_HZ)) + 1)
        return feedforward_commands(trajectory, sample_t, with_cables_of_run(cablar(), values),
                                    nelm=structure["nElm"], rule=structure["stiffnessRule"])

    def prepare(self, fmu, structure) -> Any:
        if self.options["feedforward"] == "sample":
            return None
        return self._commands(fmu, self.trajectory, structure, {})

    def run(self, fmu, context, structure, values) -> dict[str, float]:
        import time

        from ..studies.cablar import results_table, run_cosim, run_open_loop, summarize

        trajectory = self.trajectory
        commands = context if context is not None else self._commands(fmu, trajectory, structure, values)
        started = time.perf_counter()
        if self.options["mode"] == "cosim":
            if self.options["stop_time"] is not None:
                raise InputError("options.stop_time does not apply to mode = 'cosim' (it runs the whole trajectory)")
            raw = run_cosim(fmu, trajectory, commands, progress=False, start_values=values)
        else:
            raw = run_open_loop(fmu, trajectory, commands, self.options["mode"], progress=False,
                                stop_time=self.options["stop_time"], start_values=values)
        wall = time.perf_counter() - started
        summary = summarize(results_table(raw, trajectory), wall, self.options["mode"],
                            StiffnessRule.of(structure["stiffnessRule"]), structure["nElm"], fmu)
        if summary["any_nan"]:
            from ..errors import SimulationError

            raise SimulationError(f"the CABLAR {self.options['mode']} run produced NaN values")
        return {k: float("nan") if summary[k] is None else float(summary[k]) for k in self.metric_names}


class TrajectoryAdapter(StudyAdapter):
    """Any robot file on a trajectory (``cablerobots trajectory --robot NAME|FILE``): the FMU of
    ``Robots.CableRobot`` for the robot's cable count, every other number of the robot file set
    as a start value, a run's parameters over them; the metrics of the study's summary.json.

    The robot file and the trajectory are read once, here: the adapter carries them to the
    workers (which may be on machines without the files). The feed-forward is computed once per
    build from the robot file's cables (``feedforward = "nominal"``) or per run with the run's
    ``E``, ``diam`` (every cable, or ``E[i]`` one of them; ``"sample"``)."""

    name = "trajectory"
    model = "CableRobots.Robots.CableRobot"
    metric_names = ("max_abs_position_error_m", "rms_position_error_m", "max_abs_orientation_error_deg",
                    "min_tension_N", "max_tension_N", "tensions_within_bounds", "slack_events", "duration_s",
                    "wall_time_s", "real_time_factor")
    option_defaults = {
        "robot": (None, "a bundled robot's name (CABLAR, IPAnema2, CoGiRo) or a robot file (TOML); required"),
        "trajectory": (None, "a trajectory CSV in the robot's world frame; default the bundled robot's example"),
        "mode": ("cs", "me, cs or cosim (the 1 kHz closed loop)"),
        "stop_time": (None, "seconds to run (default the whole trajectory; not with cosim)"),
        "feedforward": ("nominal", "nominal (once, from the robot file's cables) or sample (per run, from its E, "
                                   "diam)"),
    }
    def __init__(self, options: Mapping[str, Any] | None = None, where: str = "spec",
                 base_dir: Path | None = None) -> None:
        import hashlib

        from ..robot.robot_file import bundled_trajectory, parse_robot, robot_text
        from ..robot.trajectory import Trajectory

        super().__init__(options, where, base_dir)
        robot, csv = self.options["robot"], self.options["trajectory"]
        if robot is None:
            raise InputError(f"{where}: the trajectory study needs options.robot = NAME or 'file.toml' "
                             "(a bundled robot: CABLAR, IPAnema2, CoGiRo)")
        text, source = robot_text(robot)
        self.robot = parse_robot(text, source)
        if csv is None:
            example = bundled_trajectory(robot) if source.startswith("robot ") else None
            if example is None:
                raise InputError(f"{where}: {source} has no example trajectory: give options.trajectory = "
                                 "'file.csv' (columns x, y, z in m, optional roll, pitch, yaw in deg, duration_s)")
            csv = example
        self.trajectory = Trajectory.from_csv(csv, x_offset_m=0.0)
        if self.options["mode"] == "cosim" and self.options["stop_time"] is not None:
            raise InputError(f"{where}: options.stop_time does not apply to mode = 'cosim' (it runs the whole "
                             "trajectory)")
        self.inputs = {"robot": hashlib.sha256(text.encode()).hexdigest(),
                       "trajectory": hashlib.sha256(Path(csv).read_bytes()).hexdigest()}
        cable = self.robot.cable
        self.structure_defaults = {"nElm": cable.n_elm, "stiffnessRule": cable.stiffness_rule.name}

    def check_option(self, key: str, value: Any, where: str) -> Any:
        if key in RUN_OPTIONS:
            return _run_option(key, value, where)
        if value is None:
            return None
        if not isinstance(value, str) or not value:
            raise InputError(f"{where}: options.{key} must be a name or a file name, got {value!r}")
        path = _in_folder(value, self.base_dir)
        if key == "robot" and not (path.suffix == ".toml" or path.exists()):
            return value  # a bundled robot's name
        return str(path.resolve())

    def build(self, structure, fmu_dir, backend, progress=None) -> Path:
        from ..studies.trajectory import robot_fmu

        return robot_fmu(self.robot.n_cables, structure["nElm"], structure["stiffnessRule"], fmu_dir, backend,
                         progress=progress)

    def _commands(self, robot, structure):
        from ..studies.trajectory import study_feedforward

        commands, _ = study_feedforward(robot, self.trajectory, structure["nElm"],
                                        StiffnessRule.of(structure["stiffnessRule"]))
        return commands

    def prepare(self, fmu, structure) -> Any:
        return None if self.options["feedforward"] == "sample" else self._commands(self.robot, structure)

    def run(self, fmu, context, structure, values) -> dict[str, float]:
        import time

        from ..studies.trajectory import results_table, robot_start_values, run_cosim, run_open_loop, summarize

        robot = self.robot if context is not None else with_cables_of_run(self.robot, values)
        commands = context if context is not None else self._commands(robot, structure)
        start = {**robot_start_values(self.robot, self.trajectory, commands.tensions_n[0]), **values}
        started = time.perf_counter()
        if self.options["mode"] == "cosim":
            raw = run_cosim(fmu, self.robot, self.trajectory, commands, start, progress=False)
        else:
            raw = run_open_loop(fmu, self.trajectory, commands, self.options["mode"], start, progress=False,
                                stop_time=self.options["stop_time"])
        wall = time.perf_counter() - started
        summary = summarize(results_table(raw, self.trajectory, self.robot.n_cables), self.robot, wall,
                            self.options["mode"], StiffnessRule.of(structure["stiffnessRule"]), structure["nElm"],
                            fmu)
        if summary["any_nan"]:
            from ..errors import SimulationError

            raise SimulationError(f"the {self.robot.name} {self.options['mode']} run produced NaN values")
        return {k: float("nan") if summary[k] is None else float(summary[k]) for k in self.metric_names}


ADAPTERS: dict[str, type[StudyAdapter]] = {
    a.name: a for a in (SagAdapter, HoldAdapter, CablarAdapter, TrajectoryAdapter)}


def make_adapter(study: str, options: Mapping[str, Any], where: str, base_dir: Path | None = None) -> StudyAdapter:
    """The adapter of ``study`` with its ``options`` checked (file names relative to ``base_dir``)."""
    return ADAPTERS[study](options, where, base_dir)
