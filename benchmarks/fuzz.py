"""Random-action fuzzing of every world in both collision modes.

    .venv/bin/python benchmarks/fuzz.py                       # 1,000,000 steps, seed 0
    .venv/bin/python benchmarks/fuzz.py --steps 50000 --json fuzz.json

The steps are shared evenly among the cases: each world with contact ending episodes (the
default) and with contact only penalised, each with coupled actions and previous-command
encoders (the defaults) and with decoupled actions and measured wheel-speed encoders, plus the
restaurant with social-force pedestrians and at 20 Hz. Actions come from a seeded generator in
bursts: uniform in the action box, saturated (every component at +-limit, held for 1 to 30 steps,
to drive into walls and people at full speed), and beyond the box (up to 3 times the limit, to be
clipped). Episodes reset as they end.

Every step is checked: the observation finite and inside the observation space, the reward and
the info numbers finite, and the deepest overlap of the chassis with a wall or furniture solid
(``info["penetration"]``, the overlap Pymunk's collision detection finds before the solver pushes
the chassis out, maximum over the step's physics steps). Exit status 1 if any check fails or the
worst penetration exceeds ``--max-penetration`` (default 5 mm).

``--unguarded`` turns off the penalty-only mode's guard that stops people short of the robot
(``PhysicsWorld.hold_back``), to measure what it prevents.
"""

from __future__ import annotations

import argparse
import json
import platform
import time
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

WORLDS = ("empty", "two_rooms", "restaurant")
VARIANTS: dict[str, dict[str, Any]] = {
    "default": {},
    "decoupled+wheel_speed": {"action": {"mode": "decoupled"}, "observation": {"encoders": "wheel_speed"}},
    "social_force": {"pedestrians": {"model": "social_force"}},
    "20hz": {"control_hz": 20},
}


def cases() -> list[tuple[str, bool, str]]:
    """(world, terminate_on_collision, variant) of every fuzzed configuration."""
    out = []
    for terminate in (True, False):
        for world in WORLDS:
            for variant in ("default", "decoupled+wheel_speed"):
                out.append((world, terminate, variant))
        out += [("restaurant", terminate, "social_force"), ("restaurant", terminate, "20hz")]
    return out


@dataclass
class CaseResult:
    world: str
    terminate_on_collision: bool
    variant: str
    steps: int = 0
    episodes: int = 0
    contact_steps: int = 0
    pedestrian_contact_steps: int = 0
    nonfinite: int = 0  # steps with a NaN or inf in the observation, reward or info numbers
    outside_space: int = 0  # steps whose observation lies outside the observation space
    worst_penetration: float = 0.0  # m
    worst_at: str = ""  # where: the case's episode (the first reset seeded with the case's seed) and step
    seconds: float = 0.0


class Actions:
    """Seeded bursts of uniform, saturated and beyond-the-box actions."""

    def __init__(self, rng: np.random.Generator, limit: float):
        self.rng, self.limit = rng, limit
        self.left, self.kind, self.held = 0, "uniform", np.zeros(2)

    def __call__(self) -> np.ndarray:
        rng, limit = self.rng, self.limit
        if self.left == 0:
            self.kind = rng.choice(["uniform", "saturated", "beyond"], p=[0.4, 0.4, 0.2])
            self.left = int(rng.integers(1, 31))
            self.held = rng.choice([-limit, limit], size=2)
        self.left -= 1
        if self.kind == "saturated":
            return self.held.copy()
        scale = 3.0 if self.kind == "beyond" else 1.0
        return rng.uniform(-scale * limit, scale * limit, size=2)


