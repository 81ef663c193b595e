"""Cable interference along an FMU run: straight cables against the sagging ones.

From the variables the animation records (:func:`cablerobots.animation.recorded_variables`:
the pulley points, the lumped masses of every cable, the platform's position, rotation and
attachment points) two geometries of the same simulated run are checked with
:mod:`cablerobots.robot.interference`: straight segments from each attachment to its pulley
point (what the toolboxes check) and the polyline attachment -> lumped masses -> pulley point
(where the sagging cable of the model is). For every pair of cables the closest approach of
their axes and for every cable its signed distance to the platform's box (the box of the
attachment points, the first :data:`~cablerobots.robot.interference.DEFAULT_PLATFORM_SKIP_M`
of the cable left out); a clearance is that distance less the cable radii (two for a pair,
one for the platform), below zero the cables touch.

:func:`interference_summary` is the ``interference`` entry of a run's ``summary.json``,
:func:`interference_figure` draws ``fig_interference.png``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ..animation import check_recording
from ..robot.interference import (
    DEFAULT_PLATFORM_SKIP_M,
    InterferenceReport,
    PlatformBox,
    attachment_box,
    interference,
    sagging_cables,
    straight_cables,
)

FIGURE = "fig_interference.png"
GEOMETRIES = ("straight", "sagging")
# pairs drawn in the figure: the closest ones
_PAIRS_DRAWN = 4


@dataclass(frozen=True)
class RunInterference:
    """Both geometries of one run (:func:`run_interference`)."""

    time_s: np.ndarray
    straight: InterferenceReport
    sagging: InterferenceReport
    diameters_m: np.ndarray
    box: PlatformBox
    skip_m: float

    def report(self, geometry: str) -> InterferenceReport:
        return self.straight if geometry == "straight" else self.sagging

    def pair_clearance_m(self, geometry: str) -> np.ndarray:
        """(times, pairs): axis distance less the two cables' radii, m."""
        found = self.report(geometry)
        i, j = found.pairs[:, 0], found.pairs[:, 1]
        return found.pair_distance_m - 0.5 * (self.diameters_m[i] + self.diameters_m[j])

    def platform_clearance_m(self, geometry: str) -> np.ndarray:
        """(times, cables): signed distance to the box less the cable's radius, m."""
        return self.report(geometry).platform_distance_m - 0.5 * self.diameters_m


