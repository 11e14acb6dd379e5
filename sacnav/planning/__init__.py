"""Classic navigation: occupancy mapping, costmap inflation, A*, via-points, DWA and pure pursuit.

``OccupancyGrid`` fuses lidar scans into a log-odds map (``grid``; files and plots in ``mapio``),
``Costmap`` inflates it by the robot's radius with a graded cost (``costmap``), ``plan_path`` runs
an 8-connected A* on it (``planner``) and ``via_points`` cuts the path into legs (``path``).
``DWAController`` (``dwa``) and ``PurePursuit`` (``pure_pursuit``) are local controllers that
output ``(v m/s, omega rad/s)``. See ``docs/planning.md``.
"""

from sacnav.planning.costmap import INSCRIBED, LETHAL, Costmap, CostmapConfig
from sacnav.planning.dwa import DWAConfig, DWAController, DWADebug
from sacnav.planning.grid import (
    EnvPoseSource,
    GridConfig,
    OccupancyGrid,
    PoseSource,
    RosOccupancyGrid,
    ScanMapper,
    StaticPoseSource,
    rasterize_shapes,
    scan_to_points,
)
from sacnav.planning.mapio import load_npz, load_ros_map, save_npz, save_ros_map, show_map
from sacnav.planning.path import cumulative_length, distance_to_path, point_at, project, via_points
from sacnav.planning.planner import PlannerConfig, PlanResult, astar, path_length, plan_path, simplify_path
from sacnav.planning.pure_pursuit import PurePursuit, PurePursuitConfig
from sacnav.sim.kinematics import command_to_wheels

__all__ = [
    "INSCRIBED",
    "LETHAL",
    "Costmap",
    "CostmapConfig",
    "DWAConfig",
    "DWAController",
    "DWADebug",
    "EnvPoseSource",
    "GridConfig",
    "OccupancyGrid",
    "PlanResult",
    "PlannerConfig",
    "PoseSource",
    "PurePursuit",
    "PurePursuitConfig",
    "RosOccupancyGrid",
    "ScanMapper",
    "StaticPoseSource",
    "astar",
    "command_to_wheels",
    "cumulative_length",
    "distance_to_path",
    "load_npz",
    "load_ros_map",
    "path_length",
    "plan_path",
    "point_at",
    "project",
    "rasterize_shapes",
    "save_npz",
    "save_ros_map",
    "scan_to_points",
    "show_map",
    "simplify_path",
    "via_points",
]
