"""Run FMUs with fmpy: Model Exchange (CVode) and Co-Simulation (the FMU's own solver).

Results come back as pandas DataFrames with a ``time`` column. FMU log messages are kept,
so a failure is reported as one line that names its cause and the simulated time reached.

:func:`simulate` is safe to call from several threads and processes at once: every call
extracts the FMU to a folder of its own, makes its own instance, solver and log, and
changes nothing of fmpy. The fixes to fmpy 0.3.32 it needs live in subclasses of fmpy's
classes that are handed to fmpy explicitly:

- ME: fmpy's CVode right-hand side never applies the inputs (CVode would integrate with the
  input of the last output point); the solver of :func:`_cvode_class` applies the continuous
  inputs at every evaluation. Model Exchange runs through :func:`_simulate_me`, fmpy's FMI 2.0
  event loop (state, time, step and input events) with that solver, which also takes up to
  MAX_SOLVER_STEPS internal steps per output interval instead of fmpy's 500 (stiff cables
  released from an unstretched start made fmpy fail: "mxstep steps taken before reaching
  tout") and, on request, the FMU's exact Jacobian: ``cablerobots_jacobian`` of a builtin FMU
  (the dense matrix in one call), or one directional derivative per state.
- CS: fmpy sizes its input-derivative buffer for 9 inputs whatever their number, and takes
  the slope behind the communication point; ``FMU2SlaveRun`` sets the slope of the input
  segment ahead of each step itself.
"""

from __future__ import annotations

import bisect
import functools
import itertools
import json
import os
import shutil
import signal
import threading
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from ctypes import CFUNCTYPE, POINTER, addressof, byref, c_double, c_int, c_long, c_size_t, c_uint, c_void_p, cast
from dataclasses import dataclass
from math import isclose
from pathlib import Path

import numpy as np
import pandas as pd

from .errors import CableRobotsError, InputError, SimulationError

MODES = {"me": "ModelExchange", "cs": "CoSimulation"}
# CVode's internal steps allowed between two output points (fmpy: 500). Stiff cables, slack
# and snap-taut transitions need many small steps; the limit only stops a run that is stuck.
MAX_SOLVER_STEPS = 200_000
# CVode's highest BDF order: CVode's own 5. Order 3 is stable closer to the imaginary axis and
# halves CABLAR's steps (2 s of Table 4: 2 319 against 4 984), but at the same tolerance its
# error is about 10x larger (Examples.PayOut at rtol 1e-8: tension 0.057 N from an rtol 1e-12
# run, against 0.005 N at order 5), which moved the examples out of their regression tubes.
MAX_BDF_ORDER = 5


@dataclass
class FmuVariable:
    name: str
    causality: str
    variability: str
    unit: str | None
    start: float | None
    description: str | None


# Model descriptions read before, newest last: CABLAR's takes fmpy 0.5-0.7 s to parse, and a
# run reads it up to three times (the feed-forward's cable data, the run, the benchmark).
_DESCRIPTIONS: dict[tuple, object] = {}
_DESCRIPTIONS_LOCK = threading.Lock()
_DESCRIPTIONS_KEPT = 8


def read_description(fmu: str | Path):
    """fmpy's model description of ``fmu``; a missing or broken file is an :class:`InputError`.

    The description is parsed once per version of the file (its path, size and modification
    time) and then shared: treat it as read-only."""
    from fmpy import read_model_description

    fmu = Path(fmu)
    if not fmu.is_file():
        raise InputError(f"FMU {fmu} does not exist (build it with cablerobots export or cablerobots fmus)")
    stat = fmu.stat()
    key = (str(fmu.resolve()), stat.st_size, stat.st_mtime_ns, stat.st_ino)
    with _DESCRIPTIONS_LOCK:
        md = _DESCRIPTIONS.get(key)
    if md is not None:
        return md
    try:
        md = read_model_description(str(fmu))
    except Exception as err:  # zipfile.BadZipFile, KeyError (no modelDescription.xml), XML errors
        reason = _first_line(err)
        raise InputError(f"{fmu} is not a readable FMU ({reason}); rebuild it") from None
    with _DESCRIPTIONS_LOCK:
        for old in [k for k in _DESCRIPTIONS if k[0] == key[0]]:  # an older build of this file
            del _DESCRIPTIONS[old]
        _DESCRIPTIONS[key] = md
        while len(_DESCRIPTIONS) > _DESCRIPTIONS_KEPT:
            del _DESCRIPTIONS[next(iter(_DESCRIPTIONS))]
    return md


