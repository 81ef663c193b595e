"""The CVode driver of Model Exchange runs: fmpy's CVodeSolver with what the runs here need.

It applies the continuous inputs at every right-hand side evaluation (fmpy's never does),
keeps the first failure of a callback (ctypes would print and drop a Python exception), takes
up to MAX_SOLVER_STEPS internal steps per output interval instead of fmpy's 500 (stiff cables
released from an unstretched start made fmpy fail: "mxstep steps taken before reaching
tout"), and, on request, uses the FMU's exact Jacobian: ``cablerobots_jacobian`` of a builtin
FMU (the dense matrix in one call), else one directional derivative per state.

The callbacks CVode makes at every evaluation are lean: C function types with plain pointers
(no ctypes objects made per call), raw FMI calls (status checked here), and the inputs set as
in fmpy (:class:`~.inputs.ContinuousInputs`) only when the time changes.
"""

from __future__ import annotations

import json
import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from ctypes import CFUNCTYPE, POINTER, addressof, byref, c_double, c_int, c_long, c_size_t, c_uint, c_void_p, cast

import numpy as np
from fmpy.simulation import Input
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

from ..errors import SimulationError
from .failures import SolverFailure, fmi_error
from .inputs import ContinuousInputs
from .instance import raw_function

# CVode's internal steps allowed between two output points (fmpy: 500). Stiff cables, slack
# and snap-taut transitions need many small steps; the limit only stops a run that is stuck.
MAX_SOLVER_STEPS = 200_000
# CVode's highest BDF order: CVode's own 5. Order 3 is stable closer to the imaginary axis and
# halves CABLAR's steps (2 s of Table 4: 2 319 against 4 984), but at the same tolerance its
# error is about 10x larger (Examples.PayOut at rtol 1e-8: tension 0.057 N from an rtol 1e-12
# run, against 0.005 N at order 5), which moved the examples out of their regression tubes.
MAX_BDF_ORDER = 5

# C types with plain pointers: ctypes hands the callback ints, not N_Vector objects
_RHS_TYPE = CFUNCTYPE(c_int, realtype, c_void_p, c_void_p, c_void_p)
_JACOBIAN_TYPE = CFUNCTYPE(c_int, realtype, c_void_p, c_void_p, c_void_p, c_void_p, c_void_p, c_void_p, c_void_p)


def _function(library, name: str, argtypes: list, restype=c_int):
    f = library[name]  # [] makes a new function object: fmpy's keep their argtypes
    f.argtypes, f.restype = argtypes, restype
    return f


_cvode_init = _function(sundials_cvode, "CVodeInit", [c_void_p, _RHS_TYPE, realtype, c_void_p])
_root_init = _function(sundials_cvode, "CVodeRootInit", [c_void_p, c_int, _RHS_TYPE])
_set_jacobian = _function(sundials_cvode, "CVodeSetJacFn", [c_void_p, _JACOBIAN_TYPE])
_set_max_order = _function(sundials_cvode, "CVodeSetMaxOrd", [c_void_p, c_int])
_array_pointer = _function(sundials_core, "N_VGetArrayPointer", [c_void_p], c_void_p)
_matrix_data = _function(sundials_sunmatrixdense, "SUNDenseMatrix_Data", [c_void_p], c_void_p)
# CVode's counters of a run (CVodeDriver.statistics()), by name
_COUNTERS = {name: _function(sundials_cvode, cvode_name, [c_void_p, POINTER(c_long)]) for name, cvode_name in (
    ("steps", "CVodeGetNumSteps"), ("rhs", "CVodeGetNumRhsEvals"), ("jacobians", "CVodeGetNumJacEvals"),
    ("rhs_fd_jacobian", "CVodeGetNumLinRhsEvals"), ("lu_factorisations", "CVodeGetNumLinSolvSetups"),
    ("error_test_fails", "CVodeGetNumErrTestFails"), ("newton_iterations", "CVodeGetNumNonlinSolvIters"),
    ("newton_failures", "CVodeGetNumNonlinSolvConvFails"), ("root_evals", "CVodeGetNumGEvals"))}


def _check(status: int, name: str) -> None:
    if status != 0:
        raise SimulationError(f"CVode setup failed: {name} returned {status}")


def dense_jacobian(model):
    """The FMU's ``cablerobots_jacobian`` (dense df/dx in one call, see export/c/fmu_me.c) as a
    ctypes function, or None when its binary has none (an OpenModelica FMU, an older build)."""
    try:
        function = model.dll["cablerobots_jacobian"]  # [] makes a new function object
    except AttributeError:
        return None
    function.argtypes, function.restype = [c_void_p, c_void_p], c_int
    return function


