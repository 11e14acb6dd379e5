"""What the policy commands where a sac_astar episode parks: its action mean and spread there.

A timeout is *parked* when the robot moved less than ``--standing`` m over the last
``--stall-window`` s (the failure analysis's "standing"). For each parked episode of the seeded test
set this replays it, takes the policy's last observation and prints the actor's Gaussian there:
``tanh(mean)`` (the deterministic command, in units of the action limit) and the std of the
pre-tanh Gaussian that training sampled from. It then moves the current target out along its
bearing (every stacked frame's goal offset scaled to ``--distances`` m, bearing and everything else
unchanged) and prints ``tanh(mean)`` again: whether the same scene with a farther via-point would
make the policy drive.

    python benchmarks/parked_actions.py --checkpoint results/navigator/obs_scaled/nav_obs_scaled/seed1/actor.npz \\
        --via-spacing 0.5 --reach-radius 0.25 --episodes 100

Episodes run one at a time (``--only`` replays the listed test-set indices, e.g. those of a
failure analysis's failures.csv); writes nothing but its table.
"""

from __future__ import annotations

import argparse

import numpy as np
from episode_args import add_test_set_arguments


def actor_gaussian(policy, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The actor's pre-tanh mean and std for one observation (a torch checkpoint or a numpy file)."""
    from sacnav.policy import can_sample

    if not can_sample(policy):
        raise SystemExit(f"{policy.path}: the action spread needs a .pt checkpoint or an .npz file, not ONNX")
    return policy.gaussian(np.asarray(obs, dtype=np.float32))


def target_moved_out(obs: np.ndarray, names: list[str], distance: float, unit: float) -> np.ndarray:
    """``obs`` with each stacked frame's goal offset stretched along its bearing to ``distance`` m
    (``unit``: metres per observation unit of the goal entries)."""
    n = len(names)
    ix, iy = names.index("goal_x"), names.index("goal_y")
    out = obs.copy()
    for k in range(len(obs) // n):
        gx, gy = out[k * n + ix], out[k * n + iy]
        r = float(np.hypot(gx, gy)) * unit
        if r > 0:
            out[k * n + ix], out[k * n + iy] = gx * distance / r, gy * distance / r
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", required=True, help="a training checkpoint, weights.pt or actor.npz")
    add_test_set_arguments(parser)
    parser.add_argument("--stall-window", type=float, default=30.0, help="s")
    parser.add_argument("--standing", type=float, default=0.05, help="m moved over the stall window at most")
    parser.add_argument("--distances", default="0.5,1,2", help="m, where to move the target out to")
    parser.add_argument("--only", default="", help="comma-separated test-set indices to replay (default: all)")
    args = parser.parse_args()

    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.controllers import make_controller
    from sacnav.navigation.evaluation import evaluation_env_config, run_episode
    from sacnav.navigation.navigator import NavigatorConfig
    from sacnav.navigation.scenarios import make_test_set, reference_length
    from sacnav.policy import load_policy

    policy = load_policy(args.checkpoint)
    env_config = evaluation_env_config({"world": args.world}, policy)
    env = SkidSteerNavEnv(config=env_config)
    navigator = NavigatorConfig(via_spacing=args.via_spacing, reach_radius=args.reach_radius)
    controller = make_controller("sac_astar", env_config, policy, navigator)
    names = controller.observations.frame_names()
    unit = env_config.lidar.range_max if env_config.observation.scale else 1.0
    distances = [float(d) for d in args.distances.split(",") if d]
    specs = make_test_set(env, args.scenario, args.episodes, args.seed)
    if args.only:
        wanted = {int(i) for i in args.only.split(",")}
        specs = [s for s in specs if s.index in wanted]
    window = round(args.stall_window * env_config.control_hz)
    head = " | ".join(f"target at {d:g} m: tanh(mean)" for d in distances)
    lines = [f"# Parked sac_astar episodes of {args.checkpoint} ({args.world} {args.scenario}, via-points "
             f"{args.via_spacing:g} m apart, reached at {args.reach_radius:g} m; parked: moved under "
             f"{args.standing:g} m in the last {args.stall_window:g} s)", "",
             f"| episode | to the via-point (m) | tanh(mean) A1, A2 | std A1, A2 | {head} |",
             "|---|---|---|---|" + "---|" * len(distances)]
    parked_means = []
    for spec in specs:
        env.reset(seed=spec.seed, options=spec.options or None)
        ref = reference_length(env.layout, env_config.robot.circumscribed_radius)[0]
        run = run_episode(env, controller, spec, args.scenario, ref)
        traj = np.asarray(run.trajectory)
        if run.record.outcome != "timeout" or len(traj) <= window:
            continue
        if float(np.hypot(*(traj[-1, :2] - traj[-1 - window, :2]))) >= args.standing:
            continue
        obs = controller.observations.observation()
        mean, std = actor_gaussian(policy, obs)
        parked_means.append(np.tanh(mean))
        to_via = float(np.hypot(*(traj[-1, :2] - run.via_points[-1])))
        moved = [np.tanh(actor_gaussian(policy, target_moved_out(obs, names, d, unit))[0]) for d in distances]
        cells = " | ".join(f"{m[0]:+.2f}, {m[1]:+.2f}" for m in moved)
        lines.append(f"| {spec.index} | {to_via:.2f} | {np.tanh(mean)[0]:+.2f}, {np.tanh(mean)[1]:+.2f} | "
                     f"{std[0]:.2f}, {std[1]:.2f} | {cells} |")
    if parked_means:
        worst = float(np.max(np.abs(parked_means)))
        lines += ["", f"{len(parked_means)} parked; largest |tanh(mean)| at the parked observation: {worst:.2f}."]
    else:
        lines += ["", "No parked episode."]
    print("\n".join(lines))


if __name__ == "__main__":
    main()