def variables(fmu: str | Path) -> dict[str, FmuVariable]:
    """The FMU's scalar variables by name."""
    md = read_description(fmu)
    out = {}
    for v in md.modelVariables:
        start = None
        if v.start is not None:
            try:
                start = float(v.start)
            except (TypeError, ValueError):
                start = None
        out[v.name] = FmuVariable(v.name, v.causality, v.variability, v.unit, start, v.description)
    return out


def input_signal(time: np.ndarray, columns: Mapping[str, np.ndarray]) -> np.ndarray:
    """A structured array for fmpy's ``input`` argument."""
    dtype = [("time", np.float64)] + [(name, np.float64) for name in columns]
    signal = np.zeros(len(time), dtype=dtype)
    signal["time"] = time
    for name, values in columns.items():
        signal[name] = values
    return signal


# --- FMU log messages --------------------------------------------------------------------
# fmpy's native logger proxy (it formats the variadic message) keeps ONE logger for the
# whole process. So every instance made here logs through the same never-freed callback,
# which hands each message to the collector of its instance, found by the instance's
# componentEnvironment.

class _LogCollector:
    """Keeps one instance's error messages (fmi2Error and worse)."""

    def __init__(self) -> None:
        self.messages: list[str] = []

    def __call__(self, component, instance, status, category, message) -> None:
        text = message.decode("utf-8", "replace") if isinstance(message, bytes) else str(message)
        if status >= 2:  # fmi2Warning = 1; keep errors (and worse)
            self.messages.append(text)


_COLLECTORS: dict[int, _LogCollector] = {}
_COLLECTORS_LOCK = threading.Lock()
_COLLECTOR_KEYS = itertools.count(1)
# fmpy's FMU constructor changes the working directory while it loads the shared library.
_LOAD_LOCK = threading.Lock()


def _route_log(environment, instance, status, category, message) -> None:
    collector = _COLLECTORS.get(environment or 0)
    if collector is not None:
        collector(environment, instance, status, category, message)
    else:  # an instance made elsewhere with fmpy's default callbacks: print as fmpy does
        from fmpy.fmi1 import printLogMessage

        printLogMessage(environment, instance, status, category, message)


@functools.cache
def _native_callbacks() -> tuple:
    """The logger, allocateMemory and freeMemory callbacks, made once for the process."""
    from fmpy import calloc, free
    from fmpy.fmi2 import fmi2CallbackAllocateMemoryTYPE, fmi2CallbackFreeMemoryTYPE, fmi2CallbackLoggerTYPE

    return (fmi2CallbackLoggerTYPE(_route_log), fmi2CallbackAllocateMemoryTYPE(calloc),
            fmi2CallbackFreeMemoryTYPE(free))


def _callbacks(key: int):
    """The callbacks of one instance: the shared functions, the instance's own environment."""
    from fmpy.fmi2 import fmi2CallbackFunctions
    from fmpy.logging import addLoggerProxy

    with _COLLECTORS_LOCK:  # one set of native callbacks, however many threads start at once
        functions = _native_callbacks()
    callbacks = fmi2CallbackFunctions()
    callbacks.logger, callbacks.allocateMemory, callbacks.freeMemory = functions
    callbacks.componentEnvironment = key
    addLoggerProxy(byref(callbacks))
    return callbacks


# --- fmpy classes with the input fixes ---------------------------------------------------

def _slope_ahead(time: float, t: np.ndarray, table: np.ndarray) -> np.ndarray:
    """Slope of the piecewise linear signal on the segment that starts at or after ``time``."""
    ahead = int(np.searchsorted(t, time + 1e-9 * max(1.0, abs(time)), side="right"))
    if 0 < ahead < t.size and t[ahead] > t[ahead - 1]:
        return (table[:, ahead] - table[:, ahead - 1]) / (t[ahead] - t[ahead - 1])
    return np.zeros(table.shape[0])


@functools.cache
def _fmpy_classes():
    """``(FMU2ModelRun, FMU2SlaveRun)``: fmpy's FMU2Model and FMU2Slave with what a run here needs."""
    from fmpy.fmi2 import FMU2Model, FMU2Slave

    class FMU2ModelRun(FMU2Model):  # fmpy finds its functions by the 'FMU2' class-name prefix
        time_reached = 0.0

    class FMU2SlaveRun(FMU2Slave):
        """Sets the slope of the continuous inputs ahead of each step when ``slopes`` is given
        (fmpy's ``Input`` of the run)."""

        time_reached = 0.0
        slopes = None

        def doStep(self, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint=True):
            self.time_reached = currentCommunicationPoint
            if self.slopes is not None and self.slopes.t is not None and self.slopes.t.size > 1:
                for info in self.slopes.continuous:
                    slope = _slope_ahead(currentCommunicationPoint, self.slopes.t, info.table)
                    self.setRealInputDerivatives(list(info.vrs), [1] * len(info.vrs), list(slope))
            super().doStep(currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint)
            self.time_reached = currentCommunicationPoint + communicationStepSize

    return FMU2ModelRun, FMU2SlaveRun


