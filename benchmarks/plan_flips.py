"""How often the via-point navigator sends the robot back: plans that flip between two ways round
an obstacle as the occupancy grid changes.

Runs controllers on episodes of a ``sacnav.evaluate`` test set on the bounded navigator
(``navigator.bounds``, ``relaxed_margin=0``; docs/evaluation.md) at each grid miss probability
(``navigator.miss_probability``) and prints, per episode, the outcome, the steps and the number
of steps at which the path left to the goal (``ViaPointNavigator.remaining_length``) grew by more
than ``--jump`` metres: a new plan round the far side of something.

    python benchmarks/plan_flips.py --checkpoint results/navigator/bench_smooth_select_via05_bounded/seed2/actor.npz \\
        --only 98 --miss 0.4,0.45
"""

from __future__ import annotations

import argparse

import numpy as np
from episode_args import add_test_set_arguments


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--checkpoint", required=True, help="the policy that sac_astar drives")
    parser.add_argument("--controllers", default="sac_astar,dwa_astar")
    add_test_set_arguments(parser)
    parser.add_argument("--bounds", default="0,0,12,6", help="x_min,y_min,x_max,y_max (m): navigator.bounds")
    parser.add_argument("--miss", default="0.4,0.45", help="comma-separated navigator.miss_probability values")
    parser.add_argument("--jump", type=float, default=1.0, help="m of path left gained in one step that counts")
    parser.add_argument("--only", default="", help="comma-separated test-set indices to run (default: all)")
    args = parser.parse_args()

    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.controllers import make_controller
    from sacnav.navigation.evaluation import evaluation_env_config, run_episode
    from sacnav.navigation.navigator import NavigatorConfig
    from sacnav.navigation.scenarios import make_test_set
    from sacnav.policy import load_policy

    policy = load_policy(args.checkpoint)
    env_config = evaluation_env_config({"world": args.world}, policy)
    env = SkidSteerNavEnv(config=env_config)
    specs = make_test_set(env, args.scenario, args.episodes, args.seed)
    if args.only:
        wanted = {int(k) for k in args.only.split(",")}
        specs = [s for s in specs if s.index in wanted]
    bounds = tuple(float(v) for v in args.bounds.split(","))
    print("| controller | miss probability | episode | outcome | steps | path-left jumps |")
    print("|---|---|---|---|---|---|")
    for miss in (float(v) for v in args.miss.split(",")):
        navigator = NavigatorConfig(via_spacing=args.via_spacing, reach_radius=args.reach_radius, bounds=bounds,
                                    relaxed_margin=0.0, miss_probability=miss)
        for name in args.controllers.split(","):
            controller = make_controller(name, env_config, policy if name.startswith("sac") else None, navigator)
            for spec in specs:
                left: list[float] = []

                def on_step(env, controller, left=left):
                    left.append(controller.navigator.remaining_length(env.physics.pose))

                run = run_episode(env, controller, spec, args.scenario, 0.0, on_step=on_step)
                jumps = int(np.sum(np.diff(left) > args.jump))
                print(f"| {name} | {miss:g} | {spec.index} | {run.record.outcome} | {run.record.steps} | {jumps} |",
                      flush=True)


if __name__ == "__main__":
    main()