def run_interference(raw: pd.DataFrame, n_cables: int, nelm: int, diameters_m: ArrayLike,
                     skip_m: float = DEFAULT_PLATFORM_SKIP_M) -> RunInterference:
    """Both geometries from a recording of :func:`~cablerobots.animation.recorded_variables`
    (``time`` and the variables)."""
    check_recording(raw, n_cables, nelm, "interference")

    def columns(names: list[str]) -> np.ndarray:
        return raw[names].to_numpy(dtype=float)

    time = raw["time"].to_numpy(dtype=float)
    keep = np.concatenate([[True], np.diff(time) > 0])  # fmpy may record the start twice
    cables = range(1, n_cables + 1)
    anchors = columns([f"pulley[{i}].r[{k}]" for i in cables for k in (1, 2, 3)])[0].reshape(n_cables, 3)
    points = columns([f"platform.pP[{i},{k}]" for i in cables for k in (1, 2, 3)])[0].reshape(n_cables, 3)
    position = columns([f"platform.r[{k}]" for k in (1, 2, 3)])[keep]
    rotation = columns([f"platform.R[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)])[keep].reshape(-1, 3, 3)
    # the FMU numbers the elements from the pulley to the platform
    masses = columns([f"cable[{i}].cable.elm[{j}].mass.r[{k}]" for i in cables for j in range(1, nelm + 1)
                      for k in (1, 2, 3)])[keep].reshape(-1, n_cables, nelm, 3)[:, :, ::-1]
    attachments = position[:, None, :] + np.einsum("tij,cj->tci", rotation, points)
    box = attachment_box(points)
    diameters = np.broadcast_to(np.asarray(diameters_m, dtype=float), (n_cables,)).copy()
    found = {}
    for geometry, nodes in (("straight", straight_cables(attachments, anchors)),
                            ("sagging", sagging_cables(attachments, masses, anchors))):
        found[geometry] = interference(nodes, position, rotation, box, 0.0, skip_m=skip_m)
    return RunInterference(time[keep], found["straight"], found["sagging"], diameters, box, float(skip_m))


def _contact_time(time_s: np.ndarray, touching: np.ndarray) -> float:
    """Time during which ``touching`` holds, each sample standing for its interval."""
    if time_s.size < 2:
        return 0.0
    edges = np.concatenate([time_s[:1], 0.5 * (time_s[1:] + time_s[:-1]), time_s[-1:]])
    return float(np.sum(np.diff(edges)[touching]))


def _geometry_summary(run: RunInterference, geometry: str) -> dict:
    found = run.report(geometry)
    pair_clear = run.pair_clearance_m(geometry)
    platform_clear = run.platform_clearance_m(geometry)
    k, p = np.unravel_index(np.argmin(found.pair_distance_m), found.pair_distance_m.shape)
    kc, c = np.unravel_index(np.argmin(platform_clear), platform_clear.shape)
    return {
        "min_pair_distance_m": float(found.pair_distance_m[k, p]),
        "min_pair_clearance_m": float(pair_clear.min()),
        "closest_pair": (found.pairs[p] + 1).tolist(),
        "closest_pair_at_s": float(run.time_s[k]),
        "pair_contact_time_s": _contact_time(run.time_s, np.any(pair_clear < 0.0, axis=1)),
        "min_platform_distance_m": float(found.platform_distance_m[kc, c]),
        "min_platform_clearance_m": float(platform_clear.min()),
        "closest_cable_to_platform": int(c + 1),
        "closest_cable_to_platform_at_s": float(run.time_s[kc]),
        "platform_contact_time_s": _contact_time(run.time_s, np.any(platform_clear < 0.0, axis=1)),
    }


def interference_summary(run: RunInterference) -> dict:
    """The ``interference`` entry of summary.json: both geometries, their difference, every pair."""
    straight, sagging = run.straight, run.sagging
    pair_difference = sagging.pair_distance_m - straight.pair_distance_m
    platform_difference = sagging.platform_distance_m - straight.platform_distance_m
    pairs = []
    for p, (i, j) in enumerate(straight.pairs):
        pairs.append({"cables": [int(i + 1), int(j + 1)],
                      "straight_min_m": float(straight.pair_distance_m[:, p].min()),
                      "sagging_min_m": float(sagging.pair_distance_m[:, p].min()),
                      "max_abs_difference_m": float(np.max(np.abs(pair_difference[:, p])))})
    return {
        "cable_diameter_m": run.diameters_m.tolist(),
        "platform_box_centre_m": run.box.centre_m.tolist(),
        "platform_box_half_extents_m": run.box.half_extents_m.tolist(),
        "platform_skip_m": run.skip_m,
        "samples": int(run.time_s.size),
        "straight": _geometry_summary(run, "straight"),
        "sagging": _geometry_summary(run, "sagging"),
        "sagging_minus_straight": {
            "pair_distance_max_abs_m": float(np.max(np.abs(pair_difference))),
            "platform_distance_max_abs_m": float(np.max(np.abs(platform_difference))),
            "min_pair_distance_m": float(sagging.pair_distance_m.min() - straight.pair_distance_m.min()),
            "min_platform_distance_m": float(sagging.platform_distance_m.min()
                                             - straight.platform_distance_m.min()),
        },
        "pairs": pairs,
    }


def interference_figure(run: RunInterference, title: str, path: Path) -> Path:
    """Top: the closest pairs' axis distances over time, straight (dashed) and sagging (solid),
    and the contact distance; bottom: each geometry's smallest cable-platform distance."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..output import save_figure

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    closest = np.minimum(run.straight.pair_distance_m.min(axis=0), run.sagging.pair_distance_m.min(axis=0))
    floor = 1e-5  # a log axis; distances below 10 um are drawn there
    for n, p in enumerate(np.argsort(closest)[:_PAIRS_DRAWN]):
        i, j = run.straight.pairs[p] + 1
        colour = f"C{n}"
        top.semilogy(run.time_s, np.maximum(run.sagging.pair_distance_m[:, p], floor), color=colour, lw=1,
                     label=f"cables {i}-{j} sagging")
        top.semilogy(run.time_s, np.maximum(run.straight.pair_distance_m[:, p], floor), color=colour, lw=1,
                     ls="--", label=f"cables {i}-{j} straight")
    top.axhline(float(np.max(run.diameters_m)), color="k", ls=":", lw=1, label="contact (one diameter)")
    top.set_ylabel("closest approach of the axes (m)")
    top.set_title(title)
    top.legend(fontsize=7, ncol=2, loc="best")
    top.grid(alpha=0.3, which="both")
    for geometry, style in (("sagging", "-"), ("straight", "--")):
        bottom.plot(run.time_s, run.report(geometry).platform_distance_m.min(axis=1), "k", ls=style, lw=1,
                    label=f"{geometry} cables")
    bottom.axhline(0.5 * float(np.max(run.diameters_m)), color="tab:red", ls=":", lw=1, label="contact (radius)")
    bottom.set_ylabel(f"closest cable to the platform box (m)\n(first {run.skip_m * 100:g} cm left out)")
    bottom.set_xlabel("time (s)")
    bottom.legend(fontsize=7, loc="best")
    bottom.grid(alpha=0.3)
    return save_figure(fig, path)