@contextmanager
def _instance(fmu: Path, md, mode: str, log: _LogCollector) -> Iterator:
    """An instantiated FMU of this run alone, extracted to its own folder; freed afterwards."""
    from fmpy import extract

    interface = md.modelExchange if mode == "me" else md.coSimulation
    if interface is None:
        kind = "Model Exchange" if mode == "me" else "Co-Simulation"
        raise InputError(f"{fmu.name} has no {kind} interface (export it with --fmi-type me_cs)")
    try:
        unzipped = extract(str(fmu))
    except Exception as err:
        raise InputError(f"{fmu} cannot be extracted ({err}); rebuild it") from None
    key = next(_COLLECTOR_KEYS)
    with _COLLECTORS_LOCK:
        _COLLECTORS[key] = log
    instance = None
    try:
        model_class, slave_class = _fmpy_classes()
        try:
            with _LOAD_LOCK:
                instance = (model_class if mode == "me" else slave_class)(
                    guid=md.guid, unzipDirectory=unzipped, modelIdentifier=interface.modelIdentifier,
                    instanceName=f"{interface.modelIdentifier}-{key}")
        except Exception as err:  # no binary for this platform, or one that does not load
            raise InputError(f"{fmu.name} cannot be loaded here ({_first_line(err)}); rebuild it") from None
        try:
            instance.instantiate(callbacks=_callbacks(key))
        except Exception as err:
            reason = log.messages[-1] if log.messages else _first_line(err)
            raise SimulationError(f"{fmu.name} ({mode}) cannot be instantiated: {reason}") from None
        yield instance
    finally:
        if instance is not None:
            try:
                if instance.component:
                    instance.freeInstance()
                else:
                    instance.freeLibrary()
            except Exception:  # already failing: the error that matters is being raised
                pass
        with _COLLECTORS_LOCK:
            _COLLECTORS.pop(key, None)
        shutil.rmtree(unzipped, ignore_errors=True)


def _dense_jacobian(model):
    """The FMU's ``cablerobots_jacobian`` (dense df/dx in one call, see fmu_wrapper.c) as a
    ctypes function, or None when its binary has none (an OpenModelica FMU, an older build)."""
    try:
        function = model.dll["cablerobots_jacobian"]  # [] makes a new function object
    except AttributeError:
        return None
    function.argtypes, function.restype = [c_void_p, c_void_p], c_int
    return function


def _raw(model, name: str, argtypes: list):
    """A new ctypes function object of the FMU's ``name`` (fmpy's own keeps its argtypes), for the
    calls CVode makes thousands of times: no fmpy wrapper, the status is checked by the caller."""
    function = model.dll[name]
    function.argtypes, function.restype = argtypes, c_int
    return function


class _ContinuousInputs:
    """fmpy's ``Input.apply(t, discrete=False, after_event=...)`` for the right-hand side: the same
    interpolation formulas on the table transposed once, set with a raw fmi2SetReal into a fixed
    buffer. A table with repeated times (input events) goes through fmpy's ``Input`` itself."""

    def __init__(self, model, inputs) -> None:
        self.inputs = inputs
        self.fast = inputs.t is not None and not getattr(inputs, "set_input_derivatives", False)
        if not self.fast:
            return
        t = np.asarray(inputs.t, dtype=float)
        self.times = t.tolist()
        self.fast = not any(isclose(a, b) for a, b in zip(self.times, self.times[1:]))
        self.set_real = _raw(model, "fmi2SetReal", [c_void_p, c_void_p, c_size_t, c_void_p])
        self.component = model.component
        self.groups = []
        for info in inputs.continuous:
            if info.values._type_ is not c_double:
                self.fast = False
            rows = np.asarray(info.table, dtype=float).T.tolist()  # one row per time (lists: no numpy per call)
            self.groups.append((addressof(info.vrs), len(info.vrs), info.values, rows))

    def apply(self, time: float, after_event: bool) -> None:
        if not self.fast:
            self.inputs.apply(time, discrete=False, after_event=after_event)
            return
        times = self.times
        n = len(times)
        i = bisect.bisect_left(times, time)
        for vrs, nvr, values, rows in self.groups:
            if n < 2 or i == 0:
                values[:] = rows[0]
            elif i == n:
                values[:] = rows[-1]
            else:  # fmpy's w0 * v0 + w1 * v1
                t0, t1 = times[i - 1], times[i]
                w0 = (t1 - time) / (t1 - t0)
                w1 = 1 - w0
                values[:] = [w0 * a + w1 * b for a, b in zip(rows[i - 1], rows[i])]
            status = self.set_real(self.component, vrs, nvr, addressof(values))
            if status > 1:
                raise _fmi_error("fmi2SetReal", status)