def fuzz_case(world: str, terminate: bool, variant: str, steps: int, seed: int, unguarded: bool = False) -> CaseResult:
    from sacnav.envs.nav_env import SkidSteerNavEnv

    env = SkidSteerNavEnv(world, task={"terminate_on_collision": terminate}, **VARIANTS[variant])
    space = env.observation_space
    low, high = space.low, space.high
    rng = np.random.default_rng(seed)
    actions = Actions(rng, env.config.robot.max_wheel_speed)
    res = CaseResult(world, terminate, variant)
    obs, _ = env.reset(seed=seed)
    env.physics.hold_back &= not unguarded
    t0 = time.perf_counter()
    for _ in range(steps):
        obs, reward, terminated, truncated, info = env.step(actions())
        res.steps += 1
        numbers = (reward, info["distance_to_goal"], info["penetration"], info["time"], *info["robot_pose"])
        ped = info["min_pedestrian_distance"]
        if not (np.all(np.isfinite(obs)) and np.all(np.isfinite(numbers)) and (np.isfinite(ped) or ped == np.inf)):
            res.nonfinite += 1
        if obs.dtype != space.dtype or obs.shape != space.shape or not (np.all(obs >= low) and np.all(obs <= high)):
            res.outside_space += 1
        res.contact_steps += info["collision"]
        res.pedestrian_contact_steps += info["collision_with"] == "pedestrian"
        if info["penetration"] > res.worst_penetration:
            res.worst_penetration = float(info["penetration"])
            res.worst_at = f"episode {res.episodes} of the case, step {env.steps}, contact {info['collision_with']}"
        if terminated or truncated:
            res.episodes += 1
            obs, _ = env.reset()
            env.physics.hold_back &= not unguarded
    res.seconds = time.perf_counter() - t0
    return res


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=1_000_000, help="control steps in all (default 1,000,000)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--max-penetration", type=float, default=0.005, help="m (default 0.005)")
    parser.add_argument("--json", default=None, help="also write the results here")
    parser.add_argument("--unguarded", action="store_true", help="people are not stopped short of the robot")
    parser.add_argument("--only", default=None, help="only the cases of this world")
    args = parser.parse_args()

    todo = [c for c in cases() if args.only in (None, c[0])]
    per_case = args.steps // len(todo)
    results = []
    t0 = time.perf_counter()
    for k, (world, terminate, variant) in enumerate(todo):
        r = fuzz_case(world, terminate, variant, per_case + (k < args.steps % len(todo)), args.seed + k,
                      args.unguarded)
        results.append(r)
        print(f"{world:10s} terminate={terminate!s:5s} {variant:22s} {r.steps:7d} steps {r.episodes:5d} episodes "
              f"contact {r.contact_steps:6d} worst {r.worst_penetration * 1000:.2f} mm  nonfinite {r.nonfinite} "
              f"outside {r.outside_space}  {r.steps / r.seconds:.0f} steps/s", flush=True)
    wall = time.perf_counter() - t0

    print()
    print("| world | terminate_on_collision | variant | steps | episodes | contact steps | worst penetration (mm) | "
          "non-finite | outside space |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in results:
        print(f"| {r.world} | {str(r.terminate_on_collision).lower()} | {r.variant} | {r.steps:,} | {r.episodes:,} | "
              f"{r.contact_steps:,} | {r.worst_penetration * 1000:.2f} | {r.nonfinite} | {r.outside_space} |")
    total = sum(r.steps for r in results)
    worst = max(results, key=lambda r: r.worst_penetration)
    bad = sum(r.nonfinite + r.outside_space for r in results)
    print(f"\n{total:,} steps in {wall:.0f} s on {platform.processor() or platform.machine()}; worst penetration "
          f"{worst.worst_penetration * 1000:.2f} mm ({worst.world}, terminate_on_collision="
          f"{str(worst.terminate_on_collision).lower()}, {worst.variant}, {worst.worst_at}); {bad} failed checks")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"steps": total, "seed": args.seed, "wall_s": round(wall, 1),
                       "cases": [asdict(r) for r in results]}, f, indent=2)
    ok = bad == 0 and worst.worst_penetration <= args.max_penetration
    raise SystemExit(0 if ok else 1)


if __name__ == "__main__":
    main()
