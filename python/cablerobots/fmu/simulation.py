"""A whole run of an FMU: :func:`simulate`, Model Exchange with the CVode driver through
fmpy's FMI 2.0 event loop, or Co-Simulation with the FMU's own solver through fmpy's loop."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from ctypes import c_double, c_int, c_void_p
from math import isclose
from pathlib import Path

import numpy as np
import pandas as pd
from fmpy import simulate_fmu
from fmpy.simulation import (
    Input,
    Recorder,
    apply_start_values,
    settable_in_initialization_mode,
    settable_in_instantiated,
)
from fmpy.util import auto_interval

from ..errors import CableRobotsError, InputError
from .checks import check_outputs, check_signal, check_start_values
from .cvode import CVodeDriver, append_statistics, interrupts_deferred
from .description import read_description
from .failures import SolverFailure, is_fmpy_error, simulation_error
from .inputs import SlopesAhead
from .instance import LogCollector, open_instance, raw_function

MODES = {"me": "ModelExchange", "cs": "CoSimulation"}
#: The Co-Simulation methods of a builtin FMU (rosenbrock.h: RB_RODAS4 = 0, RB_ROS34PW2 = 1) and
#: the Jacobian reuse each runs with: ROS34PW2 is a W-method, accurate with a lagged Jacobian
#: (fmu_wrapper.h: reuse 20 on CABLAR), RODAS4 is not (a fresh one every step).
CS_SOLVERS = {"rodas4": (0, 0), "ros34pw2": (1, 20)}


def simulate(
    fmu: str | Path,
    mode: str = "me",
    *,
    stop_time: float | None = None,
    start_values: Mapping[str, float] | None = None,
    inputs: np.ndarray | None = None,
    outputs: Sequence[str] | None = None,
    output_interval: float | None = None,
    relative_tolerance: float | None = None,
    progress: Callable[[float], None] | None = None,
    jacobian: bool | None = False,
    cs_solver: str | None = None,
) -> pd.DataFrame:
    """Simulate ``fmu`` in ``mode`` 'me' or 'cs'; returns the recorded variables.

    ``outputs`` defaults to the FMU's outputs; ``inputs`` is a structured array as made by
    :func:`~.inputs.input_signal`; ``progress`` is called with the simulation time at every output.
    ME integrates with CVode (BDF) at ``relative_tolerance`` (default 1e-5,
    or the FMU's default experiment). Its Jacobian: ``jacobian`` False (default) is CVode's finite
    differences, with which the regression references were made; None takes the FMU's exact
    one where the binary exports ``cablerobots_jacobian`` (builtin FMUs; the dense matrix in one
    call: much faster for large models), else the differences; True takes the FMU's exact one in
    any case (one directional derivative per state without that export). ``cs_solver`` (CS, a
    builtin FMU: a key of :data:`CS_SOLVERS`) sets the FMU's integration method; None keeps its
    default (RODAS4). A failure
    raises :class:`SimulationError` naming the FMU's message and the time reached.
    Safe to call from several threads at once.
    """
    if mode not in MODES:
        raise InputError(f"unknown simulation mode {mode!r} (choose me or cs)")
    fmu = Path(fmu)
    md = read_description(fmu)  # once: large models have thousands of variables
    start_values = dict(start_values or {})
    check_start_values(fmu, md, start_values)
    check_outputs(fmu, md, outputs)
    check_signal(fmu, md, inputs)
    experiment = md.defaultExperiment
    start_time = float(experiment.startTime) if experiment and experiment.startTime is not None else 0.0
    if stop_time is None:
        stop_time = float(experiment.stopTime) if experiment and experiment.stopTime is not None else start_time + 1.0
    if not (np.isfinite(stop_time) and stop_time > start_time):
        raise InputError(f"stop time must be a number above the start time {start_time:g} s, got {stop_time}")
    if relative_tolerance is None and mode == "me":  # CS: the FMU's own default
        relative_tolerance = float(experiment.tolerance) if experiment and experiment.tolerance else 1e-5
    if cs_solver is not None and (mode != "cs" or cs_solver not in CS_SOLVERS):
        raise InputError(f"cs_solver {cs_solver!r} needs mode cs and one of {', '.join(CS_SOLVERS)}")
    if relative_tolerance is not None and not (np.isfinite(relative_tolerance) and 0 < relative_tolerance < 1):
        raise InputError(f"relative tolerance must be in (0, 1), got {relative_tolerance}")
    interval = _output_interval(mode, start_time, stop_time, output_interval)
    output = list(outputs) if outputs is not None else None
    step_finished = None if progress is None else (lambda time, recorder: progress(time) or True)
    log = LogCollector()
    with open_instance(fmu, md, mode, log) as running:
        try:
            if mode == "me":
                assert interval is not None and relative_tolerance is not None  # ME: both defaulted above
                result = run_model_exchange(running, md, inputs, start_values, start_time, stop_time, output,
                                            interval, relative_tolerance, step_finished, jacobian)
            else:
                if cs_solver is not None:
                    _set_cs_solver(fmu, running, cs_solver)
                interpolate = inputs is not None and bool(md.coSimulation and md.coSimulation.canInterpolateInputs)
                result = run_co_simulation(running, md, inputs, start_values, stop_time, output, interval,
                                           relative_tolerance, step_finished, interpolate)
        except SolverFailure as failure:
            if isinstance(failure.cause, KeyboardInterrupt):
                raise KeyboardInterrupt from None
            raise simulation_error(fmu, mode, log.messages, failure.cause, failure.time) from None
        except CableRobotsError:
            raise
        except Exception as err:
            if not is_fmpy_error(err):
                raise  # a bug, not a failing FMU: keep its traceback
            raise simulation_error(fmu, mode, log.messages, err, running.time_reached) from None
    return pd.DataFrame({name: np.asarray(result[name], dtype=float) for name in result.dtype.names})


def _set_cs_solver(fmu: Path, slave, name: str) -> None:
    """The integration method of an instantiated builtin Co-Simulation FMU (cablerobots_solver_method)."""
    method, jac_reuse = CS_SOLVERS[name]
    try:
        function = raw_function(slave, "cablerobots_solver_method", [c_void_p, c_int, c_int, c_double])
    except (AttributeError, OSError):
        raise InputError(f"{fmu.name} has no cablerobots_solver_method (not a builtin FMU): cs_solver {name!r} "
                         "cannot be set") from None
    if function(slave.component, method, jac_reuse, 0.0) != 0:
        raise InputError(f"{fmu.name} refused cs_solver {name!r} (method {method})")


def _output_interval(mode: str, start: float, stop: float, requested: float | None) -> float | None:
    if requested is not None:
        if not (np.isfinite(requested) and requested > 0):
            raise InputError(f"output interval must be a positive number of seconds, got {requested}")
        return float(requested)
    if mode == "cs":
        return None  # fmpy's choice from the FMU's default experiment
    return auto_interval(stop - start)


def run_model_exchange(model, md, signal, start_values: dict, start_time: float, stop_time: float,
                       output: list[str] | None, output_interval: float, relative_tolerance: float,
                       step_finished: Callable | None, jacobian: bool | None):
    """fmpy's FMI 2.0 Model Exchange loop (``fmpy.simulation.simulateME``, record_events=True)
    with the :class:`~.cvode.CVodeDriver`, on an instantiated ``FMU2ModelRun``."""
    model.setupExperiment(startTime=start_time, stopTime=stop_time)
    inputs = Input(model, md, signal)
    remaining = apply_start_values(model, md, dict(start_values), settable=settable_in_instantiated)
    model.enterInitializationMode()
    apply_start_values(model, md, remaining, settable=settable_in_initialization_mode)
    inputs.apply(start_time)
    model.exitInitializationMode()

    def update_discrete_states():
        needed, terminate = True, False
        while needed and not terminate:
            needed, terminate, _, _, defined, next_time = model.newDiscreteStates()
        return terminate, defined, next_time

    terminate, next_event_defined, next_event_time = update_discrete_states()
    if terminate:
        raise SolverFailure(start_time, RuntimeError("the model requested termination during initialisation"))
    model.enterContinuousTimeMode()

    solver = CVodeDriver(model, md, inputs, start_time, stop_time, relative_tolerance, jacobian)
    recorder = Recorder(fmu=model, modelDescription=md, variableNames=output, interval=output_interval)
    time, n_steps = start_time, 0
    with interrupts_deferred() as received:
        solver.interrupted = received
        try:
            while True:
                recorder.sample(time)
                if time > stop_time or isclose(time, stop_time):
                    break
                next_regular = start_time + (n_steps + 1) * output_interval
                next_point = next_regular
                next_input_event = inputs.nextEvent(time)
                if next_point > next_input_event and not isclose(next_point, next_input_event):
                    next_point = next_input_event
                if next_event_defined and next_point > next_event_time and not isclose(next_point, next_event_time):
                    next_point = next_event_time
                if next_point > stop_time and not isclose(next_point, stop_time):
                    next_point = stop_time
                input_event = isclose(next_point, next_input_event)
                time_event = next_event_defined and isclose(next_point, next_event_time)

                state_event, _, time = solver.step(time, next_point)
                model.time_reached = time
                model.setTime(time)
                inputs.apply(time, discrete=False)
                if isclose(time, next_regular):
                    n_steps += 1
                step_event = False
                if md.modelExchange.needsCompletedIntegratorStep:
                    step_event, terminate = model.completedIntegratorStep()
                    if terminate:
                        break
                if input_event or time_event or state_event or step_event:
                    recorder.sample(time, force=True)
                    model.enterEventMode()
                    if input_event:
                        inputs.apply(time=time, after_event=True)
                        solver.input_event_time = time
                    terminate, next_event_defined, next_event_time = update_discrete_states()
                    if terminate:
                        break
                    model.enterContinuousTimeMode()
                    solver.reset(time)
                if step_finished is not None and not step_finished(time, recorder):
                    break
            model.terminate()
        finally:
            append_statistics({**solver.statistics(), "jacobian": solver.jacobian_path or "differences"}, time)
            del solver
    return recorder.result()


def run_co_simulation(slave, md, signal, start_values: dict, stop_time: float | None, output: list[str] | None,
                      output_interval: float | None, relative_tolerance: float | None,
                      step_finished: Callable | None, interpolate: bool):
    """fmpy's Co-Simulation loop on an instantiated ``FMU2SlaveRun``; with ``interpolate`` the
    slopes of the input segments ahead of each step are set too."""
    if interpolate:
        slave.before_step = SlopesAhead(slave, Input(slave, md, signal))
    return simulate_fmu(str(Path(slave.unzipDirectory)), validate=False, fmi_type="CoSimulation",
                        stop_time=stop_time, start_values=start_values, input=signal, output=output,
                        output_interval=output_interval, relative_tolerance=relative_tolerance,
                        step_finished=step_finished, model_description=md, fmu_instance=slave)