def _fmi_error(function: str, status: int) -> Exception:
    from fmpy.fmi1 import FMICallException

    return FMICallException(function=function, status=status)


@functools.cache
def _cvode_class():
    """fmpy's CVodeSolver that applies the inputs in the right-hand side, keeps the first
    failure of a callback (a Python exception would otherwise be printed and ignored), may
    take more steps, and uses the FMU's Jacobian: in one call where the binary exports
    ``cablerobots_jacobian``, else (``jacobian=True``) one directional derivative per column.

    The callbacks CVode makes at every evaluation are lean: C function types with plain
    pointers (no ctypes objects made per call), raw FMI calls (status checked here), and the
    inputs set as in fmpy (:class:`_ContinuousInputs`) only when the time changes."""
    from fmpy.sundials import (
        CV_BDF,
        CV_ROOT_RETURN,
        NV_DATA_S,
        SUN_COMM_NULL,
        CVode,
        CVodeCreate,
        CVodeGetRootInfo,
        CVodeSetLinearSolver,
        CVodeSetMaxNumSteps,
        CVodeSetMaxStep,
        CVodeSetNoInactiveRootWarn,
        CVodeSolver,
        CVodeSVtolerances,
        N_VNew_Serial,
        SUNContext,
        SUNContext_Create,
        SUNContext_PushErrHandler,
        SUNDenseMatrix,
        SUNErrHandlerFn,
        SUNLinSol_Dense,
    )
    from fmpy.sundials.libraries import sundials_core, sundials_cvode, sundials_sunmatrixdense
    from fmpy.sundials.sundials_types import realtype

    # C types with plain pointers: ctypes hands the callback ints, not N_Vector objects
    rhs_type = CFUNCTYPE(c_int, realtype, c_void_p, c_void_p, c_void_p)
    jacobian_type = CFUNCTYPE(c_int, realtype, c_void_p, c_void_p, c_void_p, c_void_p, c_void_p, c_void_p, c_void_p)

    def function(library, name, argtypes, restype=c_int):
        f = library[name]  # [] makes a new function object: fmpy's keep their argtypes
        f.argtypes, f.restype = argtypes, restype
        return f

    cvode_init = function(sundials_cvode, "CVodeInit", [c_void_p, rhs_type, realtype, c_void_p])
    root_init = function(sundials_cvode, "CVodeRootInit", [c_void_p, c_int, rhs_type])
    set_jacobian = function(sundials_cvode, "CVodeSetJacFn", [c_void_p, jacobian_type])
    set_max_order = function(sundials_cvode, "CVodeSetMaxOrd", [c_void_p, c_int])
    array_pointer = function(sundials_core, "N_VGetArrayPointer", [c_void_p], c_void_p)
    matrix_data = function(sundials_sunmatrixdense, "SUNDenseMatrix_Data", [c_void_p], c_void_p)
    counters = {}  # CVode's counters of a run (statistics()), by name
    for name, cvode_name in (("steps", "CVodeGetNumSteps"), ("rhs", "CVodeGetNumRhsEvals"),
                             ("jacobians", "CVodeGetNumJacEvals"), ("rhs_fd_jacobian", "CVodeGetNumLinRhsEvals"),
                             ("lu_factorisations", "CVodeGetNumLinSolvSetups"),
                             ("error_test_fails", "CVodeGetNumErrTestFails"),
                             ("newton_iterations", "CVodeGetNumNonlinSolvIters"),
                             ("newton_failures", "CVodeGetNumNonlinSolvConvFails"),
                             ("root_evals", "CVodeGetNumGEvals")):
        counters[name] = function(sundials_cvode, cvode_name, [c_void_p, POINTER(c_long)])

    def check(status, name):
        if status != 0:
            raise SimulationError(f"CVode setup failed: {name} returned {status}")

    class _CVode(CVodeSolver):
        def __init__(self, model, md, inputs, start_time: float, stop_time: float, relative_tolerance: float,
                     jacobian: bool | None):
            """fmpy's CVodeSolver.__init__ (BDF, dense LU, tolerances from the nominals) with the
            callback types above; ``jacobian`` None: the FMU's when it has cablerobots_jacobian."""
            self.failure: tuple[float, BaseException] | None = None
            self.interrupted: list = []  # Ctrl-C received (see _interrupts_deferred)
            self.input_event_time = -np.inf
            self.get_x, self.set_x = model.getContinuousStates, model.setContinuousStates
            self.get_dx, self.get_z = model.getDerivatives, model.getEventIndicators
            self.get_nominals, self.set_time = model.getNominalsOfContinuousStates, model.setTime
            self.input, self.error_info, self.reltol = inputs, None, relative_tolerance
            self._inputs = _ContinuousInputs(model, inputs)
            self._input_key = None  # (time, after_event) of the inputs last set by a callback
            self._component = model.component
            self._raw_set_time = _raw(model, "fmi2SetTime", [c_void_p, c_double])
            self._raw_set_x = _raw(model, "fmi2SetContinuousStates", [c_void_p, c_void_p, c_size_t])
            self._raw_get_dx = _raw(model, "fmi2GetDerivatives", [c_void_p, c_void_p, c_size_t])
            self.discrete = md.numberOfContinuousStates == 0
            self.nx = 1 if self.discrete else md.numberOfContinuousStates  # a dummy state (as fmpy)
            self.nz = md.numberOfEventIndicators
            self.sunctx = SUNContext()
            check(SUNContext_Create(SUN_COMM_NULL, byref(self.sunctx)), "SUNContext_Create")
            self.x, self.abstol = N_VNew_Serial(self.nx, self.sunctx), N_VNew_Serial(self.nx, self.sunctx)
            self.px, self.pabstol = NV_DATA_S(self.x), NV_DATA_S(self.abstol)
            self.npabstol = np.ctypeslib.as_array(self.pabstol, (self.nx,))
            if self.discrete:
                np.ctypeslib.as_array(self.px, (self.nx,))[:] = 1.0
                self.npabstol[:] = 1.0
            else:
                self.get_x(self.px, self.nx)
                self.get_nominals(self.pabstol, self.nx)
            self.npabstol *= self.reltol
            self.cvode_mem = CVodeCreate(CV_BDF, self.sunctx)
            self.f_, self.g_ = rhs_type(self.f), rhs_type(self.g)  # members: kept from the GC
            self.ehfun_ = SUNErrHandlerFn(self.ehfun)
            check(cvode_init(self.cvode_mem, self.f_, start_time, self.x), "CVodeInit")
            check(CVodeSVtolerances(self.cvode_mem, relative_tolerance, self.abstol), "CVodeSVtolerances")
            check(root_init(self.cvode_mem, self.nz, self.g_), "CVodeRootInit")
            self.A = SUNDenseMatrix(self.nx, self.nx, self.sunctx)
            self.LS = SUNLinSol_Dense(self.x, self.A, self.sunctx)
            check(CVodeSetLinearSolver(self.cvode_mem, self.LS, self.A), "CVodeSetLinearSolver")
            check(CVodeSetMaxStep(self.cvode_mem, (stop_time - start_time) / 50.0), "CVodeSetMaxStep")
            check(CVodeSetMaxNumSteps(self.cvode_mem, MAX_SOLVER_STEPS), "CVodeSetMaxNumSteps")
            check(set_max_order(self.cvode_mem, MAX_BDF_ORDER), "CVodeSetMaxOrd")
            check(CVodeSetNoInactiveRootWarn(self.cvode_mem), "CVodeSetNoInactiveRootWarn")
            check(SUNContext_PushErrHandler(self.sunctx, self.ehfun_, None), "SUNContext_PushErrHandler")
            self.jacobian_path = None  # 'dense' (cablerobots_jacobian), 'columns', None: CVode's differences
            dense = _dense_jacobian(model)
            if jacobian is None:
                jacobian = dense is not None
            if jacobian and not self.discrete and md.derivatives:
                self._use_jacobian(model, md, dense)

        def _fail(self, t: float, err: BaseException) -> int:
            if self.failure is None:
                self.failure = (t, err)
            return -1  # unrecoverable: CVode stops and step() reports the failure

        def _apply(self, t, y) -> None:
            """Time, inputs at t (after an input event at t: the values after it), states y."""
            if self.interrupted:
                raise KeyboardInterrupt
            status = self._raw_set_time(self._component, t)
            if status > 1:
                raise _fmi_error("fmi2SetTime", status)
            after_event = t <= self.input_event_time
            if self._input_key != (t, after_event):
                self._input_key = None  # unknown while being set (a failure leaves it so)
                self._inputs.apply(t, after_event)
                self._input_key = (t, after_event)
            if not self.discrete:
                status = self._raw_set_x(self._component, array_pointer(y), self.nx)
                if status > 1:
                    raise _fmi_error("fmi2SetContinuousStates", status)

        def f(self, t, y, ydot, user_data):
            try:
                self._apply(t, y)
                if self.discrete:
                    np.ctypeslib.as_array(cast(array_pointer(ydot), POINTER(c_double)), (self.nx,))[:] = 0.0
                else:
                    status = self._raw_get_dx(self._component, array_pointer(ydot), self.nx)
                    if status > 1:
                        raise _fmi_error("fmi2GetDerivatives", status)
                return 0
            except BaseException as err:  # KeyboardInterrupt included: reported after CVode returns
                return self._fail(t, err)

        def g(self, t, y, gout, user_data):
            try:
                self._apply(t, y)
                self.input.apply(t, continuous=False)
                self.get_z(cast(gout, POINTER(c_double)), self.nz)
                return 0
            except BaseException as err:
                return self._fail(t, err)

        def _use_jacobian(self, model, md, dense) -> None:
            nx = self.nx
            self._dense = dense
            self.jacobian_path = "dense" if dense is not None else "columns"
            self._unknowns = (c_uint * nx)(*[d.variable.valueReference for d in md.derivatives])
            self._knowns = (c_uint * nx)(*[d.variable.derivative.valueReference for d in md.derivatives])
            self._seed = (c_double * nx)()
            self._directional = _raw(model, "fmi2GetDirectionalDerivative",
                                     [c_void_p, c_void_p, c_size_t, c_void_p, c_size_t, c_void_p, c_void_p])
            self.jacobian_ = jacobian_type(self.jacobian)
            if set_jacobian(self.cvode_mem, self.jacobian_) != 0:
                raise SimulationError("CVode refused the FMU's Jacobian")

        def jacobian(self, t, y, fy, matrix, user_data, tmp1, tmp2, tmp3):
            """Dense df/dx into CVode's matrix (column-major, leading dimension nx)."""
            try:
                self._apply(t, y)
                first = matrix_data(matrix)
                if self._dense is not None:
                    if self._dense(self._component, first) != 0:
                        raise RuntimeError("the FMU's Jacobian (cablerobots_jacobian) failed")
                    return 0
                nx, seed, component = self.nx, self._seed, self._component
                unknowns, knowns = addressof(self._unknowns), addressof(self._knowns)
                for j in range(nx):  # one directional derivative per column
                    seed[j] = 1.0
                    status = self._directional(component, unknowns, nx, knowns, nx, addressof(seed), first + j * nx * 8)
                    seed[j] = 0.0
                    if status > 1:
                        raise _fmi_error("fmi2GetDirectionalDerivative", status)
                return 0
            except BaseException as err:
                return self._fail(t, err)

        def statistics(self) -> dict[str, int]:
            """CVode's counters since the start (steps, right-hand sides, Jacobians, ...); the
            resets at events restart none of them."""
            out = {}
            for name, counter in counters.items():
                value = c_long(0)
                out[name] = int(value.value) if counter(self.cvode_mem, byref(value)) == 0 else -1
            return out

        def step(self, t, t_next):
            self._input_key = None  # the event loop sets the inputs between the steps
            if not self.discrete:
                self.get_x(self.px, self.nx)
            t_ret = realtype(0.0)
            flag = CVode(self.cvode_mem, t_next, self.x, byref(t_ret), 1)  # CV_NORMAL
            if not self.discrete:
                self.set_x(self.px, self.nx)
            roots = np.zeros(self.nz, dtype=np.int32)
            if self.failure is not None:
                raise _SolverFailure(*self.failure)
            if flag == CV_ROOT_RETURN:
                CVodeGetRootInfo(self.cvode_mem, np.ctypeslib.as_ctypes(roots))
            elif flag < 0:
                message = self.error_info[3] if self.error_info else f"CVode flag {flag}"
                raise _SolverFailure(t_ret.value, RuntimeError(f"CVode: {message}"))
            return flag > 0, roots, t_ret.value

        def reset(self, time):
            self._input_key = None
            super().reset(time)

    return _CVode


