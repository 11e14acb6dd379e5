"""What the robot was doing when a person walked into it: a step trace before each contact.

``benchmarks/pedestrian_exposure.py`` splits restaurant pedestrian collisions into those the robot
drove into and those where a walker walked into it, from the committed episode rows; it cannot say
what the robot was doing then. This drives seeded restaurant episodes (by default the validation
seeds from 3,000,000, apart from the test sets) with each controller on the same episodes and keeps
a trace of every step: the commanded forward speed (m/s), whether the safety filter changed the
policy's command, whether the DWA recovery was driving, and the nearest person. For each episode
that ends with a person walking into the robot (the robot's own motion over the last step did not
close the gap, as ``pedestrian_contacts_active`` counts it), it reports over the last ``--window``
s before the contact:

- the median of the commanded speed |v| and the share of those contacts where the robot was all
  but still (mean |v| under 0.03 m/s);
- the share of steps the filter changed the command, the share on which no command kept clear
  for its whole horizon (the filter then sends the one that keeps clear longest) and the share
  the recovery drove;
- where the person came from at contact: ahead of the robot's direction of travel (within 45
  degrees), from the side, or from behind it (the direction of travel is the sign of the last
  command: the policies drive backwards on most steps).

And over all the episodes, the exposure: the seconds driven, the share of them with a person's
centre within 1 m of the robot's, and the walked-into contacts per 100 s of that, which tells a
controller that stays near people from one that is caught more often when it is.

    python benchmarks/contact_trace.py --checkpoint policies/thesis_5hz_restaurant.npz --episodes 40
"""

from __future__ import annotations

import argparse
import dataclasses
from collections import Counter

import numpy as np

from sacnav.envs.nav_env import SkidSteerNavEnv
from sacnav.navigation.controllers import make_controller
from sacnav.navigation.evaluation import deploy_preset, evaluation_env_config, run_episode
from sacnav.navigation.scenarios import make_test_set
from sacnav.policy import load_policy
from sacnav.sim.kinematics import body_velocity

STILL = 0.03  # m/s, mean commanded speed under which the robot counts as standing
NEAR = 1.0  # m, robot centre to a person's centre: a walker this close reaches it within ~1 s
AHEAD = np.deg2rad(45.0)  # rad, half-width of "ahead" and of "behind"


def controllers(config, policy, overrides=()):
    """The hybrid (``+deploy=hybrid``, as the restaurant benches run it, with ``overrides`` of its
    options), the policy with A* alone, dwa_astar, and dwa_astar behind the hybrid's filter, all
    with the hybrid's via-points (0.5 m apart, reached at 0.25 m)."""
    hybrid = deploy_preset("hybrid", overrides)
    nav = hybrid.navigator
    return {
        "sac_astar_shield (hybrid)": lambda: make_controller(
            hybrid.controller, config, policy, nav, dwa=hybrid.dwa, shield=hybrid.shield, recovery=hybrid.recovery),
        "sac_astar": lambda: make_controller("sac_astar", config, policy, nav),
        "dwa_astar": lambda: make_controller("dwa_astar", config, None, nav, dwa=hybrid.dwa),
        "dwa_astar_shield": lambda: make_controller("dwa_astar_shield", config, None, nav, dwa=hybrid.dwa,
                                                    shield=hybrid.shield),
    }


