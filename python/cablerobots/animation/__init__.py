"""Animations of cable-robot runs: an interactive 3-D page and a GIF/MP4 for slides, drawn from
generic run data (:class:`RunScene`) so that any robot of the library can be animated."""

from __future__ import annotations

from pathlib import Path

from .page import write_page
from .scene import RunScene, check_recording, exaggerate_sag, recorded_variables, scene_from_recording
from .video import write_video

__all__ = ["RunScene", "check_recording", "exaggerate_sag", "recorded_variables", "scene_from_recording",
           "write_animation", "write_page", "write_video"]

DEFAULT_SPEED = 5.0
DEFAULT_SAG_FACTOR = 10.0


def write_animation(scene: RunScene, out: Path, speed: float = DEFAULT_SPEED, video: str = "gif",
                    sag_factor: float = DEFAULT_SAG_FACTOR, description: str = "") -> list[Path]:
    """``animation.html`` and ``animation.<video>`` (gif or mp4) in ``out``; returns their paths."""
    out = Path(out)
    return [write_page(scene, out / "animation.html", speed, sag_factor, description=description),
            write_video(scene, out / f"animation.{video}", speed, sag_factor=sag_factor)]