@contextmanager
def _interrupts_deferred() -> Iterator[list]:
    """Ctrl-C while CVode integrates lands in one of its Python callbacks, where ctypes prints
    and drops any exception. In the main thread, with Python's own handler in place, SIGINT
    only marks the returned list meanwhile; the callbacks read it and stop the solver, and
    KeyboardInterrupt is raised here afterwards."""
    if (threading.current_thread() is not threading.main_thread()
            or signal.getsignal(signal.SIGINT) is not signal.default_int_handler):
        yield []
        return
    received: list = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: received.append(signum))
    try:
        yield received
    finally:
        signal.signal(signal.SIGINT, previous)
    if received:
        raise KeyboardInterrupt


def _append_statistics(counters: dict, time: float) -> None:
    """With CABLEROBOTS_SOLVER_STATS=<file> in the environment, appends CVode's counters of an ME
    run as one JSON line (as the FMU does for its Co-Simulation solver; for ``cablerobots bench``)."""
    path = os.environ.get("CABLEROBOTS_SOLVER_STATS")
    if not path:
        return
    try:
        with open(path, "a") as f:
            f.write(json.dumps({"solver": "cvode", **counters, "time": time}) + "\n")
    except OSError:
        pass


class _SolverFailure(Exception):
    def __init__(self, time: float, cause: BaseException):
        super().__init__(time, cause)
        self.time, self.cause = time, cause


