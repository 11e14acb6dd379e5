"""What the critics see before a sac_astar episode ends: Q of the policy's mean, of the selection's
choice, and over the whole action box.

Replays test-set episodes under ``sac_astar`` with a critic selection (``selection.candidates``)
and prints, for each of the last ``--last`` steps, ``min_e Q_e(s, a)`` of the deterministic
command ``tanh(mean)``, of the chosen candidate, and the least and greatest over a grid of
``--grid`` x ``--grid`` actions spanning [-1, 1]^2 (the whole action box, in the normalised units
the critics take). If the critics foresaw a collision, the values would fall steeply in the last
steps and the box's best would differ from the mean's; if the box is flat, no choice among
actions can help.

    python benchmarks/critic_view.py --policy results/navigator/smooth/nav_smooth/seed2/actor.npz \\
        --critic results/navigator/smooth/nav_smooth/seed2/weights.pt --only 9

The test set is the evaluation CLI's (``--seed``, ``--episodes``); writes nothing but its table.
"""

from __future__ import annotations

import argparse
import itertools

import numpy as np
from episode_args import add_test_set_arguments


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--policy", required=True, help="the actor: actor.npz or a .pt checkpoint")
    parser.add_argument("--critic", required=True, help="the .pt checkpoint holding its critics (weights.pt)")
    add_test_set_arguments(parser)
    parser.add_argument("--candidates", type=int, default=16, help="selection.candidates")
    parser.add_argument("--only", required=True, help="comma-separated test-set indices to replay")
    parser.add_argument("--last", type=int, default=10, help="steps before the end to print")
    parser.add_argument("--grid", type=int, default=21, help="actions per axis of the box's grid")
    args = parser.parse_args()

    from sacnav.envs.nav_env import SkidSteerNavEnv
    from sacnav.navigation.controllers import make_controller
    from sacnav.navigation.evaluation import evaluation_env_config, run_episode
    from sacnav.navigation.navigator import NavigatorConfig
    from sacnav.navigation.scenarios import make_test_set, reference_length
    from sacnav.navigation.selection import SelectionConfig
    from sacnav.policy import load_policy

    policy = load_policy(args.policy)
    env_config = evaluation_env_config({"world": args.world}, policy)
    env = SkidSteerNavEnv(config=env_config)
    navigator = NavigatorConfig(via_spacing=args.via_spacing, reach_radius=args.reach_radius)
    controller = make_controller("sac_astar", env_config, policy, navigator,
                                 selection=SelectionConfig(candidates=args.candidates, critic=args.critic))
    selection = controller.selection
    axis = np.linspace(-1.0, 1.0, args.grid)
    box = np.array(list(itertools.product(axis, axis)))
    specs = make_test_set(env, args.scenario, args.episodes, args.seed)
    choose = selection.normalised
    for index in (int(k) for k in args.only.split(",") if k):
        spec = specs[index]
        env.reset(seed=spec.seed, options=spec.options or None)
        ref = reference_length(env.layout, env_config.robot.circumscribed_radius)[0]
        seen: list[tuple[np.ndarray, np.ndarray]] = []

        def record(obs: np.ndarray, _seen=seen) -> np.ndarray:
            action = choose(obs)
            _seen.append((np.asarray(obs, np.float32).copy(), action))
            return action

        selection.normalised = record
        run = run_episode(env, controller, spec, args.scenario, ref)
        print(f"\nepisode {index} (seed {spec.seed}): {run.record.outcome} after {run.record.steps} steps, "
              f"critics' picks {run.record.critic_picks}")
        print("| step | Q(mean) | Q(chosen) | box min | box max | box argmax | tanh(mean) | chosen |")
        print("|---|---|---|---|---|---|---|---|")
        for k in range(max(len(seen) - args.last, 0), len(seen)):
            obs, action = seen[k]
            mean = np.tanh(policy.gaussian(obs)[0])
            q_mean, q_chosen = selection.scores(obs, np.vstack([mean, action]))
            q_box = selection.scores(obs, box)
            best = box[int(np.argmax(q_box))]
            print(f"| {k} | {q_mean:.0f} | {q_chosen:.0f} | {q_box.min():.0f} | {q_box.max():.0f} | "
                  f"({best[0]:+.1f}, {best[1]:+.1f}) | ({mean[0]:+.2f}, {mean[1]:+.2f}) | "
                  f"({action[0]:+.2f}, {action[1]:+.2f}) |")


if __name__ == "__main__":
    main()
