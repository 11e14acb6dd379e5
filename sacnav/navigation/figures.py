"""Figures of an evaluation: trajectories over the map, and the summary metrics as bars."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sacnav.sim.layouts import Layout

COLOURS = {"sac": "tab:orange", "sac_astar": "tab:blue", "dwa_astar": "tab:green", "dwa_astar_shield": "tab:olive",
           "pure_pursuit_astar": "tab:purple"}


def _save(fig, path: Path) -> Path:
    """Lay out, write (110 dpi, parent folders made) and close ``fig``."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def draw_layout(ax, layout: Layout) -> None:
    """Walls and furniture (world frame, m) as grey patches."""
    from matplotlib.patches import Circle, Polygon

    shapes = layout.static_solids
    for corners in shapes.box_corners():
        ax.add_patch(Polygon(corners, closed=True, facecolor="0.55", edgecolor="none"))
    for c, r in zip(shapes.circle_centers, shapes.circle_radii, strict=True):
        ax.add_patch(Circle(c, r, facecolor="0.55", edgecolor="none"))
    t = 0.25
    ax.set_xlim(-t, layout.size[0] + t)
    ax.set_ylim(-t, layout.size[1] + t)
    ax.set_aspect("equal")


def plot_trajectories(layout: Layout, runs: dict[str, dict], path: Path, title: str = "") -> Path:
    """One episode of several controllers over its map: each robot path, its via-points as
    numbered crosses, start (circle) and goal (star). ``runs[name]`` holds ``trajectory`` (T, 3),
    ``via_points`` (K, 2) (every via-point handed out, in order) and ``outcome``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9.5, 6.5 * layout.size[1] / layout.size[0] + 0.8))
    draw_layout(ax, layout)
    for name, run in runs.items():
        traj = np.asarray(run["trajectory"])
        colour = COLOURS.get(name, None)
        ax.plot(traj[:, 0], traj[:, 1], color=colour, lw=1.8, label=f"{name} ({run['outcome']})")
        vias = np.asarray(run.get("via_points", np.zeros((0, 2))))
        if len(vias):
            ax.plot(vias[:, 0], vias[:, 1], "x", color=colour, ms=7, mew=2)
    ax.plot(*layout.start[:2], "o", color="k", ms=8, label="start")
    ax.plot(*layout.goal, "*", color="gold", mec="k", ms=16, label="goal")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, frameon=False)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=10)
    return _save(fig, path)


BAR_METRICS = ("success_rate", "collision_rate", "timeout_rate", "spl", "discomfort_frequency")


def plot_summary(summary: dict[str, dict], path: Path, title: str = "") -> Path:
    """Grouped bars of the summary metrics with their 95 % intervals, one colour per controller.
    ``summary[controller][metric]`` holds ``value``, ``low``, ``high``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(summary)
    fig, ax = plt.subplots(figsize=(9.5, 3.6))
    width = 0.8 / max(len(names), 1)
    x = np.arange(len(BAR_METRICS))
    for k, name in enumerate(names):
        vals = np.array([summary[name][m]["value"] for m in BAR_METRICS], dtype=float)
        low = np.array([summary[name][m]["low"] for m in BAR_METRICS], dtype=float)
        high = np.array([summary[name][m]["high"] for m in BAR_METRICS], dtype=float)
        err = np.clip(np.nan_to_num(np.stack([vals - low, high - vals])), 0.0, None)
        ax.bar(x + (k - (len(names) - 1) / 2) * width, np.nan_to_num(vals), width, yerr=err, capsize=2,
               color=COLOURS.get(name), label=name)
    ax.set_xticks(x, [m.replace("_", " ") for m in BAR_METRICS], fontsize=8)
    ax.set_ylim(0, 1.05)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax.set_title(title, fontsize=10)
    return _save(fig, path)
