"""Record simulated lidar scans in the RPLIDAR's convention for the robot runtime's dry run.

Drives one episode of a sacnav world at 5 Hz and writes, per control step, the scan as the RPLIDAR
A1 would report it (quality, clockwise degrees from the device's 0 mark, mm; angles jittered by up
to 0.3 degrees, as the device's samples do not fall on whole degrees), the robot pose, the goal
and the wheel command. By default the controller is the demo's reactive goal seeker
(sacnav.demo.GoalSeeker), so the file can be remade without a trained policy; with --checkpoint
the policy of a training run drives, in its own env config.

    .venv/bin/python hardware/scripts/record_sim_scans.py   # writes hardware/data/sim_scans_two_rooms.npz
"""

from __future__ import annotations

import argparse
from pathlib import Path

from sacnav.config import env_config_from_dict
from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.robot.lidar import LidarMount
from sacnav.robot.record import record_episode

DATA = Path(__file__).resolve().parent.parent / "data"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--world", default="two_rooms")
    parser.add_argument("--seed", type=int, default=10)
    parser.add_argument("--steps", type=int, default=200, help="at most this many control steps")
    parser.add_argument("--checkpoint", type=Path, help="drive with this training checkpoint's policy")
    parser.add_argument("--mount-yaw", type=float, default=0.0, help="device 0 mark, deg CCW from forward")
    parser.add_argument("--jitter", type=float, default=0.3, help="angle jitter, deg")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args()

    if args.checkpoint:
        from sacnav.policy import load_policy

        policy = load_policy(args.checkpoint)
        if policy.env_config is None:
            parser.error(f"{args.checkpoint} was not trained on a sacnav world")
        config, controller, name = policy.env_config, policy, f"policy {args.checkpoint}"
    else:
        from sacnav.demo import GoalSeeker

        config = env_config_from_dict({"world": args.world, "control_hz": 5})
        controller, name = GoalSeeker(config), "sacnav.demo.GoalSeeker"
    env = SkidSteerNavEnv(config=config)
    recording, _ = record_episode(env, controller, args.seed, args.steps, LidarMount(yaw_deg=args.mount_yaw),
                                  args.jitter, {"controller": name, "made_by": "hardware/scripts/record_sim_scans.py"})
    out = args.out or DATA / f"sim_scans_{config.world}.npz"
    recording.save(out)
    points = sum(len(s) for s in recording.scans)
    print(f"{out}: {len(recording.scans)} scans, {points} returns, outcome {recording.metadata['outcome']}, "
          f"{out.stat().st_size / 1024:.0f} KiB")


if __name__ == "__main__":
    main()
