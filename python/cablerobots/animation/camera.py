"""The view of an animation: an orbiting perspective camera around the robot, z up. The page's
script (page.js) has the same camera and the same fit; the video uses this one."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

DEFAULT_AZIMUTH_DEG = 28.0  # from +x, turned towards +y: the planar robot seen slightly from the side
DEFAULT_ELEVATION_DEG = 14.0
FOCAL = 2.4  # in units of half the image height (a vertical field of view of ~45 degrees)
MARGIN = 1.08
LEGEND_PX = 90  # the strip on the right that holds the tension scale


def floor_grid(anchors_m: np.ndarray) -> tuple[float, float, float, float, float]:
    """The floor drawn under the robot: x0, x1, y0, y1 (whole metres around the anchors, 1 m
    more in x) and its height z (0, or lower where an anchor is below 0)."""
    low, high = anchors_m.min(axis=0), anchors_m.max(axis=0)
    return (float(np.floor(low[0] - 1)), float(np.ceil(high[0] + 1)), float(np.floor(low[1])),
            float(np.ceil(high[1])), float(min(0.0, low[2])))


def view_points(anchors_m: np.ndarray, platform_path_m: np.ndarray) -> np.ndarray:
    """What the view must hold: the anchors, the floor's corners and the platform's path."""
    x0, x1, y0, y1, z = floor_grid(anchors_m)
    corners = np.array([[x0, y0, z], [x0, y1, z], [x1, y0, z], [x1, y1, z]])
    return np.concatenate([anchors_m, corners, platform_path_m[:: max(1, len(platform_path_m) // 50)]])


@dataclass(frozen=True)
class Camera:
    """Looks at ``target`` from ``distance`` m, at ``azimuth_deg`` about z (0: from +x) and
    ``elevation_deg`` above the horizon."""

    target: np.ndarray
    distance: float
    azimuth_deg: float = DEFAULT_AZIMUTH_DEG
    elevation_deg: float = DEFAULT_ELEVATION_DEG
    # basis(), kept: projected thousands of times per video (not an argument, not compared or shown)
    _basis: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_basis", self.basis())

    def basis(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Eye position and the right, up and forward unit vectors."""
        az, el = np.radians(self.azimuth_deg), np.radians(self.elevation_deg)
        back = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
        eye = np.asarray(self.target, dtype=float) + self.distance * back
        forward = -back
        right = np.cross(forward, [0.0, 0.0, 1.0])
        right /= np.linalg.norm(right)
        return eye, right, np.cross(right, forward), forward

    def project(self, points: np.ndarray, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
        """Pixel coordinates (..., 2) and depth (...) of world points (..., 3)."""
        eye, right, up, forward = self._basis
        d = np.asarray(points, dtype=float) - eye
        depth = np.maximum(d @ forward, 1e-6)
        scale = FOCAL * height / 2
        return np.stack([width / 2 + scale * (d @ right) / depth, height / 2 - scale * (d @ up) / depth],
                        axis=-1), depth


def fitted_camera(points_m: np.ndarray, width: int, height: int, azimuth_deg: float = DEFAULT_AZIMUTH_DEG,
                  elevation_deg: float = DEFAULT_ELEVATION_DEG) -> Camera:
    """A camera on the centre of the points' bounding box, as close as it can be with every point
    in the image (and a margin)."""
    points = np.asarray(points_m, dtype=float).reshape(-1, 3)
    low, high = points.min(axis=0), points.max(axis=0)
    camera = Camera((low + high) / 2, max(2.0 * float(np.linalg.norm(high - low)), 1.0), azimuth_deg, elevation_deg)
    for _ in range(30):  # the fill grows about linearly with 1/distance: a fixed-point iteration
        pixels, _ = camera.project(points, width, height)
        fill = max(np.max(np.abs(pixels[:, 0] - width / 2)) / (width / 2),
                   np.max(np.abs(pixels[:, 1] - height / 2)) / (height / 2))
        camera = replace(camera, distance=camera.distance * fill * MARGIN)
    return camera