def trace_episode(env, controller, spec) -> tuple[str, int, list[tuple]]:
    """Outcome, active contacts and per step (|v| m/s, v sign, filter changed, recovery drove,
    nearest person's bearing in the robot frame rad, no command kept clear, nearest person's
    centre distance m)."""
    steps: list[tuple] = []
    last = {"interventions": 0, "fallback": 0, "escapes": 0}
    shield = getattr(controller, "shield", None)

    def keep(env, controller) -> None:
        if env.steps == 0:
            return
        v, _ = body_velocity(env.wheels[0], env.wheels[1], env.config.robot)
        shielded = controller.interventions > last["interventions"]
        fallback = controller.fallback_steps > last["fallback"]
        last["interventions"], last["fallback"] = controller.interventions, controller.fallback_steps
        escaped = shield is not None and shield.escapes > last["escapes"]
        last["escapes"] = shield.escapes if shield is not None else 0
        x, y, heading = env.physics.pose
        people = env.crowd.position
        bearing, gap = np.nan, np.inf
        if len(people):
            gaps = np.hypot(people[:, 0] - x, people[:, 1] - y)
            px, py = people[int(np.argmin(gaps))]
            bearing, gap = float(np.arctan2(py - y, px - x) - heading), float(gaps.min())
        steps.append((abs(float(v)), float(np.sign(v)), shielded, fallback, bearing, escaped, gap))

    run = run_episode(env, controller, spec, "standard", 1.0, on_step=keep)
    return run.record.outcome, run.record.pedestrian_contacts_active, steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--checkpoint", default="policies/thesis_5hz_restaurant.npz")
    parser.add_argument("--episodes", type=int, default=40)
    parser.add_argument("--seed", type=int, default=3_000_000)
    parser.add_argument("--window", type=float, default=2.0, help="s before the contact")
    parser.add_argument("--social", action="store_true", help="social-force people instead of random walkers")
    parser.add_argument("--controllers", default="hybrid,sac_astar,dwa_astar", help="which, comma-separated")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                        help="an option over +deploy=hybrid, for the hybrid and the filter of dwa_astar_shield, "
                             "e.g. shield.moving_margin=0.45")
    args = parser.parse_args()
    policy = load_policy(args.checkpoint)
    config = evaluation_env_config(policy.env_raw, policy)
    if args.social:
        config = dataclasses.replace(config, pedestrians=dataclasses.replace(config.pedestrians, model="social_force"))
    env = SkidSteerNavEnv(config=config)
    specs = make_test_set(env, "standard", args.episodes, args.seed)
    window = max(1, round(args.window * config.control_hz))
    print(f"{args.checkpoint}, {config.world} ({config.pedestrians.model}), {args.episodes} episodes from seed "
          f"{args.seed}; the last {window} steps ({args.window:g} s) before each walked-into contact")
    print("| controller | success | pedestrian collisions | other collisions | timeouts | walked into "
          "| median commanded speed (m/s) | all but "
          "still | filter changed the command | no command kept clear | recovery drove "
          "| person came from ahead / side / behind | s driven | share of it within 1 m of a person "
          "| walked into per 100 s within 1 m |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    wanted = args.controllers.split(",")
    if args.set:
        print(f"hybrid with {' '.join(args.set)}")
    for name, build in controllers(config, policy, args.set).items():
        if name.split(" ")[0] not in wanted and not (name.startswith("sac_astar_shield") and "hybrid" in wanted):
            continue
        outcomes: Counter[str] = Counter()
        speeds, still, shielded, fallback, escaped = [], 0, [], [], []
        came: Counter[str] = Counter()
        driven = near = 0
        for spec in specs:
            outcome, active, steps = trace_episode(env, build(), spec)
            outcomes[outcome] += 1
            gaps = np.array([s[6] for s in steps])
            driven, near = driven + len(gaps), near + int((gaps < NEAR).sum())
            if outcome != "collision_pedestrian" or active or not steps:
                continue
            last = np.array(steps[-window:], dtype=np.float64)
            speeds.append(float(np.median(last[:, 0])))
            still += bool(last[:, 0].mean() < STILL)
            shielded.append(float(last[:, 2].mean()))
            fallback.append(float(last[:, 3].mean()))
            escaped.append(float(last[:, 5].mean()))
            # Direction of travel: the last command's sign (its heading, or the reverse of it).
            sign = next((s for s in last[::-1, 1] if s != 0), 1.0)
            rel = float(np.angle(np.exp(1j * (last[-1, 4] + (0.0 if sign > 0 else np.pi)))))
            came["ahead" if abs(rel) <= AHEAD else "behind" if abs(rel) >= np.pi - AHEAD else "side"] += 1
        walked = len(speeds)
        n = sum(outcomes.values())
        if walked:
            cells = (f"{np.median(speeds):.3f} | {still}/{walked} | {np.mean(shielded):.2f} | {np.mean(escaped):.2f} "
                     f"| {np.mean(fallback):.2f} "
                     f"| {came['ahead']} / {came['side']} / {came['behind']}")
        else:
            cells = "- | - | - | - | - | -"
        dt = 1.0 / config.control_hz
        rate = f"{100 * walked / (near * dt):.2f}" if near else "-"
        cells += f" | {driven * dt:.0f} | {near / max(driven, 1):.3f} | {rate}"
        other = n - outcomes["success"] - outcomes["collision_pedestrian"] - outcomes["timeout"]
        print(f"| {name} | {outcomes['success'] / n:.2f} | {outcomes['collision_pedestrian']} | {other} "
              f"| {outcomes['timeout']} | {walked} | {cells} |")


if __name__ == "__main__":
    main()
