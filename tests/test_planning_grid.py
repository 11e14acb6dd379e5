"""The occupancy grid: cell conventions, the ray update, convergence to a known scene from lidar
scans, max-range rays, and the ROS export (int8 values, row order) with its file formats."""

import math

import numpy as np
import pytest
from scipy import ndimage

from sacnav.config import ConfigError, LidarConfig
from sacnav.planning import (
    Costmap,
    GridConfig,
    OccupancyGrid,
    RosOccupancyGrid,
    ScanMapper,
    StaticPoseSource,
    load_npz,
    load_ros_map,
    plan_path,
    rasterize_shapes,
    save_npz,
    save_ros_map,
    scan_to_points,
    show_map,
)
from sacnav.planning.grid import PoseSource
from sacnav.sim.geometry import Shapes
from sacnav.sim.lidar import Lidar


def test_cell_conventions():
    grid = OccupancyGrid(GridConfig(resolution=0.1, size=(2.0, 1.0), origin=(-1.0, 3.0)))
    assert grid.shape == (10, 20)  # (ny, nx)
    np.testing.assert_array_equal(grid.world_to_cell([-1.0, 3.0]), [0, 0])  # origin = corner of cell (0, 0)
    np.testing.assert_array_equal(grid.world_to_cell([-0.55, 3.21]), [2, 4])  # (i = y row, j = x column)
    np.testing.assert_allclose(grid.cell_to_world([2, 4]), [-0.55, 3.25])
    ij = np.array([[0, 0], [9, 19], [3, 7]])
    np.testing.assert_array_equal(grid.world_to_cell(grid.cell_to_world(ij)), ij)
    assert not grid.in_bounds(grid.world_to_cell([1.01, 3.5]))
    assert grid.extent == pytest.approx((-1.0, 1.0, 3.0, 4.0))


def test_single_ray_frees_the_crossed_cells_and_marks_the_hit():
    grid = OccupancyGrid(GridConfig(resolution=0.1, size=(2.0, 1.0)))
    # From the centre of cell (5, 2) straight along +x, a hit 1.0 m away: in cell (5, 12).
    grid.update([0.25, 0.55, 0.0], np.array([1.0]), np.array([0.0]), range_max=8.0)
    row = grid.logodds[5]
    np.testing.assert_allclose(row[2:12], grid.l_miss, rtol=1e-6)
    assert row[12] == pytest.approx(grid.l_hit)
    assert (row[13:] == 0).all() and (row[:2] == 0).all()
    assert grid.known().sum() == 11 and grid.occupied().sum() == 1 and grid.occupied()[5, 12]
    assert (grid.logodds[[4, 6]] == 0).all()
    # Robot frame: heading pi/2 with a ray at -pi/2 (to the right) also points along +x.
    other = OccupancyGrid(grid.config)
    other.update([0.25, 0.55, math.pi / 2], np.array([1.0]), np.array([-math.pi / 2]), range_max=8.0)
    np.testing.assert_array_equal(other.occupied(), grid.occupied())


def test_max_range_rays_clear_without_marking():
    grid = OccupancyGrid(GridConfig(resolution=0.1, size=(4.0, 4.0)))
    angles = np.linspace(0, 2 * np.pi, 90, endpoint=False)
    grid.update([2.0, 2.0, 0.3], np.full(90, 1.5), angles, range_max=1.5)
    grid.update([2.0, 2.0, 0.3], np.full(90, np.inf), angles, range_max=1.5)  # "no return" as inf
    assert not grid.occupied().any()
    centres = grid.cell_to_world(np.indices(grid.shape).transpose(1, 2, 0))
    d = np.hypot(centres[..., 0] - 2.0, centres[..., 1] - 2.0)
    assert grid.free()[d < 1.3].all()
    assert not grid.known()[d > 1.5 + 0.1 * math.sqrt(2)].any()
    off = OccupancyGrid(GridConfig(resolution=0.1, size=(4.0, 4.0), clear_max_range=False))
    off.update([2.0, 2.0, 0.0], np.full(90, 1.5), angles, range_max=1.5)
    assert not off.known().any()


