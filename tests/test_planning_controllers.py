"""DWA and pure pursuit: the dynamic window under the skid-steer limits, exact rollouts, closed-loop
runs in a corridor with an obstacle that is not on the map (lidar only), and path following."""

import math

import numpy as np
import pytest

from sacnav.config import ConfigError, LidarConfig, RobotConfig
from sacnav.planning import (
    DWAConfig,
    DWAController,
    PurePursuit,
    PurePursuitConfig,
    command_to_wheels,
    distance_to_path,
    scan_to_points,
)
from sacnav.sim.geometry import Shapes
from sacnav.sim.kinematics import body_velocity, wheel_speeds
from sacnav.sim.lidar import Lidar

ROBOT = RobotConfig()
DT = 0.2


def step_unicycle(pose, v, w, dt, substeps=10):
    for _ in range(substeps):
        pose = pose + np.array([v * math.cos(pose[2]), v * math.sin(pose[2]), w]) * (dt / substeps)
    return pose


def corridor(obstacle=None):
    """A corridor 1.2 m wide along x in [0, 8] (walls y < 0, y > 1.2), optionally a box in it."""
    walls = Shapes.boxes([(4.0, -0.1), (4.0, 1.3), (-0.1, 0.6), (8.1, 0.6)], [(4.2, 0.1), (4.2, 0.1), (0.1, 0.7),
                                                                               (0.1, 0.7)])
    return walls if obstacle is None else Shapes.concat([walls, obstacle])


def run_dwa(shapes, path, start, config=None, steps=250, tol=0.15):
    config = config or DWAConfig()
    lidar = Lidar(LidarConfig())
    lidar.set_static(shapes)
    dwa = DWAController(config, ROBOT, DT)
    pose, vel = np.asarray(start, float), np.zeros(2)
    log = {"clearance": [], "cmd": [], "pose": [pose]}
    for _ in range(steps):
        pts = scan_to_points(pose, lidar.scan(pose[:2], pose[2]), lidar.ray_angles(), lidar.config.range_max)
        v, w = dwa.compute(pose, vel, path, pts)
        log["cmd"].append((v, w))
        for _ in range(5):  # check the footprint every 4 cm of travel at most
            pose = step_unicycle(pose, v, w, DT / 5, 2)
            log["clearance"].append(footprint_clearance(shapes, pose, config.footprint))
        vel = np.array([v, w])
        log["pose"].append(pose)
        if np.hypot(*(pose[:2] - path[-1])) < tol:
            break
    return pose, {k: np.array(val) for k, val in log.items()}


def footprint_clearance(shapes, pose, footprint):
    """Exact clearance (m) of the circle, or of the rectangle (sampled on its outline), to the shapes."""
    if footprint == "circle":
        return float(shapes.signed_distance(pose[None, :2])[0] - ROBOT.circumscribed_radius)
    hx, hy = ROBOT.length / 2, ROBOT.width / 2
    t = np.linspace(-1, 1, 9)
    local = np.concatenate([np.stack([hx * t, np.full(9, hy)], 1), np.stack([hx * t, np.full(9, -hy)], 1),
                            np.stack([np.full(9, hx), hy * t], 1), np.stack([np.full(9, -hx), hy * t], 1)])
    c, s = math.cos(pose[2]), math.sin(pose[2])
    world = local @ np.array([[c, s], [-s, c]]) + pose[:2]
    return float(shapes.signed_distance(world).min())