def _simulate_me(model, md, signal, start_values: dict, start_time: float, stop_time: float,
                 output: list[str] | None, output_interval: float, relative_tolerance: float,
                 step_finished: Callable | None, jacobian: bool | None):
    """fmpy's FMI 2.0 Model Exchange loop (``fmpy.simulation.simulateME``, record_events=True)
    with :func:`_cvode_class`'s solver."""
    from fmpy.simulation import (
        Input,
        Recorder,
        apply_start_values,
        settable_in_initialization_mode,
        settable_in_instantiated,
    )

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
        raise _SolverFailure(start_time, RuntimeError("the model requested termination during initialisation"))
    model.enterContinuousTimeMode()

    solver = _cvode_class()(model, md, inputs, start_time, stop_time, relative_tolerance, jacobian)
    recorder = Recorder(fmu=model, modelDescription=md, variableNames=output, interval=output_interval)
    time, n_steps = start_time, 0
    with _interrupts_deferred() as received:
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
            _append_statistics({**solver.statistics(), "jacobian": solver.jacobian_path or "differences"}, time)
            del solver
    return recorder.result()


def _simulate_cs(slave, md, unzipped: Path, signal, start_values: dict, stop_time: float | None,
                 output: list[str] | None, output_interval: float | None, relative_tolerance: float | None,
                 step_finished: Callable | None, interpolate: bool):
    """fmpy's Co-Simulation loop on our instance; ``FMU2SlaveRun`` sets the input slopes."""
    from fmpy import simulate_fmu
    from fmpy.simulation import Input

    if interpolate:
        slave.slopes = Input(slave, md, signal)
    return simulate_fmu(str(unzipped), validate=False, fmi_type="CoSimulation", stop_time=stop_time,
                        start_values=start_values, input=signal, output=output, output_interval=output_interval,
                        relative_tolerance=relative_tolerance, step_finished=step_finished,
                        model_description=md, fmu_instance=slave)


