"""Top-down RGB frames of an environment, drawn with Pillow, and episode videos with imageio."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from PIL import Image, ImageDraw

from sacnav.sim.geometry import Shapes

if TYPE_CHECKING:  # pragma: no cover
    from sacnav.envs.nav_env import SkidSteerNavEnv

COLORS = {
    "background": (250, 250, 247),
    "wall": (60, 60, 60),
    "footprint": (222, 214, 196),
    "solid": (110, 90, 70),
    "pedestrian": (235, 130, 40),
    "ray": (245, 175, 175),
    "robot": (40, 90, 200),
    "heading": (255, 255, 255),
    "goal": (40, 170, 80),
    "trail": (120, 150, 230),
}


class Renderer:
    """Draws map, furniture footprints and solids, pedestrians, lidar rays, robot and goal."""

    def __init__(self, pixels_per_meter: float = 50.0, supersample: int = 2, margin: float = 0.3):
        self.ppm = pixels_per_meter
        self.ss = supersample
        self.margin = margin

    def draw(self, env: SkidSteerNavEnv) -> np.ndarray:
        layout = env.layout
        sx, sy = layout.size
        k = self.ppm * self.ss
        w, h = int((sx + 2 * self.margin) * k), int((sy + 2 * self.margin) * k)
        image = Image.new("RGB", (w, h), COLORS["background"])
        draw = ImageDraw.Draw(image)

        def px(points: np.ndarray) -> list[tuple[float, float]]:
            points = np.asarray(points).reshape(-1, 2)
            x = (points[:, 0] + self.margin) * k
            y = (sy + self.margin - points[:, 1]) * k  # image rows grow downwards
            return list(zip(x.tolist(), y.tolist(), strict=True))

        def circle(center, radius, fill, outline=None):
            (cx, cy), r = px(center)[0], radius * k
            draw.ellipse([cx - r, cy - r, cx + r, cy + r], fill=fill, outline=outline)

        for corners in layout.footprints.box_corners():
            draw.polygon(px(corners), fill=COLORS["footprint"])
        for c, r in zip(layout.footprints.circle_centers, layout.footprints.circle_radii, strict=True):
            circle(c, r, COLORS["footprint"])
        for corners in layout.walls.box_corners():
            draw.polygon(px(corners), fill=COLORS["wall"])
        for corners in layout.solids.box_corners():
            draw.polygon(px(corners), fill=COLORS["solid"])
        for c, r in zip(layout.solids.circle_centers, layout.solids.circle_radii, strict=True):
            circle(c, max(r, 0.02), COLORS["solid"])

        tol = env.config.task.goal_tolerance
        circle(layout.goal, tol, None, outline=COLORS["goal"])
        circle(layout.goal, 0.06, COLORS["goal"])
        if len(env.trajectory) > 1:
            draw.line(px(np.array(env.trajectory)[:, :2]), fill=COLORS["trail"], width=max(1, self.ss))

        pose = env.physics.pose
        angles = pose[2] + env.lidar.ray_angles()
        ends = pose[:2] + env.ranges[:, None] * np.stack([np.cos(angles), np.sin(angles)], 1)
        origin = px(pose[:2])[0]
        for end in px(ends):
            draw.line([origin, end], fill=COLORS["ray"], width=1)

        for p in env.pedestrian_positions:
            circle(p, env.config.pedestrians.radius, COLORS["pedestrian"])

        r = env.config.robot
        chassis = Shapes.boxes([pose[:2]], [(r.length / 2, r.width / 2)], [pose[2]])
        draw.polygon(px(chassis.box_corners()[0]), fill=COLORS["robot"])
        nose = pose[:2] + 0.5 * r.length * np.array([np.cos(pose[2]), np.sin(pose[2])])
        draw.line([origin, px(nose)[0]], fill=COLORS["heading"], width=2 * self.ss)

        if self.ss > 1:
            image = image.resize((w // self.ss, h // self.ss), Image.LANCZOS)
        return np.asarray(image)


def record_episode(
    env,
    policy: Callable[[np.ndarray], np.ndarray],
    path: str | Path,
    seed: int | None = None,
    max_steps: int | None = None,
    fps: float | None = None,
) -> dict:
    """Run one episode with ``policy(obs) -> action`` and write it to ``path`` (.gif or .mp4).

    Returns the last ``info`` with ``steps`` and ``return`` added. MP4 needs ``imageio-ffmpeg``.
    """
    import imageio.v3 as iio

    path = Path(path)
    if path.suffix.lower() not in (".gif", ".mp4"):
        raise ValueError(f"video path must end in .gif or .mp4, got {str(path)!r}")
    base = env.unwrapped
    if base.render_mode != "rgb_array":
        raise ValueError("record_episode needs an environment made with render_mode='rgb_array'")
    obs, info = env.reset(seed=seed)
    frames = [env.render()]
    total, steps = 0.0, 0
    limit = max_steps or base.config.task.max_episode_steps
    while steps < limit:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        total += reward
        steps += 1
        frames.append(env.render())
        if terminated or truncated:
            break
    path.parent.mkdir(parents=True, exist_ok=True)
    fps = fps or base.config.control_hz
    if path.suffix.lower() == ".gif":
        iio.imwrite(path, np.stack(frames), duration=1000.0 / fps, loop=0)
    else:
        iio.imwrite(path, np.stack(frames), fps=fps)
    return {**info, "steps": steps, "return": total}
