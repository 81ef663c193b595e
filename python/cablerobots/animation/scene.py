"""What an animation of a cable-robot run shows, independent of the robot: the pulleys, each
cable as the polyline from its pulley through its lumped masses to the platform, the platform
as a box, and the cable tensions, frame by frame.

:func:`recorded_variables` names what to record of an FMU built from the library's components
(``pulley[i]``, ``cable[i]`` (ExtensibleCable), ``platform`` (RigidPlatform)), and
:func:`scene_from_recording` turns such a recording into a :class:`RunScene`; any other source
builds a :class:`RunScene` from its arrays directly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..errors import InputError


@dataclass(frozen=True)
class RunScene:
    """A run to animate; positions in m in the world frame (z up), times in s.

    ``cables_m`` holds, per frame and cable, the polyline pulley → lumped masses → attachment
    point (every cable the same number of points); ``platform_rotation`` maps platform-frame
    vectors to the world frame; ``box_min_m``/``box_max_m`` are the platform box's corners in
    the platform frame.
    """

    time_s: np.ndarray  # (frames,)
    anchors_m: np.ndarray  # (cables, 3)
    cables_m: np.ndarray  # (frames, cables, points, 3)
    platform_position_m: np.ndarray  # (frames, 3)
    platform_rotation: np.ndarray  # (frames, 3, 3)
    box_min_m: np.ndarray  # (3,)
    box_max_m: np.ndarray  # (3,)
    tensions_n: np.ndarray  # (frames, cables)
    title: str = "cable robot"

    def __post_init__(self) -> None:
        frames, cables = len(self.time_s), len(self.anchors_m)
        shapes = {"anchors_m": (cables, 3), "platform_position_m": (frames, 3),
                  "platform_rotation": (frames, 3, 3), "box_min_m": (3,), "box_max_m": (3,),
                  "tensions_n": (frames, cables)}
        for name, shape in shapes.items():
            if np.shape(getattr(self, name)) != shape:
                raise InputError(f"animation: {name} has shape {np.shape(getattr(self, name))}, expected {shape}")
        if np.ndim(self.cables_m) != 4 or np.shape(self.cables_m)[:2] != (frames, cables) \
                or np.shape(self.cables_m)[3] != 3 or np.shape(self.cables_m)[2] < 2:
            raise InputError(f"animation: cables_m has shape {np.shape(self.cables_m)}, "
                             f"expected ({frames}, {cables}, points >= 2, 3)")
        if frames < 2 or np.any(np.diff(self.time_s) <= 0):
            raise InputError("animation: needs at least two frames at increasing times")
        for name in ("cables_m", "platform_position_m", "platform_rotation", "tensions_n", "anchors_m"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise InputError(f"animation: {name} has non-finite values")

    @property
    def duration_s(self) -> float:
        return float(self.time_s[-1] - self.time_s[0])

    def box_corners_m(self) -> np.ndarray:
        """The platform box's eight corners in the world frame, (frames, 8, 3); corner k has
        bit 0/1/2 set where it takes the max along x/y/z."""
        bits = np.array([[(k >> axis) & 1 for axis in range(3)] for k in range(8)], dtype=bool)
        local = np.where(bits, self.box_max_m, self.box_min_m)  # (8, 3)
        return self.platform_position_m[:, None, :] + np.einsum("fij,kj->fki", self.platform_rotation, local)

    def resampled(self, interval_s: float) -> RunScene:
        """The scene at a uniform ``interval_s`` (linear interpolation; the rotation
        re-orthonormalised), for a page or a video of sensible size."""
        if not (np.isfinite(interval_s) and interval_s > 0):
            raise InputError(f"animation: the frame interval must be positive, got {interval_s}")
        t0, t1 = float(self.time_s[0]), float(self.time_s[-1])
        count = max(2, int(np.floor((t1 - t0) / interval_s + 1e-9)) + 1)
        times = t0 + interval_s * np.arange(count)
        times[-1] = min(times[-1], t1)

        def along(values: np.ndarray) -> np.ndarray:
            flat = values.reshape(len(self.time_s), -1)
            out = np.column_stack([np.interp(times, self.time_s, flat[:, j]) for j in range(flat.shape[1])])
            return out.reshape((count,) + values.shape[1:])

        rotation = np.array([_orthonormal(r) for r in along(self.platform_rotation)])
        return RunScene(times, self.anchors_m, along(self.cables_m), along(self.platform_position_m), rotation,
                        self.box_min_m, self.box_max_m, along(self.tensions_n), self.title)


def _orthonormal(matrix: np.ndarray) -> np.ndarray:
    u, _, vt = np.linalg.svd(matrix)
    return u @ vt


def exaggerate_sag(cables_m: np.ndarray, factor: float) -> np.ndarray:
    """Each cable's points moved away from its chord (pulley to attachment point) by ``factor``
    times their distance from it: the sag drawn larger, the end points unchanged."""
    start, end = cables_m[..., :1, :], cables_m[..., -1:, :]
    chord = end - start
    length2 = np.maximum(np.sum(chord * chord, axis=-1, keepdims=True), 1e-300)
    along = np.sum((cables_m - start) * chord, axis=-1, keepdims=True) / length2
    on_chord = start + along * chord
    return on_chord + factor * (cables_m - on_chord)


def recorded_variables(cables: int, elements: int) -> list[str]:
    """The variables of a library-built robot an animation needs: pulley positions, lumped-mass
    positions, platform position, rotation and attachment points (platform frame), tensions."""
    names = [f"pulley[{i}].r[{k}]" for i in range(1, cables + 1) for k in (1, 2, 3)]
    names += [f"cable[{i}].cable.elm[{j}].mass.r[{k}]"
              for i in range(1, cables + 1) for j in range(1, elements + 1) for k in (1, 2, 3)]
    names += [f"platform.r[{k}]" for k in (1, 2, 3)]
    names += [f"platform.R[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]
    names += [f"platform.pP[{i},{k}]" for i in range(1, cables + 1) for k in (1, 2, 3)]
    names += [f"cable[{i}].T" for i in range(1, cables + 1)]
    return names


def check_recording(frame: pd.DataFrame, cables: int, elements: int, what: str) -> None:
    """Refuse a recording that lacks ``time`` or one of :func:`recorded_variables`, naming the
    first missing ones; ``what`` (animation, interference) says who needed them."""
    missing = [n for n in ["time"] + recorded_variables(cables, elements) if n not in frame.columns]
    if missing:
        raise InputError(f"{what}: the recording lacks {', '.join(missing[:3])}"
                         + (f" and {len(missing) - 3} more" if len(missing) > 3 else ""))


def scene_from_recording(frame: pd.DataFrame, cables: int, elements: int, title: str) -> RunScene:
    """A :class:`RunScene` from a recording of :func:`recorded_variables` (column ``time`` and
    the variables by name). The platform box spans the attachment points in the platform frame."""
    check_recording(frame, cables, elements, "animation")

    def columns(names: list[str]) -> np.ndarray:
        return frame[names].to_numpy(dtype=float)

    time = frame["time"].to_numpy(dtype=float)
    first = frame.iloc[0]
    anchors = np.array([[first[f"pulley[{i}].r[{k}]"] for k in (1, 2, 3)] for i in range(1, cables + 1)])
    points = np.array([[first[f"platform.pP[{i},{k}]"] for k in (1, 2, 3)] for i in range(1, cables + 1)])
    position = columns([f"platform.r[{k}]" for k in (1, 2, 3)])
    rotation = columns([f"platform.R[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]).reshape(-1, 3, 3)
    masses = columns([f"cable[{i}].cable.elm[{j}].mass.r[{k}]" for i in range(1, cables + 1)
                      for j in range(1, elements + 1) for k in (1, 2, 3)]).reshape(-1, cables, elements, 3)
    attachments = position[:, None, :] + np.einsum("fij,cj->fci", rotation, points)
    polylines = np.concatenate([np.broadcast_to(anchors, (len(time), cables, 3))[:, :, None, :], masses,
                                attachments[:, :, None, :]], axis=2)
    tensions = columns([f"cable[{i}].T" for i in range(1, cables + 1)])
    # unique times only: fmpy records the start twice when an event iteration happens there
    keep = np.concatenate([[True], np.diff(time) > 0])
    return RunScene(time[keep], anchors, polylines[keep], position[keep], rotation[keep], points.min(axis=0),
                    points.max(axis=0), tensions[keep], title)