def _check_start_values(fmu: Path, md, start_values: Mapping[str, float]) -> None:
    """fmpy (with validate=False) silently skips start values it cannot set; refuse them."""
    if not start_values:
        return
    found = {v.name: v for v in md.modelVariables}
    for name, value in start_values.items():
        v = found.get(name)
        if v is None:
            raise InputError(f"{fmu.name} has no variable {name!r} to set a start value for")
        if not (v.causality in ("parameter", "input")
                or (v.variability != "constant" and v.initial in ("exact", "approx"))):
            raise InputError(f"start value of {name} cannot be set: it is a {v.causality} "
                             f"{v.variability} variable of {fmu.name} (initial={v.initial})")
        try:
            number = float(value)
        except (TypeError, ValueError):
            raise InputError(f"start value of {name} is not a number: {value!r}") from None
        if not np.isfinite(number):
            raise InputError(f"start value of {name} is not finite: {value}")


def _check_outputs(fmu: Path, md, outputs: Sequence[str] | None) -> None:
    """fmpy records only the names it finds; refuse the others."""
    if outputs is None:
        return
    names = {v.name for v in md.modelVariables}
    for name in outputs:
        if name not in names:
            raise InputError(f"{fmu.name} has no variable {name!r} to record")


def _check_signal(fmu: Path, md, signal: np.ndarray | None) -> None:
    """fmpy ignores signal columns that are not inputs and integrates NaN; refuse both."""
    if signal is None:
        return
    names = getattr(signal.dtype, "names", None)
    if not names or len(names) < 2:
        raise InputError("the input signal must be a structured array with a time column and input columns "
                         "(make it with cablerobots.fmu.input_signal)")
    time = np.asarray(signal[names[0]], dtype=float)
    if time.size == 0 or not np.all(np.isfinite(time)) or np.any(np.diff(time) < 0):
        raise InputError("input signal times must be finite and non-decreasing")
    settable = {v.name for v in md.modelVariables if v.causality == "input" or v.variability == "tunable"}
    for name in names[1:]:
        if name not in settable:
            raise InputError(f"input signal column {name!r} is not an input of {fmu.name}")
        if not np.all(np.isfinite(np.asarray(signal[name], dtype=float))):
            raise InputError(f"input signal {name} has values that are not finite")


