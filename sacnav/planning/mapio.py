"""Saving, loading and showing occupancy maps.

Two formats:

- ``.npz`` (:func:`save_npz`, :func:`load_npz`): the ROS fields (``data`` int8 -1/0..100,
  ``resolution``, ``width``, ``height``, ``origin``) and, when saved from an
  :class:`~sacnav.planning.OccupancyGrid`, its float log-odds and seen mask, so that a map reloads
  exactly.
- ROS map_server's YAML + PGM pair (:func:`save_ros_map`, :func:`load_ros_map`), trinary mode as
  ``map_saver`` writes it: free (``value / 100 < free_thresh``) 254, occupied (``value / 100 >
  occupied_thresh``) 0, anything else (unknown and in between) 205; the image's top row is the
  map's highest y row. The thresholds are map_server's strict comparisons, so a map saved and
  loaded keeps which cells are occupied (:meth:`OccupancyGrid.occupied` is ``p > 0.65`` too).
  Loading follows map_server: ``p = (255 - pixel) / 255`` (``negate: 0``), occupied above
  ``occupied_thresh``, free below ``free_thresh``, unknown otherwise. We write ``free_thresh:
  0.196`` as ROS 1's map_saver does, so that 205 loads back as unknown.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from sacnav.planning.grid import GridConfig, OccupancyGrid, RosOccupancyGrid

FREE_PIXEL, OCCUPIED_PIXEL, UNKNOWN_PIXEL = 254, 0, 205


def _as_ros(map_: OccupancyGrid | RosOccupancyGrid) -> RosOccupancyGrid:
    return map_.to_ros() if isinstance(map_, OccupancyGrid) else map_


def _origin(values, source: str | os.PathLike) -> tuple[float, float, float]:
    """A map origin ``(x, y, yaw)`` read from ``source``."""
    origin = tuple(float(v) for v in values)
    if len(origin) != 3:
        raise ValueError(f"{source}: map origin must be (x, y, yaw), got {origin!r}")
    return origin[0], origin[1], origin[2]


def save_npz(path: str | os.PathLike, map_: OccupancyGrid | RosOccupancyGrid) -> None:
    """Write a map to ``path`` (.npz)."""
    ros = _as_ros(map_)
    extra: dict[str, np.ndarray] = {}
    if isinstance(map_, OccupancyGrid):
        extra = {"logodds": map_.logodds, "seen": map_.seen}
    # numpy's stub: mypy fears that **extra could fill savez_compressed's allow_pickle: bool
    np.savez_compressed(path, data=np.asarray(ros.data, np.int8), resolution=ros.resolution, width=ros.width,
                        height=ros.height, origin=np.asarray(ros.origin, float), frame_id=ros.frame_id,
                        **extra)  # type: ignore[arg-type]


def load_npz(path: str | os.PathLike, config: GridConfig | None = None) -> OccupancyGrid:
    """Read a map written by :func:`save_npz`; log-odds are restored when the file has them."""
    with np.load(path) as f:
        ros = RosOccupancyGrid(float(f["resolution"]), int(f["width"]), int(f["height"]),
                               _origin(f["origin"], path), f["data"].astype(np.int8), str(f["frame_id"]))
        grid = OccupancyGrid.from_ros(ros, config)
        if "logodds" in f:
            grid.logodds[:] = f["logodds"]
            grid.seen[:] = f["seen"]
    return grid


def save_ros_map(yaml_path: str | os.PathLike, map_: OccupancyGrid | RosOccupancyGrid,
                 occupied_thresh: float = 0.65, free_thresh: float = 0.196) -> Path:
    """Write ``<name>.yaml`` and ``<name>.pgm`` (map_server trinary); returns the PGM's path."""
    ros = _as_ros(map_)
    yaml_path = Path(yaml_path)
    pgm_path = yaml_path.with_suffix(".pgm")
    grid = ros.grid().astype(np.int16)
    img = np.full(grid.shape, UNKNOWN_PIXEL, np.uint8)
    img[(grid >= 0) & (grid < 100 * free_thresh)] = FREE_PIXEL
    img[grid > 100 * occupied_thresh] = OCCUPIED_PIXEL
    img = img[::-1]  # image rows run top (max y) to bottom
    with open(pgm_path, "wb") as f:
        f.write(f"P5\n# sacnav map\n{ros.width} {ros.height}\n255\n".encode("ascii"))
        f.write(img.tobytes())
    x, y, yaw = ros.origin
    yaml_path.write_text(
        f"image: {pgm_path.name}\nmode: trinary\nresolution: {ros.resolution!r}\n"
        f"origin: [{float(x)!r}, {float(y)!r}, {float(yaw)!r}]\nnegate: 0\n"
        f"occupied_thresh: {occupied_thresh!r}\nfree_thresh: {free_thresh!r}\n"
    )
    return pgm_path