class CVodeDriver(CVodeSolver):
    """fmpy's CVodeSolver (BDF, dense LU, tolerances from the nominals) with the callback types
    above, the inputs applied in the right-hand side, and the FMU's Jacobian on request."""

    def __init__(self, model, md, inputs: Input, start_time: float, stop_time: float, relative_tolerance: float,
                 jacobian: bool | None):
        """``jacobian``: False for CVode's finite differences, None for the FMU's when it has
        cablerobots_jacobian, True for the FMU's in any case."""
        self.failure: tuple[float, BaseException] | None = None
        self.interrupted: list = []  # Ctrl-C received (see interrupts_deferred)
        self.input_event_time = -np.inf
        self.get_x, self.set_x = model.getContinuousStates, model.setContinuousStates
        self.get_dx, self.get_z = model.getDerivatives, model.getEventIndicators
        self.get_nominals, self.set_time = model.getNominalsOfContinuousStates, model.setTime
        self.input, self.error_info, self.reltol = inputs, None, relative_tolerance
        self._inputs = ContinuousInputs(model, inputs)
        self._input_key: tuple[float, bool] | None = None  # (time, after_event) of the inputs last set by a callback
        self._component = model.component
        self._raw_set_time = raw_function(model, "fmi2SetTime", [c_void_p, c_double])
        self._raw_set_x = raw_function(model, "fmi2SetContinuousStates", [c_void_p, c_void_p, c_size_t])
        self._raw_get_dx = raw_function(model, "fmi2GetDerivatives", [c_void_p, c_void_p, c_size_t])
        self.discrete = md.numberOfContinuousStates == 0
        self.nx = 1 if self.discrete else md.numberOfContinuousStates  # a dummy state (as fmpy)
        self.nz = md.numberOfEventIndicators
        self.sunctx = SUNContext()
        _check(SUNContext_Create(SUN_COMM_NULL, byref(self.sunctx)), "SUNContext_Create")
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
        self.f_, self.g_ = _RHS_TYPE(self.f), _RHS_TYPE(self.g)  # members: kept from the GC
        self.ehfun_ = SUNErrHandlerFn(self.ehfun)
        _check(_cvode_init(self.cvode_mem, self.f_, start_time, self.x), "CVodeInit")
        _check(CVodeSVtolerances(self.cvode_mem, relative_tolerance, self.abstol), "CVodeSVtolerances")
        _check(_root_init(self.cvode_mem, self.nz, self.g_), "CVodeRootInit")
        self.A = SUNDenseMatrix(self.nx, self.nx, self.sunctx)
        self.LS = SUNLinSol_Dense(self.x, self.A, self.sunctx)
        _check(CVodeSetLinearSolver(self.cvode_mem, self.LS, self.A), "CVodeSetLinearSolver")
        _check(CVodeSetMaxStep(self.cvode_mem, (stop_time - start_time) / 50.0), "CVodeSetMaxStep")
        _check(CVodeSetMaxNumSteps(self.cvode_mem, MAX_SOLVER_STEPS), "CVodeSetMaxNumSteps")
        _check(_set_max_order(self.cvode_mem, MAX_BDF_ORDER), "CVodeSetMaxOrd")
        _check(CVodeSetNoInactiveRootWarn(self.cvode_mem), "CVodeSetNoInactiveRootWarn")
        _check(SUNContext_PushErrHandler(self.sunctx, self.ehfun_, None), "SUNContext_PushErrHandler")
        self.jacobian_path: str | None = None  # 'dense' (cablerobots_jacobian), 'columns', None: CVode's differences
        dense = dense_jacobian(model)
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
            raise fmi_error("fmi2SetTime", status)
        after_event = t <= self.input_event_time
        if self._input_key != (t, after_event):
            self._input_key = None  # unknown while being set (a failure leaves it so)
            self._inputs.apply(t, after_event)
            self._input_key = (t, after_event)
        if not self.discrete:
            status = self._raw_set_x(self._component, _array_pointer(y), self.nx)
            if status > 1:
                raise fmi_error("fmi2SetContinuousStates", status)

    def f(self, t, y, ydot, user_data):
        try:
            self._apply(t, y)
            if self.discrete:
                np.ctypeslib.as_array(cast(_array_pointer(ydot), POINTER(c_double)), (self.nx,))[:] = 0.0
            else:
                status = self._raw_get_dx(self._component, _array_pointer(ydot), self.nx)
                if status > 1:
                    raise fmi_error("fmi2GetDerivatives", status)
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
        self._directional = raw_function(model, "fmi2GetDirectionalDerivative",
                                         [c_void_p, c_void_p, c_size_t, c_void_p, c_size_t, c_void_p, c_void_p])
        self.jacobian_ = _JACOBIAN_TYPE(self.jacobian)
        if _set_jacobian(self.cvode_mem, self.jacobian_) != 0:
            raise SimulationError("CVode refused the FMU's Jacobian")

    def jacobian(self, t, y, fy, matrix, user_data, tmp1, tmp2, tmp3):
        """Dense df/dx into CVode's matrix (column-major, leading dimension nx)."""
        try:
            self._apply(t, y)
            first = _matrix_data(matrix)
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
                    raise fmi_error("fmi2GetDirectionalDerivative", status)
            return 0
        except BaseException as err:
            return self._fail(t, err)

    def statistics(self) -> dict[str, int]:
        """CVode's counters since the start (steps, right-hand sides, Jacobians, ...); the
        resets at events restart none of them."""
        out = {}
        for name, counter in _COUNTERS.items():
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
            raise SolverFailure(*self.failure)
        if flag == CV_ROOT_RETURN:
            CVodeGetRootInfo(self.cvode_mem, np.ctypeslib.as_ctypes(roots))
        elif flag < 0:
            message = self.error_info[3] if self.error_info else f"CVode flag {flag}"
            raise SolverFailure(t_ret.value, RuntimeError(f"CVode: {message}"))
        return flag > 0, roots, t_ret.value

    def reset(self, time):
        self._input_key = None
        super().reset(time)


@contextmanager
def interrupts_deferred() -> Iterator[list]:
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


def append_statistics(counters: dict, time: float) -> None:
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