def test_hits_take_precedence_and_each_cell_updates_once_per_scan():
    grid = OccupancyGrid(GridConfig(resolution=0.1, size=(2.0, 1.0)))
    # Ray 1 ends in cell (5, 8); ray 2 (the same direction, longer) crosses it.
    grid.update([0.25, 0.55, 0.0], np.array([0.6, 1.2]), np.array([0.0, 0.0]), range_max=8.0)
    assert grid.logodds[5, 8] == pytest.approx(grid.l_hit)
    assert grid.logodds[5, 5] == pytest.approx(grid.l_miss)  # crossed by both rays, updated once
    for _ in range(50):
        grid.update([0.25, 0.55, 0.0], np.array([0.6, 1.2]), np.array([0.0, 0.0]), range_max=8.0)
    assert grid.logodds.max() == pytest.approx(grid.l_max) and grid.logodds.min() == pytest.approx(grid.l_min)


def box_room_with_pillar(size=6.0, t=0.2):
    h = size / 2
    walls = Shapes.boxes([(h, -t / 2), (h, size + t / 2), (-t / 2, h), (size + t / 2, h)],
                         [(h + t, t / 2), (h + t, t / 2), (t / 2, h + t), (t / 2, h + t)])
    return Shapes.concat([walls, Shapes.boxes([(4.0, 2.5)], [(0.3, 0.4)], [0.3]), Shapes.circles([(1.8, 4.2)], 0.15)])


def test_mapper_converges_to_the_true_map():
    shapes = box_room_with_pillar()
    cfg = GridConfig(resolution=0.05, size=(8.0, 8.0), origin=(-1.0, -1.0))
    lidar = Lidar(LidarConfig())
    lidar.set_static(shapes)
    source = StaticPoseSource()
    assert isinstance(source, PoseSource)
    grid = OccupancyGrid(cfg)
    mapper = ScanMapper(grid, source, lidar.ray_angles(), lidar.config.range_max)
    poses = [(1.0, 1.0, 0.0), (5.0, 1.0, 1.0), (5.0, 5.0, 2.0), (1.0, 5.0, 3.0), (3.0, 3.5, 0.5), (2.5, 1.5, -1.0)]
    for pose in poses:
        for _ in range(3):
            source.set(pose)
            mapper.update(lidar.scan(np.array(pose[:2]), pose[2]))
    truth = rasterize_shapes(shapes, cfg)
    occ, known = grid.occupied(), grid.known()
    near_truth = ndimage.binary_dilation(truth, iterations=1)
    # Every occupied cell is on or next to a true obstacle.
    assert occ.any() and not (occ & ~near_truth).any()
    # The obstacle cells that face the room are found: a true cell with a free 4-neighbour.
    surface = truth & ndimage.binary_dilation(~truth)
    interior = np.zeros_like(truth)
    interior[20:140, 20:140] = True  # the room [0, 6]^2
    seen_surface = surface & ndimage.binary_dilation(interior, iterations=2)
    assert (occ & seen_surface).sum() >= 0.9 * seen_surface.sum()
    found = ndimage.binary_dilation(occ, iterations=1) & seen_surface
    assert found.sum() >= 0.99 * seen_surface.sum()
    # Free space two cells away from anything is mapped free (the pillar's shadows are covered).
    open_space = interior & ~ndimage.binary_dilation(truth, iterations=2)
    assert grid.free()[open_space].mean() > 0.99
    # Beyond the outer wall faces nothing was seen.
    outside = np.ones_like(truth)
    outside[19:141, 19:141] = False  # the room and the wall cells holding its faces' hits
    assert not known[outside].any()
    # The map plans like the truth: a path from one corner to the other exists on both.
    assert plan_path(Costmap.from_grid(grid), (0.5, 0.5), (5.5, 5.5)).found


def test_ros_export_values_and_order():
    grid = OccupancyGrid(GridConfig(resolution=0.1, size=(1.0, 0.5), origin=(2.0, -1.0)))
    grid.update([2.05, -0.95, 0.0], np.array([0.5]), np.array([0.0]), range_max=8.0)  # row 0, hit at j = 5
    ros = grid.to_ros()
    assert ros.data.dtype == np.int8 and ros.data.shape == (50,)
    assert (ros.width, ros.height) == (10, 5) and ros.resolution == 0.1 and ros.origin == (2.0, -1.0, 0.0)
    assert ros.data[5] == round(100 * 0.7)  # row-major from the origin cell: x first
    np.testing.assert_array_equal(ros.data[:5], round(100 * 0.4))
    assert (ros.data[6:] == -1).all()
    assert set(np.unique(ros.data)) <= set(range(-1, 101))
    msg = ros.to_dict()
    assert msg["info"]["origin"]["position"]["x"] == 2.0 and len(msg["data"]) == 50
    again = OccupancyGrid.from_ros(msg)
    np.testing.assert_array_equal(again.to_ros().data, ros.data)


