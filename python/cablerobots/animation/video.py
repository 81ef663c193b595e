"""The animation as a video for slides: a GIF (Pillow) or an MP4 (ffmpeg, where installed),
drawn with Pillow in the page's view (:mod:`.camera`), sped up by a chosen factor."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import numpy as np

from ..errors import InputError, ToolUnavailableError
from .camera import LEGEND_PX, fitted_camera, floor_grid, view_points
from .page import SLACK_TENSION_N, colormap_stops, tension_range, tension_ticks
from .scene import RunScene, exaggerate_sag

SUPERSAMPLE = 2  # drawn at twice the size and scaled down: smooth lines without antialiasing
FACES = ((0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5))


def _font(size: int):
    from matplotlib import font_manager
    from PIL import ImageFont

    return ImageFont.truetype(font_manager.findfont("DejaVu Sans"), size)


def pulley_labels(pixels: np.ndarray, distance: float) -> list[tuple[tuple[float, float], str]]:
    """One label per spot: pulleys closer than ``distance`` pixels in the view share it ("1,2")."""
    groups: list[tuple[tuple[float, float], list[int]]] = []
    for c, (x, y) in enumerate(pixels):
        near = next((g for g in groups if np.hypot(g[0][0] - x, g[0][1] - y) < distance), None)
        if near:
            near[1].append(c + 1)
        else:
            groups.append(((float(x), float(y)), [c + 1]))
    return [(xy, ",".join(map(str, names))) for xy, names in groups]


def _colour(value: float, low: float, high: float, stops: np.ndarray) -> tuple[int, int, int]:
    u = min(max((value - low) / (high - low), 0.0), 1.0) * (len(stops) - 1)
    i = min(int(u), len(stops) - 2)
    red, green, blue = (int(round(c)) for c in stops[i] + (stops[i + 1] - stops[i]) * (u - i))
    return red, green, blue


class _Renderer:
    def __init__(self, scene: RunScene, width: int, height: int, sag_factor: float, speed: float):
        self.scene, self.sag_factor, self.speed = scene, sag_factor, speed
        self.w, self.h, s = width * SUPERSAMPLE, height * SUPERSAMPLE, SUPERSAMPLE
        self.s = s
        self.scene_w = self.w - LEGEND_PX * s  # the tension scale has the strip on the right
        self.camera = fitted_camera(view_points(scene.anchors_m, scene.platform_position_m), self.scene_w, self.h)
        self.low, self.high = tension_range(scene)
        self.stops = np.array(colormap_stops(), dtype=float)
        self.font, self.big = _font(13 * s), _font(16 * s)
        self.anchors_px, _ = self.px(scene.anchors_m)
        self.background = self._background()
        self.path_px, _ = self.camera.project(scene.platform_position_m, self.w, self.h)
        self.corners = scene.box_corners_m()
        self.cables = exaggerate_sag(scene.cables_m, sag_factor) if sag_factor != 1 else scene.cables_m

    def px(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.camera.project(points, self.scene_w, self.h)

    def _background(self):
        from PIL import Image, ImageDraw

        image = Image.new("RGB", (self.w, self.h), "white")
        draw = ImageDraw.Draw(image)
        anchors, s = self.scene.anchors_m, self.s
        x0, x1, y0, y1, z = floor_grid(anchors)
        for x in np.arange(x0, x1 + 1):
            ends, _ = self.px(np.array([[x, y0, z], [x, y1, z]]))
            draw.line([tuple(p) for p in ends], fill=(214, 218, 224), width=s)
        for y in np.arange(y0, y1 + 1):
            ends, _ = self.px(np.array([[x0, y, z], [x1, y, z]]))
            draw.line([tuple(p) for p in ends], fill=(214, 218, 224), width=s)
        for a in anchors:
            ends, _ = self.px(np.array([[a[0], a[1], z], a]))
            draw.line([tuple(p) for p in ends], fill=(154, 163, 173), width=s)
        for (x, y), names in pulley_labels(self.anchors_px, 14 * s):
            draw.text((x + 8 * s, y - 8 * s), names, fill=(34, 34, 34), font=self.font, anchor="ls")
        # the tension scale
        draw.rectangle([self.scene_w, 0, self.w, self.h], fill=(247, 248, 250))
        bar_x, bar_y, bar_w, bar_h = self.w - 72 * s, 24 * s, 14 * s, int(self.h * 0.55)
        for i in range(bar_h):
            value = self.high - (self.high - self.low) * i / bar_h
            draw.line([(bar_x, bar_y + i), (bar_x + bar_w, bar_y + i)],
                      fill=_colour(value, self.low, self.high, self.stops))
        draw.rectangle([bar_x, bar_y, bar_x + bar_w, bar_y + bar_h], outline=(85, 85, 85), width=s)
        for value in tension_ticks(self.scene):
            draw.text((bar_x + bar_w + 5 * s, bar_y + bar_h * (self.high - value) / (self.high - self.low)),
                      f"{value:g}", fill=(34, 34, 34), font=self.font, anchor="lm")
        draw.text((bar_x - 14 * s, bar_y + bar_h + 10 * s), "tension", fill=(34, 34, 34), font=self.font)
        draw.text((bar_x - 2 * s, bar_y + bar_h + 28 * s), "(N)", fill=(34, 34, 34), font=self.font)
        draw.text((16 * s, self.h - 40 * s), self.scene.title, fill=(34, 34, 34), font=self.font)
        return image

    def frame(self, index: int):
        from PIL import ImageDraw

        image = self.background.copy()
        draw = ImageDraw.Draw(image, "RGBA")
        s, scene = self.s, self.scene
        if index > 0:
            draw.line([tuple(p) for p in self.path_px[: index + 1]], fill=(60, 90, 140, 90), width=2 * s)
        items = []
        for c in range(scene.cables_m.shape[1]):
            pts, depth = self.px(self.cables[index, c])
            items.append((float(depth.mean()), "cable", pts, float(scene.tensions_n[index, c])))
        corners, depth = self.px(self.corners[index])
        for face in FACES:
            items.append((float(depth[list(face)].mean()), "face", corners[list(face)], 0.0))
        for _, kind, pts, value in sorted(items, key=lambda item: -item[0]):
            xy = [tuple(p) for p in pts]
            if kind == "face":
                draw.polygon(xy, fill=(150, 160, 178, 140), outline=(59, 68, 82))
                continue
            slack = value < SLACK_TENSION_N
            draw.line(xy, fill=_colour(value, self.low, self.high, self.stops), width=(2 if slack else 3) * s,
                      joint="curve")
            for x, y in xy[1:-1]:
                r = 2.5 * s
                draw.ellipse([x - r, y - r, x + r, y + r], fill=(34, 34, 34))
        for x, y in self.anchors_px:
            r = 6 * s
            draw.ellipse([x - r, y - r, x + r, y + r], fill="white", outline=(34, 34, 34), width=s)
        draw.text((16 * s, 14 * s), f"t = {scene.time_s[index]:.2f} s", fill=(34, 34, 34), font=self.big)
        sag = "true scale" if self.sag_factor == 1 else f"sag drawn \u00d7{self.sag_factor:g}"
        draw.text((16 * s, 38 * s), f"played {self.speed:g}\u00d7 real time; {sag}", fill=(34, 34, 34),
                  font=self.font)
        return image.reduce(s)  # a box filter: fast, and as smooth as bicubic at an integer factor


def _palette(first, stops: np.ndarray):
    """A 255-colour palette from the first frame and every tension colour (cables change colour)."""
    from PIL import Image

    strip = Image.new("RGB", (first.width, first.height + 8), "white")
    strip.paste(first, (0, 0))
    ramp = np.linspace(0, len(stops) - 1, first.width)
    low = np.minimum(ramp.astype(int), len(stops) - 2)
    colours = stops[low] + (stops[low + 1] - stops[low]) * (ramp - low)[:, None]
    strip.paste(Image.fromarray(np.repeat(colours[None].round().astype(np.uint8), 8, axis=0)), (0, first.height))
    return strip.quantize(colors=255, method=2)


def gif_frame_durations_ms(frames: int, fps: float) -> list[int]:
    """How long each of ``frames`` GIF frames shows (ms) for ``fps`` frames a second. A GIF keeps
    whole centiseconds, so one rounded duration would drift (15 fps: 67 ms is stored as 60, and
    a 14 s video played in 12.7 s); each frame ends at its own rounded time instead."""
    ends_cs = np.round(np.arange(frames + 1) * 100.0 / fps).astype(int)
    return (np.diff(ends_cs) * 10).tolist()


def write_video(scene: RunScene, path: Path, speed: float = 5.0, fps: float = 15.0, sag_factor: float = 10.0,
                size: tuple[int, int] = (800, 450)) -> Path:
    """Write ``scene`` played ``speed`` times real time at ``fps`` frames a second, as a GIF or
    (``.mp4``) an H.264 video through ffmpeg."""
    from ..output import atomic_path

    path = Path(path)
    kind = path.suffix.lower()
    if kind not in (".gif", ".mp4"):
        raise InputError(f"animation video {path.name}: choose a .gif or .mp4 file")
    if not (np.isfinite(speed) and speed > 0 and np.isfinite(fps) and fps > 0):
        raise InputError(f"animation: speed and frame rate must be positive, got {speed} and {fps}")
    ffmpeg = shutil.which("ffmpeg") if kind == ".mp4" else None
    if kind == ".mp4" and ffmpeg is None:
        raise ToolUnavailableError("an MP4 animation needs ffmpeg on PATH (apt-get install ffmpeg); "
                                   "a .gif needs nothing more")
    resampled = scene.resampled(speed / fps)
    renderer = _Renderer(resampled, size[0], size[1], sag_factor, speed)
    frames = (renderer.frame(i) for i in range(len(resampled.time_s)))
    with atomic_path(path) as tmp:
        if kind == ".gif":
            first = next(frames)
            palette = _palette(first, renderer.stops)  # one palette for all frames: fast and stable
            rest = (f.quantize(palette=palette, dither=0) for f in frames)  # one RGB frame in memory at a time
            first.quantize(palette=palette, dither=0).save(
                tmp, format="GIF", save_all=True, append_images=rest,
                duration=gif_frame_durations_ms(len(resampled.time_s), fps), loop=0, optimize=False)
        else:
            assert ffmpeg is not None  # an MP4 without ffmpeg was refused above
            command = [ffmpeg, "-loglevel", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgb24",
                       "-s", f"{size[0]}x{size[1]}", "-r", f"{fps:g}", "-i", "-", "-pix_fmt", "yuv420p",
                       "-vcodec", "libx264", "-f", "mp4", str(tmp)]
            with subprocess.Popen(command, stdin=subprocess.PIPE) as encoder:
                stdin = encoder.stdin
                assert stdin is not None  # stdin=PIPE
                for image in frames:
                    stdin.write(image.tobytes())
                stdin.close()
                if encoder.wait() != 0:
                    raise ToolUnavailableError(f"ffmpeg failed to write {path.name} (exit code {encoder.returncode})")
    return path
