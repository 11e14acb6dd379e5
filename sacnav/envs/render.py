"""Top-down RGB frames of a :class:`~sacnav.envs.scene.Scene`, drawn with Pillow, and videos with imageio."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from sacnav.envs.scene import Scene
from sacnav.sim.geometry import Shapes

# RGB of each thing drawn.
COLOURS = {
    "background": (250, 250, 247), "wall": (60, 60, 60), "footprint": (222, 214, 196), "solid": (110, 90, 70),
    "pedestrian": (235, 130, 40), "ray": (245, 175, 175), "robot": (40, 90, 200), "heading": (255, 255, 255),
    "goal": (40, 170, 80), "trail": (120, 150, 230), "path": (150, 200, 150), "via_point": (200, 60, 160),
}


class Renderer:
    """Draws a :class:`~sacnav.envs.scene.Scene`: map, furniture footprints and solids,
    pedestrians, lidar rays, robot, goal, and a navigator's path and via-points when present."""

    def __init__(self, pixels_per_meter: float = 50.0, supersample: int = 2, margin: float = 0.3):
        self.ppm = pixels_per_meter
        self.ss = supersample
        self.margin = margin

    def draw(self, scene: Scene) -> np.ndarray:
        """An RGB frame (H, W, 3) uint8 of ``scene``."""
        sx, sy = scene.size
        k = self.ppm * self.ss
        w, h = int((sx + 2 * self.margin) * k), int((sy + 2 * self.margin) * k)
        image = Image.new("RGB", (w, h), COLOURS["background"])
        draw = ImageDraw.Draw(image)

        def px(points: np.ndarray) -> list[tuple[float, float]]:
            points = np.asarray(points).reshape(-1, 2)
            x = (points[:, 0] + self.margin) * k
            y = (sy + self.margin - points[:, 1]) * k  # image rows grow downwards
            return list(zip(x.tolist(), y.tolist(), strict=True))

        def circle(center, radius, fill, outline=None, width=1):
            (cx, cy), r = px(center)[0], radius * k
            draw.ellipse([cx - r, cy - r, cx + r, cy + r], fill=fill, outline=outline, width=width)

        for corners in scene.footprints.box_corners():
            draw.polygon(px(corners), fill=COLOURS["footprint"])
        for c, r in zip(scene.footprints.circle_centers, scene.footprints.circle_radii, strict=True):
            circle(c, r, COLOURS["footprint"])
        for corners in scene.walls.box_corners():
            draw.polygon(px(corners), fill=COLOURS["wall"])
        for corners in scene.solids.box_corners():
            draw.polygon(px(corners), fill=COLOURS["solid"])
        for c, r in zip(scene.solids.circle_centers, scene.solids.circle_radii, strict=True):
            circle(c, max(r, 0.02), COLOURS["solid"])

        if scene.path is not None and len(scene.path) > 1:
            draw.line(px(scene.path), fill=COLOURS["path"], width=2 * self.ss)
        if scene.via_points is not None:
            for v in scene.via_points[:-1]:
                circle(v, 0.07, None, outline=COLOURS["via_point"], width=self.ss)
        if scene.target is not None:
            circle(scene.target, 0.1, COLOURS["via_point"])
        circle(scene.goal, scene.goal_tolerance, None, outline=COLOURS["goal"])
        circle(scene.goal, 0.06, COLOURS["goal"])
        if len(scene.trajectory) > 1:
            draw.line(px(scene.trajectory), fill=COLOURS["trail"], width=max(1, self.ss))

        pose = scene.pose
        ends = pose[:2] + scene.ranges[:, None] * np.stack([np.cos(scene.ray_angles), np.sin(scene.ray_angles)], 1)
        origin = px(pose[:2])[0]
        for end in px(ends):
            draw.line([origin, end], fill=COLOURS["ray"], width=1)

        for p in scene.pedestrians:
            circle(p, scene.pedestrian_radius, COLOURS["pedestrian"])

        length, width = scene.robot_size
        chassis = Shapes.boxes([pose[:2]], [(length / 2, width / 2)], [pose[2]])
        draw.polygon(px(chassis.box_corners()[0]), fill=COLOURS["robot"])
        nose = pose[:2] + 0.5 * length * np.array([np.cos(pose[2]), np.sin(pose[2])])
        draw.line([origin, px(nose)[0]], fill=COLOURS["heading"], width=2 * self.ss)

        if self.ss > 1:
            image = image.resize((w // self.ss, h // self.ss), Image.Resampling.LANCZOS)
        return np.asarray(image)


def write_video(frames: list[np.ndarray], path: str | Path, fps: float) -> Path:
    """Write RGB ``frames`` to ``path`` (.gif, or .mp4 with ``imageio-ffmpeg``) at ``fps``."""
    import imageio.v3 as iio

    path = Path(path)
    if path.suffix.lower() not in (".gif", ".mp4"):
        raise ValueError(f"video path must end in .gif or .mp4, got {str(path)!r}")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".gif":
        iio.imwrite(path, np.stack(frames), duration=1000.0 / fps, loop=0)
    else:
        iio.imwrite(path, np.stack(frames), fps=fps)
    return path