def test_ros_round_trip_of_a_mapped_grid_and_files(tmp_path):
    rng = np.random.default_rng(1)
    grid = OccupancyGrid(GridConfig(resolution=0.05, size=(3.0, 2.0), origin=(-1.5, -1.0)))
    angles = np.linspace(0, 2 * np.pi, 360, endpoint=False)
    for _ in range(4):
        grid.update([rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-3, 3)],
                    rng.uniform(0.3, 1.5, 360), angles, range_max=1.2)
    ros = grid.to_ros()
    back = OccupancyGrid.from_ros(ros)
    np.testing.assert_array_equal(back.to_ros().data, ros.data)
    np.testing.assert_array_equal(back.known(), grid.known())
    np.testing.assert_array_equal(back.occupied(), grid.occupied())
    np.testing.assert_array_equal(back.free(), grid.free())

    save_npz(tmp_path / "m.npz", grid)
    exact = load_npz(tmp_path / "m.npz")
    np.testing.assert_array_equal(exact.logodds, grid.logodds)
    np.testing.assert_array_equal(exact.origin, grid.origin)

    pgm = save_ros_map(tmp_path / "m.yaml", grid)
    assert pgm.read_bytes().startswith(b"P5")
    loaded = load_ros_map(tmp_path / "m.yaml")
    assert (loaded.width, loaded.height, loaded.origin) == (ros.width, ros.height, ros.origin)
    d, orig = loaded.data, ros.data
    np.testing.assert_array_equal(d == -1, (orig == -1) | ((orig >= 20) & (orig <= 65)))
    np.testing.assert_array_equal(d == 100, orig > 65)
    np.testing.assert_array_equal(d == 0, (orig >= 0) & (orig < 20))
    np.testing.assert_array_equal(OccupancyGrid.from_ros(loaded).occupied(), grid.occupied())
    assert ((orig >= 0) & (orig < 20)).any() and (orig > 65).any() and ((orig >= 20) & (orig <= 65)).any()
    # The image's first row is the map's top (highest y) row.
    top = OccupancyGrid.from_occupied(np.eye(4, 6, dtype=bool)[::-1], GridConfig(resolution=1.0, size=(6.0, 4.0)))
    save_ros_map(tmp_path / "t.yaml", top)
    raw = (tmp_path / "t.pgm").read_bytes()
    pixels = np.frombuffer(raw[-24:], np.uint8).reshape(4, 6)
    np.testing.assert_array_equal(pixels == 0, np.eye(4, 6, dtype=bool))


def test_from_layout_and_scan_points_and_show(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    shapes = box_room_with_pillar()
    grid = OccupancyGrid.from_shapes(shapes, GridConfig(resolution=0.05, size=(8.0, 8.0), origin=(-1.0, -1.0)))
    assert grid.known().all() and grid.occupied()[grid.world_to_cell([4.0, 2.5])[0], grid.world_to_cell([4.0, 2.5])[1]]
    pose = np.array([1.0, 1.0, 0.7])
    lidar = Lidar(LidarConfig())
    lidar.set_static(shapes)
    ranges = lidar.scan(pose[:2], pose[2])
    pts = scan_to_points(pose, ranges, lidar.ray_angles(), lidar.config.range_max)
    assert len(pts) == 360  # the room is closed
    assert np.abs(shapes.signed_distance(pts)).max() < 1e-6  # end points on the surfaces
    ax = show_map(grid, path=pts[:5], start=pose, goal=(5, 5))
    ax.figure.savefig(tmp_path / "map.png")
    assert (tmp_path / "map.png").stat().st_size > 1000


def test_grid_config_validates():
    with pytest.raises(ConfigError, match=r"grid.resolution"):
        GridConfig(resolution=0.0).validate()
    with pytest.raises(ConfigError, match=r"grid.p_hit"):
        GridConfig(p_hit=0.4).validate()
    with pytest.raises(ConfigError, match=r"grid.size"):
        OccupancyGrid(GridConfig(size=(0.01, 5.0)))
    with pytest.raises(ValueError, match="yaw"):
        OccupancyGrid.from_ros(RosOccupancyGrid(0.1, 2, 2, (0.0, 0.0, 0.5), np.zeros(4, np.int8)))
    with pytest.raises(ValueError, match="matching"):
        OccupancyGrid().update(np.zeros(3), np.ones(3), np.ones(4), 8.0)
