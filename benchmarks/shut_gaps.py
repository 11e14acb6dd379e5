"""How often the planner's margin shuts the only way to the goal, on the true map.

The worlds are generated so that the robot's circumscribed disc fits through a passage to the
goal; the navigator's lethal zone is that disc plus ``navigator.margin`` (5 cm). For the
evaluation's test sets and for the training env's own resets, this counts the layouts where A*
on the true map (walls and furniture, no people) finds a path at the bare radius and none with
the margin: the episodes ``navigator.relaxed_margin`` exists for (docs/evaluation.md).

    python benchmarks/shut_gaps.py --world two_rooms --train-resets 2000
    python benchmarks/shut_gaps.py --scenarios none --door-width-range 0.4,0.8   # nav_smooth_narrow_door's
"""

from __future__ import annotations

import argparse

from episode_args import add_test_set_arguments


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_test_set_arguments(parser)
    parser.add_argument("--scenarios", default="long_range,standard,same_room")
    parser.add_argument("--margin", type=float, default=0.05, help="m, navigator.margin")
    parser.add_argument("--train-resets", type=int, default=2000, help="training-env resets to sample")
    parser.add_argument("--train-seed", type=int, default=10_000, help="seed of the first training reset")
    parser.add_argument("--door-width-range", default=None,
                        help="MIN,MAX m: map.door_width_range of the training env (test sets: the fixed door)")
    args = parser.parse_args()

    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.evaluation import evaluation_env_config
    from sacnav.navigation.scenarios import make_test_set, true_map_plan

    env_config = evaluation_env_config({"world": args.world})
    env = SkidSteerNavEnv(config=env_config)
    radius = env_config.robot.circumscribed_radius

    def shut() -> bool:
        layout = env.layout
        return true_map_plan(layout, radius).found and not true_map_plan(layout, radius + args.margin).found

    for scenario in [] if args.scenarios == "none" else args.scenarios.split(","):
        shut_here = []
        for spec in make_test_set(env, scenario, args.episodes, args.seed):
            env.reset(seed=spec.seed, options=spec.options or None)
            if shut():
                shut_here.append(spec.index)
        print(f"{scenario} test set: the margin shuts the way in {len(shut_here)} of {args.episodes} "
              f"episodes {shut_here}", flush=True)
    if args.train_resets < 1:
        return
    count = 0
    door_range = None if args.door_width_range is None else [float(v) for v in args.door_width_range.split(",")]
    env = SkidSteerNavEnv(config=evaluation_env_config({"world": args.world, "map": {"door_width_range": door_range}}))
    for k in range(args.train_resets):
        env.reset(seed=args.train_seed + k)
        count += shut()
    last = args.train_seed + args.train_resets - 1
    print(f"training resets (map.door_width_range={door_range}, seeds {args.train_seed}-{last}): the margin shuts "
          f"the way in {count} of {args.train_resets} ({100 * count / args.train_resets:.2f} %)")


if __name__ == "__main__":
    main()