def test_dynamic_window_respects_acceleration_and_wheel_limits():
    cfg = DWAConfig(accel=0.5, yaw_accel=2.0)
    dwa = DWAController(cfg, ROBOT, DT)
    for v0, w0 in [(0.0, 0.0), (0.2, 0.3), (0.275, 0.0), (0.05, -1.5)]:
        s = dwa.window((v0, w0))
        assert np.all(np.abs(s[:, 0] - v0) <= 0.5 * DT + 1e-12)
        assert np.all(np.abs(s[:, 1] - w0) <= 2.0 * DT + 1e-12) or abs(w0) > dwa.max_yaw_rate - 2.0 * DT
        wl, wr = wheel_speeds(s[:, 0], s[:, 1], ROBOT)
        assert np.abs(wl).max() <= ROBOT.max_wheel_speed + 1e-9 and np.abs(wr).max() <= ROBOT.max_wheel_speed + 1e-9
        assert s[:, 0].min() >= 0.0 and len(s) > 10
    # Top speed straight ahead leaves almost no yaw rate: the skid-steer diamond.
    s = dwa.window((ROBOT.max_speed, 0.0))
    fast = s[:, 0] > 0.27
    assert np.abs(s[fast, 1]).max() <= (ROBOT.max_speed - 0.27) / (0.5 * ROBOT.slip_factor * ROBOT.track_width) + 1e-9
    # Turning on the spot at the wheel limit reaches 2 r w_max / (chi B).
    assert dwa.max_yaw_rate == pytest.approx(2 * 0.055 * 5.0 / (1.5 * 0.23))


def test_rollouts_are_exact_arcs():
    dwa = DWAController(DWAConfig(horizon=1.0, sim_dt=0.1), ROBOT, DT)
    samples = np.array([[0.2, 0.0], [0.2, 0.8], [0.0, -1.0], [0.1, 1e-9]])
    pose = np.array([1.0, 2.0, 0.7])
    traj = dwa.rollout(pose, samples)
    assert traj.shape == (4, 10, 3)
    for k, (v, w) in enumerate(samples):
        np.testing.assert_allclose(traj[k, -1], step_unicycle(pose, v, w, 1.0, 20000), atol=1e-5)


@pytest.mark.parametrize("footprint", ["circle", "rectangle"])
@pytest.mark.parametrize("obstacle_y", [0.45, 0.6, 0.75])
def test_dwa_drives_round_an_unmapped_obstacle_in_a_corridor(obstacle_y, footprint):
    box = Shapes.boxes([(4.0, obstacle_y)], [(0.15, 0.15)])
    path = np.array([[0.5, 0.6], [7.5, 0.6]])  # straight through the box: it is only in the lidar
    end, log = run_dwa(corridor(box), path, (0.5, 0.6, 0.0), DWAConfig(footprint=footprint))
    assert log["clearance"].min() > 0.0  # never touched anything
    assert np.hypot(*(end[:2] - path[-1])) < 0.15  # and got through
    passing = (log["pose"][:, 0] > 3.8) & (log["pose"][:, 0] < 4.2)
    assert np.abs(log["pose"][passing, 1] - obstacle_y).min() > 0.15 + ROBOT.width / 2  # round it, not through
    wl, wr = wheel_speeds(log["cmd"][:, 0], log["cmd"][:, 1], ROBOT)
    assert max(np.abs(wl).max(), np.abs(wr).max()) <= ROBOT.max_wheel_speed + 1e-9
    assert np.abs(np.diff(log["cmd"][:, 0])).max() <= 0.5 * DT + 1e-9  # the acceleration limit held


def test_dwa_stops_before_a_blocked_corridor():
    wall = Shapes.boxes([(4.0, 0.6)], [(0.1, 0.6)])  # closes the corridor
    path = np.array([[0.5, 0.6], [7.5, 0.6]])
    end, log = run_dwa(corridor(wall), path, (0.5, 0.6, 0.0), steps=150)
    assert log["clearance"].min() > 0.0
    assert end[0] < 3.9 - ROBOT.circumscribed_radius
    assert np.abs(log["cmd"][-10:, 0]).max() < 0.02  # it has come to a stop


def test_dwa_stops_at_the_goal_and_brakes_when_boxed_in():
    dwa = DWAController(DWAConfig(goal_tolerance=0.1), ROBOT, DT)
    path = np.array([[0.0, 0.0], [1.0, 0.0]])
    assert dwa.compute((0.95, 0.0, 0.0), (0.1, 0.0), path, np.zeros((0, 2))) == (0.0, 0.0)
    # Fast, with an obstacle a few centimetres ahead: every forward sample collides.
    v, w = dwa.compute((0.2, 0.0, 0.0), (0.275, 0.0), path, np.array([[0.42, 0.0], [0.42, 0.05]]))
    assert v == pytest.approx(0.275 - 0.5 * DT) and w == 0.0 and dwa.last.best == -1
    # Going away from a point that is already too close is allowed.
    v, w = dwa.compute((0.2, 0.0, 0.0), (0.0, 0.0), path, np.array([[0.0, 0.0]]))
    assert v > 0 and dwa.last.best >= 0


