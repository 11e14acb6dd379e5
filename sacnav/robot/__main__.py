"""``python -m sacnav.robot``: run an exported policy on the robot, or its dry run."""

from sacnav.robot.runtime import main

if __name__ == "__main__":
    raise SystemExit(main())
