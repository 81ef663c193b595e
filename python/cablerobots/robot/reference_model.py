"""An independent numpy/scipy model of a cable robot (any :class:`CableRobot`), for checks and
benchmarks.

Written from the Modelica equations of ``modelica/CableRobots`` (Robots.CableRobot,
Cables.ExtensibleCable / IntermediateCable / ElementaryCable, Components.AxialSpringDamper /
BendingSpringDamper / PointMass, Platforms.RigidPlatform), not from the generated code: the
same physics, vectorised over the n cables and their nElm masses (each cable with its own
properties), integrated with scipy's ``solve_ivp`` (BDF with the Jacobian's sparsity pattern).
``cablerobots bench`` measures the CABLAR FMU against it (``speedup_vs_scipy``) and
tests/physics/test_reference_model.py compares the two for CABLAR and for other robots.

State vector (this module's own order): the positions of all cable masses (cable, mass, xyz),
their velocities, then the platform's centre of mass r_c, its velocity v, quaternion q (w, x, y,
z) and angular velocity w (platform frame). The outputs are those of the Modelica robot: the
pose of the platform frame's origin r = r_c - R·c and the tensions at the platform.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp
from scipy.sparse import csr_matrix

from ..stiffness import StiffnessRule, element_stiffness
from .cable_robot import CableRobot, robot_or_cablar

GRAVITY = np.array([0.0, 0.0, -9.81])
F_SMOOTH = 1e-3  # AxialSpringDamper.fSmooth, N
L_EPS = 1e-9  # AxialSpringDamper/BendingSpringDamper.lEps, m
K_NORM = 10.0  # RigidPlatform.kNorm, 1/s


def _rotation(q: np.ndarray) -> np.ndarray:
    """R(q/|q|), platform to world, as in RigidPlatform."""
    w, x, y, z = q / np.sqrt(q @ q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def _rotation_from_rpy_deg(rpy_deg: np.ndarray) -> np.ndarray:
    r, p, y = np.radians(rpy_deg)
    rz = np.array([[np.cos(y), -np.sin(y), 0], [np.sin(y), np.cos(y), 0], [0, 0, 1]])
    ry = np.array([[np.cos(p), 0, np.sin(p)], [0, 1, 0], [-np.sin(p), 0, np.cos(p)]])
    rx = np.array([[1, 0, 0], [0, np.cos(r), -np.sin(r)], [0, np.sin(r), np.cos(r)]])
    return rz @ ry @ rx


def _rpy_deg(rot: np.ndarray) -> np.ndarray:
    return np.degrees([np.arctan2(rot[2, 1], rot[2, 2]),
                       np.arctan2(-rot[2, 0], np.hypot(rot[2, 1], rot[2, 2])),
                       np.arctan2(rot[1, 0], rot[0, 0])])


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis: np.cross's arithmetic without its per-call overhead (moveaxis,
    broadcasting checks), which was a third of the right-hand side's time."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=-1)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.einsum("...k,...k->...", a, b)[..., None]


class ReferenceModel:
    """The equations of ``Robots.CableRobot`` as ``f(t, y)`` for the commanded lengths ``l_cmd(t)``
    and their rates, starting at rest with straight cables at the pose (rB_0, rpy_0) of the platform
    frame's origin (default the robot's home)."""

    def __init__(self, robot: CableRobot | None = None, *, n_elm: int | None = None,
                 rule: StiffnessRule | str | None = None, rB_0: np.ndarray | None = None,
                 rpy_0_deg: np.ndarray | None = None,
                 inputs: Callable[[float], tuple[np.ndarray, np.ndarray]] | None = None):
        robot = robot_or_cablar(robot)
        self.robot = robot
        # the structural choices of the FMU (export modifiers); default the robot's [cable]
        self.n_elm = robot.cable.n_elm if n_elm is None else int(n_elm)
        self.rule = StiffnessRule.of(robot.cable.stiffness_rule if rule is None else rule)
        self.inputs = inputs
        n = self.n_elm
        self.n_cables = robot.n_cables
        rB_0 = robot.home_position_m if rB_0 is None else np.asarray(rB_0, float)
        rpy_0_deg = robot.home_rpy_deg if rpy_0_deg is None else np.asarray(rpy_0_deg, float)
        cable = robot.cable
        self.anchors = robot.anchors_m
        self.centre = robot.centre_of_mass_m
        self.points = robot.attachments_m - self.centre  # attachments relative to the centre of mass
        self.inertia = robot.inertia_kg_m2
        self.m_platform = robot.mass_kg
        self.m_spec, self.d_axial = cable.m_spec_kg_m, cable.d_axial_n_s_m[:, None]
        self.c_rot, self.d_rot = cable.c_rot_n_m_rad[:, None, None], cable.d_rot_n_m_s_rad[:, None, None]
        r0 = _rotation_from_rpy_deg(np.asarray(rpy_0_deg, float))
        attach0 = np.asarray(rB_0, float) + robot.attachments_m @ r0.T
        self.l0 = np.linalg.norm(self.anchors - attach0, axis=1)  # CableRobot.l0
        self.ea = cable.axial_rigidity_n
        # masses start on the straight line from the anchor to the attachment point
        frac = np.arange(1, n + 1) / (n + 1)
        x0 = self.anchors[:, None, :] + frac[None, :, None] * (attach0 - self.anchors)[:, None, :]
        hr, hp, hy = np.radians(np.asarray(rpy_0_deg, float)) / 2
        q0 = np.array([np.cos(hr) * np.cos(hp) * np.cos(hy) + np.sin(hr) * np.sin(hp) * np.sin(hy),
                       np.sin(hr) * np.cos(hp) * np.cos(hy) - np.cos(hr) * np.sin(hp) * np.sin(hy),
                       np.cos(hr) * np.sin(hp) * np.cos(hy) + np.sin(hr) * np.cos(hp) * np.sin(hy),
                       np.cos(hr) * np.cos(hp) * np.sin(hy) - np.sin(hr) * np.sin(hp) * np.cos(hy)])
        centre0 = np.asarray(rB_0, float) + r0 @ self.centre
        self.y0 = np.concatenate([x0.ravel(), np.zeros(x0.size), centre0, np.zeros(3), q0, np.zeros(3)])
        self.inertia_inv = np.linalg.inv(self.inertia)

    @property
    def n_states(self) -> int:
        return self.y0.size

    def _split(self, y: np.ndarray):
        m = self.n_cables * self.n_elm * 3
        x = y[:m].reshape(self.n_cables, self.n_elm, 3)
        v = y[m:2 * m].reshape(self.n_cables, self.n_elm, 3)
        return x, v, y[2 * m:2 * m + 3], y[2 * m + 3:2 * m + 6], y[2 * m + 6:2 * m + 10], y[2 * m + 10:]

    def _forces(self, t: float, y: np.ndarray):
        """Node forces of every cable (pulley, masses, platform end) and the tensions."""
        n = self.n_elm
        x, v, r, vel, q, w = self._split(y)
        if self.inputs is None:
            raise ValueError("ReferenceModel needs inputs (the commanded lengths and rates) to be integrated")
        l_cmd, l_rate = self.inputs(t)
        rot = _rotation(q)
        attach = r + self.points @ rot.T
        v_attach = vel + _cross(w, self.points) @ rot.T
        nodes = np.concatenate([self.anchors[:, None], x, attach[:, None]], axis=1)
        node_v = np.concatenate([np.zeros((self.n_cables, 1, 3)), v, v_attach[:, None]], axis=1)
        # ExtensibleCable: l = l0 + deltaCable = lCmd, k = E A / l, kElm by the stiffness rule
        k_total = self.ea / l_cmd
        c = element_stiffness(k_total, n, self.rule)[:, None]
        l_rest = (l_cmd / (n + 1))[:, None]  # lRest0 + deltaCable/(nElm+1)
        l_rest_rate = (l_rate / (n + 1))[:, None]
        # AxialSpringDamper between consecutive nodes
        seg = nodes[:, 1:] - nodes[:, :-1]
        dv = node_v[:, 1:] - node_v[:, :-1]
        length = np.sqrt(np.einsum("ijk,ijk->ij", seg, seg) + L_EPS ** 2)
        e = seg / length[..., None]
        stretch = length - l_rest
        stretch_rate = np.einsum("ijk,ijk->ij", e, dv) - l_rest_rate
        cs = c * stretch
        root = np.sqrt(cs ** 2 + F_SMOOTH ** 2)
        taut = 0.5 * (1 + cs / root)
        f_total = 0.5 * (cs + root) + self.d_axial * stretch_rate * taut
        tension = taut * 0.5 * (f_total + np.sqrt(f_total ** 2 + F_SMOOTH ** 2))
        force = np.zeros_like(nodes)
        force[:, :-1] += tension[..., None] * e
        force[:, 1:] -= tension[..., None] * e
        # BendingSpringDamper at masses 1 .. nElm-1 (none at the pulley exit, a pin at the platform)
        if n >= 2:
            e1, e2 = e[:, :n - 1], e[:, 1:n]
            l1, l2 = length[:, :n - 1, None], length[:, 1:n, None]
            dv1, dv2 = dv[:, :n - 1], dv[:, 1:n]
            e1dot = (dv1 - e1 * _dot(e1, dv1)) / l1
            e2dot = (dv2 - e2 * _dot(e2, dv2)) / l2
            wb = e2dot - e1dot
            g1 = -self.c_rot * (e2 - e1 * _dot(e1, e2)) / l1 - self.d_rot * (wb - e1 * _dot(e1, wb)) / l1
            g2 = -self.c_rot * (e1 - e2 * _dot(e2, e1)) / l2 + self.d_rot * (wb - e2 * _dot(e2, wb)) / l2
            force[:, :n - 1] += g1
            force[:, 1:n] += g2 - g1
            force[:, 2:n + 1] -= g2
        return force, tension, rot, l_cmd

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        n = self.n_elm
        x, v, r, vel, q, w = self._split(y)
        force, _, rot, l_cmd = self._forces(t, y)
        m_elm = (self.m_spec * l_cmd / n)[:, None, None]
        acc = GRAVITY + force[:, 1:n + 1] / m_elm
        f_platform = force[:, n + 1]  # the last springs' pull on the attachment points
        moment = _cross(self.points, f_platform @ rot).sum(axis=0)
        dq = 0.5 * np.array([-q[1] * w[0] - q[2] * w[1] - q[3] * w[2],
                             q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                             q[0] * w[1] - q[1] * w[2] + q[3] * w[0],
                             q[0] * w[2] + q[1] * w[1] - q[2] * w[0]]) + K_NORM * (1 - q @ q) * q
        dw = self.inertia_inv @ (moment - _cross(w, self.inertia @ w))
        return np.concatenate([v.ravel(), acc.ravel(), vel, GRAVITY + f_platform.sum(axis=0) / self.m_platform,
                               dq, dw])

    def outputs(self, t: float, y: np.ndarray) -> dict[str, np.ndarray]:
        """Position of the platform frame's origin (m), roll-pitch-yaw (deg) and the tensions at the
        platform (N)."""
        _, tension, rot, _ = self._forces(t, y)
        _, _, r, _, _, _ = self._split(y)
        return {"r": r - rot @ self.centre, "rpy": _rpy_deg(rot), "T": tension[:, -1].copy()}

    def sparsity(self) -> csr_matrix:
        """Structural pattern of df/dy, from the connectivity of the equations.

        Node j of a cable is the pulley (j = 0, no state), mass j (1 <= j <= nElm) or the
        platform attachment (j = nElm + 1: r, v, q, w). A mass's acceleration depends on the
        nodes j-1 .. j+1 through the two axial springs and on j-2 .. j+2 through the bending
        springs at its neighbours; the platform's force and moment on the last mass of every
        cable and on its own states. (The pattern used to be found by perturbing the states at
        random points 1 mm off the start; there many stiff segments are slack, their entries
        vanish, and the finite-difference Jacobian missed entries of up to 2e6 at the
        platform: BDF then needed ~10^4 steps per 5 ms.)
        """
        n, cables = self.n_elm, self.n_cables
        m = cables * n * 3
        platform = np.arange(2 * m, 2 * m + 13)  # r, v, q, w
        vel, q, w = platform[3:6], platform[6:10], platform[10:13]
        pattern = np.zeros((self.n_states, self.n_states), dtype=bool)

        def node_states(c: int, j: int) -> np.ndarray:
            if j <= 0:
                return np.empty(0, dtype=int)
            if j > n:
                return platform
            first = (c * n + j - 1) * 3
            return np.concatenate([np.arange(first, first + 3), m + np.arange(first, first + 3)])

        reach = 2 if n >= 2 else 1
        for c in range(cables):
            for k in range(n):  # mass k is node k + 1
                first = (c * n + k) * 3
                pattern[np.arange(first, first + 3), m + np.arange(first, first + 3)] = True  # dx/dt = v
                columns = np.concatenate([node_states(c, j) for j in range(k + 1 - reach, k + 2 + reach)])
                pattern[np.ix_(m + np.arange(first, first + 3), columns)] = True
            last = np.concatenate([node_states(c, n), platform])
            pattern[np.ix_(np.concatenate([vel, w]), last)] = True
        pattern[platform[:3], vel] = True  # dr/dt = v
        pattern[np.ix_(q, np.concatenate([q, w]))] = True
        return csr_matrix(pattern)


def piecewise_linear_inputs(time_s: np.ndarray, l_cmd: np.ndarray, l_rate: np.ndarray):
    """``inputs(t)``: the commanded lengths and rates interpolated linearly between samples,
    as the FMU sees them through its input derivatives."""
    time_s = np.asarray(time_s, float)

    def at(t: float) -> tuple[np.ndarray, np.ndarray]:
        k = int(np.clip(np.searchsorted(time_s, t, side="right") - 1, 0, len(time_s) - 2))
        a = (t - time_s[k]) / (time_s[k + 1] - time_s[k])
        return (1 - a) * l_cmd[k] + a * l_cmd[k + 1], (1 - a) * l_rate[k] + a * l_rate[k + 1]

    return at


def simulate(model: ReferenceModel, t_out: np.ndarray, rtol: float = 1e-6, atol: float = 1e-9,
             method: str = "BDF"):
    """scipy's ``method`` (BDF, or Radau) over ``t_out`` (first = start); returns the outputs at
    ``t_out`` and the scipy result."""
    sol = solve_ivp(model.rhs, (float(t_out[0]), float(t_out[-1])), model.y0, method=method, t_eval=t_out,
                    rtol=rtol, atol=atol, jac_sparsity=model.sparsity())
    if not sol.success:
        raise RuntimeError(f"scipy {method} failed: {sol.message}")
    outs = [model.outputs(t, sol.y[:, k]) for k, t in enumerate(sol.t)]
    return {key: np.array([o[key] for o in outs]) for key in outs[0]}, sol


def deviation(outputs: dict[str, np.ndarray], fmu_result) -> dict[str, float]:
    """Largest differences from an FMU result table (columns r[i], rpy[i], T[i]) at the same times:
    platform position (mm), orientation (deg) and tension (N)."""
    n = min(len(outputs["r"]), len(fmu_result))
    r = fmu_result[[f"r[{i}]" for i in (1, 2, 3)]].to_numpy()[:n]
    rpy = fmu_result[[f"rpy[{i}]" for i in (1, 2, 3)]].to_numpy()[:n]
    tension = fmu_result[[f"T[{i}]" for i in range(1, outputs["T"].shape[1] + 1)]].to_numpy()[:n]
    return {"position_mm": float(np.max(np.abs(outputs["r"][:n] - r))) * 1e3,
            "orientation_deg": float(np.max(np.abs(outputs["rpy"][:n] - rpy))),
            "tension_n": float(np.max(np.abs(outputs["T"][:n] - tension)))}