def test_command_to_wheels_keeps_the_curvature():
    wl, wr = command_to_wheels(0.275, 1.0, ROBOT)
    assert max(abs(wl), abs(wr)) == pytest.approx(ROBOT.max_wheel_speed)
    v, w = body_velocity(wl, wr, ROBOT)
    assert w / v == pytest.approx(1.0 / 0.275)
    assert command_to_wheels(0.1, 0.0, ROBOT) == pytest.approx((0.1 / 0.055, 0.1 / 0.055))


def run_pursuit(path, start, config=None, steps=600):
    config = config or PurePursuitConfig()
    pp = PurePursuit(config, ROBOT)
    pose = np.asarray(start, float)
    poses, cmds = [pose], []
    for _ in range(steps):
        v, w = pp.compute(pose, path)
        cmds.append((v, w))
        if v == 0.0 and w == 0.0:
            break
        pose = step_unicycle(pose, v, w, DT)
        poses.append(pose)
    return np.array(poses), np.array(cmds)


def test_pure_pursuit_follows_a_straight_line():
    path = np.array([[0.0, 0.0], [5.0, 0.0]])
    poses, cmds = run_pursuit(path, (0.0, 0.3, 0.0))
    assert np.hypot(*(poses[-1, :2] - path[-1])) < PurePursuitConfig().goal_tolerance + 0.03
    later = poses[:, 0] > 2.0
    assert np.abs(poses[later, 1]).max() < 0.02  # converged onto the line
    assert np.all(np.diff(np.abs(poses[:20, 1])) <= 1e-9)  # and monotonically so at first
    assert cmds[:, 0].max() <= ROBOT.max_speed + 1e-12
    wl, wr = wheel_speeds(cmds[:, 0], cmds[:, 1], ROBOT)
    assert max(np.abs(wl).max(), np.abs(wr).max()) <= ROBOT.max_wheel_speed + 1e-9
    # Slows down approaching the goal.
    d = np.hypot(*(poses[: len(cmds), :2] - path[-1]).T)
    assert cmds[d < 0.2, 0].max() < 0.5 * cmds[d > 1.0, 0].min()


def test_pure_pursuit_follows_an_l_shaped_path():
    path = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 3.0]])
    cfg = PurePursuitConfig(lookahead=0.4)
    poses, _ = run_pursuit(path, (0.0, 0.0, 0.0), cfg)
    assert np.hypot(*(poses[-1, :2] - path[-1])) < cfg.goal_tolerance + 0.03
    # Pure pursuit cuts the corner, by less than the look-ahead distance times (1 - 1/sqrt 2).
    dev = distance_to_path(path, poses[:, :2])
    assert dev.max() < cfg.lookahead * (1 - 1 / math.sqrt(2)) + 0.01
    assert dev.max() > 0.02  # it does cut it (the bound is not vacuous)


def test_pure_pursuit_turns_on_the_spot_when_the_path_is_behind():
    pp = PurePursuit(PurePursuitConfig(), ROBOT)
    path = np.array([[0.0, 0.0], [-3.0, 0.0]])
    v, w = pp.compute((0.0, 0.1, 0.0), path)  # facing +x, path goes -x, slightly to the right
    assert v == 0.0 and w < 0.0  # turn right, the shorter way (the target is at about -178 deg)
    v, w = pp.compute((0.0, -0.1, 0.0), path)
    assert v == 0.0 and w > 0.0
    v, w = pp.compute((0.0, 0.0, math.pi), path)  # facing the path: drive
    assert v > 0 and abs(w) < 1e-9