def _can_interpolate_inputs(md) -> bool:
    return bool(md.coSimulation and md.coSimulation.canInterpolateInputs)


def _output_interval(md, mode: str, start: float, stop: float, requested: float | None) -> float | None:
    if requested is not None:
        if not (np.isfinite(requested) and requested > 0):
            raise InputError(f"output interval must be a positive number of seconds, got {requested}")
        return float(requested)
    if mode == "cs":
        return None  # fmpy's choice from the FMU's default experiment
    from fmpy.util import auto_interval

    return auto_interval(stop - start)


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
) -> pd.DataFrame:
    """Simulate ``fmu`` in ``mode`` 'me' or 'cs'; returns the recorded variables.

    ``outputs`` defaults to the FMU's outputs; ``inputs`` is a structured array as made by
    :func:`input_signal`; ``progress`` is called with the simulation time at every output.
    ME integrates with CVode (BDF) at ``relative_tolerance`` (default 1e-5,
    or the FMU's default experiment). Its Jacobian: ``jacobian`` False (default) is CVode's finite
    differences, with which the regression references were made; None takes the FMU's exact
    one where the binary exports ``cablerobots_jacobian`` (builtin FMUs; the dense matrix in one
    call: much faster for large models), else the differences; True takes the FMU's exact one in
    any case (one directional derivative per state without that export). A failure
    raises :class:`SimulationError` naming the FMU's message and the time reached.
    Safe to call from several threads at once.
    """
    if mode not in MODES:
        raise InputError(f"unknown simulation mode {mode!r} (choose me or cs)")
    fmu = Path(fmu)
    md = read_description(fmu)  # once: large models have thousands of variables
    start_values = dict(start_values or {})
    _check_start_values(fmu, md, start_values)
    _check_outputs(fmu, md, outputs)
    _check_signal(fmu, md, inputs)
    experiment = md.defaultExperiment
    start_time = float(experiment.startTime) if experiment and experiment.startTime is not None else 0.0
    if stop_time is None:
        stop_time = float(experiment.stopTime) if experiment and experiment.stopTime is not None else start_time + 1.0
    if not (np.isfinite(stop_time) and stop_time > start_time):
        raise InputError(f"stop time must be a number above the start time {start_time:g} s, got {stop_time}")
    if relative_tolerance is None and mode == "me":  # CS: the FMU's own default
        relative_tolerance = float(experiment.tolerance) if experiment and experiment.tolerance else 1e-5
    if relative_tolerance is not None and not (np.isfinite(relative_tolerance) and 0 < relative_tolerance < 1):
        raise InputError(f"relative tolerance must be in (0, 1), got {relative_tolerance}")
    interval = _output_interval(md, mode, start_time, stop_time, output_interval)
    output = list(outputs) if outputs is not None else None
    step_finished = None if progress is None else (lambda time, recorder: progress(time) or True)
    log = _LogCollector()
    with _instance(fmu, md, mode, log) as instance:
        try:
            if mode == "me":
                result = _simulate_me(instance, md, inputs, start_values, start_time, stop_time, output, interval,
                                      relative_tolerance, step_finished, jacobian)
            else:
                interpolate = inputs is not None and _can_interpolate_inputs(md)
                result = _simulate_cs(instance, md, Path(instance.unzipDirectory), inputs, start_values, stop_time,
                                      output, interval, relative_tolerance, step_finished, interpolate)
        except _SolverFailure as failure:
            if isinstance(failure.cause, KeyboardInterrupt):
                raise KeyboardInterrupt from None
            raise _simulation_error(fmu, mode, log, failure.cause, failure.time) from None
        except CableRobotsError:
            raise
        except Exception as err:
            if not _is_fmpy_error(err):
                raise  # a bug, not a failing FMU: keep its traceback
            raise _simulation_error(fmu, mode, log, err, instance.time_reached) from None
    return pd.DataFrame({name: np.asarray(result[name], dtype=float) for name in result.dtype.names})


def _is_fmpy_error(err: Exception) -> bool:
    """fmpy reports failing FMI calls as FMICallException and its own checks as plain Exception."""
    from fmpy.fmi1 import FMICallException

    return type(err) in (Exception, RuntimeError) or isinstance(err, FMICallException)


def _first_line(err: BaseException) -> str:
    return (str(err).splitlines() or [type(err).__name__])[0]


def _simulation_error(fmu: Path, mode: str, log: _LogCollector, err: BaseException, time: float) -> SimulationError:
    reason = log.messages[-1] if log.messages else _first_line(err)
    return SimulationError(f"{fmu.name} ({mode}) failed at t = {time:.6g} s: {reason}")