def _read_pgm(path: Path) -> np.ndarray:
    raw = path.read_bytes()
    tokens: list[bytes] = []
    k = 0
    while len(tokens) < 4:
        while raw[k : k + 1].isspace():
            k += 1
        if raw[k : k + 1] == b"#":
            k = raw.index(b"\n", k) + 1
            continue
        start = k
        while not raw[k : k + 1].isspace():
            k += 1
        tokens.append(raw[start:k])
    if tokens[0] != b"P5":
        raise ValueError(f"{path}: only binary PGM (P5) is supported, got {tokens[0]!r}")
    width, height, maxval = (int(t) for t in tokens[1:])
    if maxval > 255:
        raise ValueError(f"{path}: only 8-bit PGM is supported (maxval {maxval})")
    pixels = np.frombuffer(raw, np.uint8, count=width * height, offset=k + 1)
    return pixels.reshape(height, width)


def load_ros_map(yaml_path: str | os.PathLike) -> RosOccupancyGrid:
    """Read a map_server YAML + PGM pair (trinary semantics; ``negate`` honoured)."""
    import yaml

    yaml_path = Path(yaml_path)
    meta = yaml.safe_load(yaml_path.read_text())
    for key in ("image", "resolution", "origin", "occupied_thresh", "free_thresh"):
        if key not in meta:
            raise ValueError(f"{yaml_path}: missing key {key!r}")
    image = Path(meta["image"])
    img = _read_pgm(image if image.is_absolute() else yaml_path.parent / image)[::-1].astype(np.float64)
    p = img / 255.0 if meta.get("negate", 0) else (255.0 - img) / 255.0
    data = np.full(img.shape, -1, np.int8)
    data[p > float(meta["occupied_thresh"])] = 100
    data[p < float(meta["free_thresh"])] = 0
    height, width = img.shape
    return RosOccupancyGrid(float(meta["resolution"]), width, height, _origin(meta["origin"], yaml_path),
                            data.reshape(-1))


def show_map(map_, ax=None, path=None, start=None, goal=None, vias=None, points=None, title: str | None = None):
    """Draw a map (OccupancyGrid, RosOccupancyGrid or Costmap) with matplotlib; returns the axes.

    Unknown cells grey, free white, occupied black (a costmap: its cost, lethal black). ``path``
    (N, 2), ``vias`` (K, 2), ``points`` (M, 2, e.g. lidar hits), ``start`` and ``goal`` in world m.
    """
    import matplotlib.pyplot as plt

    from sacnav.planning.costmap import Costmap

    if ax is None:
        _, ax = plt.subplots(figsize=(6, 6))
    if isinstance(map_, Costmap):
        img = 1.0 - map_.cost.astype(float) / 254.0
        extent = map_.extent
    else:
        grid = map_ if isinstance(map_, OccupancyGrid) else OccupancyGrid.from_ros(map_)
        img = np.where(grid.seen, 1.0 - grid.probability(), 0.75)
        extent = grid.extent
    ax.imshow(img, origin="lower", extent=extent, cmap="gray", vmin=0.0, vmax=1.0, interpolation="nearest")
    if points is not None and len(points):
        ax.plot(*np.asarray(points).T, ".", color="tab:red", ms=2, label="lidar")
    if path is not None and len(path):
        ax.plot(*np.asarray(path).T, "-", color="tab:blue", lw=1.5, label="path")
    if vias is not None and len(vias):
        ax.plot(*np.asarray(vias).T, "o", color="tab:orange", ms=5, label="via-points")
    if start is not None:
        ax.plot(start[0], start[1], "^", color="tab:green", ms=8, label="start")
    if goal is not None:
        ax.plot(goal[0], goal[1], "*", color="tab:purple", ms=10, label="goal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal")
    if title:
        ax.set_title(title)
    return ax