def test_controller_configs_validate():
    with pytest.raises(ConfigError, match=r"dwa.footprint"):
        DWAConfig(footprint="square").validate()
    with pytest.raises(ConfigError, match=r"dwa.accel"):
        DWAConfig(accel=0.0).validate()
    with pytest.raises(ConfigError, match=r"dwa.lookahead"):
        DWAConfig(lookahead=3.0, local_size=4.0).validate()
    with pytest.raises(ConfigError, match=r"dwa.v_samples"):
        DWAConfig(v_samples=1).validate()
    with pytest.raises(ConfigError, match=r"pure_pursuit.lookahead"):
        PurePursuitConfig(lookahead=-1.0).validate()
    with pytest.raises(ConfigError, match="rotate_threshold"):
        PurePursuitConfig(rotate_threshold=4.0).validate()


@pytest.mark.parametrize("controller", ["dwa", "pure_pursuit"])
def test_plan_and_drive_in_the_two_rooms_env(controller):
    """A* on the true map, then either controller closing the loop through the real env (Pymunk
    skid-steer, decoupled wheel speeds); the scans on the way feed a mapper at the true pose."""
    import gymnasium as gym
    from scipy import ndimage

    import sacnav  # noqa: F401
    from sacnav.planning import Costmap, CostmapConfig, EnvPoseSource, GridConfig, OccupancyGrid, ScanMapper
    from sacnav.planning import plan_path as plan

    for seed in range(3):
        env = gym.make("sacnav/TwoRooms-v0", control_hz=5, action={"mode": "decoupled"})
        env.reset(seed=seed)
        u = env.unwrapped
        truth = OccupancyGrid.from_layout(u.layout, 0.05)
        result = plan(Costmap.from_grid(truth, CostmapConfig.for_robot(u.config.robot)), u.layout.start[:2],
                      u.layout.goal)
        assert result.found
        mapped = OccupancyGrid(GridConfig(resolution=0.05, size=truth.config.size, origin=truth.config.origin))
        mapper = ScanMapper(mapped, EnvPoseSource(env), u.lidar.ray_angles(), u.config.lidar.range_max)
        dwa, pp = DWAController(DWAConfig(), u.config.robot, 0.2), PurePursuit(PurePursuitConfig(), u.config.robot)
        vel = np.zeros(2)
        for _ in range(400):
            pose = mapper.update(u.ranges)
            if controller == "dwa":
                pts = scan_to_points(pose, u.ranges, u.lidar.ray_angles(), u.config.lidar.range_max)
                v, w = dwa.compute(pose, vel, result.path, pts)
            else:
                v, w = pp.compute(pose, result.path)
            _, _, terminated, truncated, info = env.step(np.array(command_to_wheels(v, w, u.config.robot)))
            vel = np.array(u.physics.body_velocity())
            if terminated or truncated:
                break
        assert info["is_success"] and not info["collision"], (seed, info["collision_with"])
        # Within one cell (8-neighbourhood) of the truth: a 25 mm table leg covers a single cell.
        near_truth = ndimage.binary_dilation(truth.occupied(), np.ones((3, 3), bool))
        assert mapped.occupied().sum() > 100 and not (mapped.occupied() & ~near_truth).any()


def test_dwa_takes_obstacles_from_a_costmap_too():
    from sacnav.planning import Costmap, GridConfig, OccupancyGrid

    occ = np.zeros((40, 40), bool)
    occ[18:22, 24:26] = True  # a small block ahead of the robot
    grid = OccupancyGrid.from_occupied(occ, GridConfig(resolution=0.05, size=(2.0, 2.0)))
    cm = Costmap.from_grid(grid)
    pose, path = np.array([1.0, 1.0, 0.0]), np.array([[1.0, 1.0], [1.9, 1.0]])
    dwa = DWAController(DWAConfig(), ROBOT, DT)
    dwa.compute(pose, (0.2, 0.0), path, np.zeros((0, 2)), costmap=cm)
    from_costmap = dwa.last.clearance.copy()
    dwa.compute(pose, (0.2, 0.0), path, cm.cell_to_world(np.argwhere(occ)))
    np.testing.assert_allclose(from_costmap, dwa.last.clearance)
    assert from_costmap.min() < 0.1  # the block is close enough to matter
