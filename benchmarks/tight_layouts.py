"""What ``map.tight_fraction`` draws, and what it costs: the tight layouts of two_rooms.

    python benchmarks/tight_layouts.py --tight 12 --plain 1000

Draws ``--tight`` layouts with ``map.tight_fraction=1`` (each by rejection among the generator's
own) and times them, and counts how many A* on the true map (the planner's grid, as
``benchmarks/shut_gaps.py``) also calls shut at the navigator's 5 cm margin; then counts the tight
layouts among ``--plain`` ordinary resets by both tests.
"""

from __future__ import annotations

import argparse
import time


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tight", type=int, default=12, help="tight layouts to draw")
    parser.add_argument("--plain", type=int, default=1000, help="ordinary layouts to test")
    parser.add_argument("--margin", type=float, default=0.05, help="m, map.tight_margin and navigator.margin")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    import numpy as np

    from sacnav.config import env_config_from_dict
    from sacnav.navigation.scenarios import true_map_plan
    from sacnav.sim.layouts import WorldGenerator

    def shut_by_astar(layout, radius: float) -> bool:
        return true_map_plan(layout, radius).found and not true_map_plan(layout, radius + args.margin).found

    tight = WorldGenerator(env_config_from_dict({"world": "two_rooms",
                                                 "map": {"tight_fraction": 1.0, "tight_margin": args.margin}}))
    radius = tight.config.robot.circumscribed_radius
    rng = np.random.default_rng(args.seed)
    seconds, agree = [], 0
    for _ in range(args.tight):
        t = time.perf_counter()
        layout = tight.sample(rng)
        seconds.append(time.perf_counter() - t)
        agree += shut_by_astar(layout, radius)
    print(f"{args.tight} tight layouts drawn: median {np.median(seconds):.2f} s each (min {min(seconds):.2f}, "
          f"max {max(seconds):.2f}); A* on the true map calls {agree} of them shut at +{args.margin} m")
    plain = WorldGenerator(env_config_from_dict({"world": "two_rooms"}))
    rng = np.random.default_rng(args.seed + 1)
    by_grid = by_astar = both = 0
    for _ in range(args.plain):
        layout = plain.sample(rng)
        g, a = plain.is_tight(layout), shut_by_astar(layout, radius)
        by_grid, by_astar, both = by_grid + g, by_astar + a, both + (g and a)
    print(f"{args.plain} ordinary layouts: tight by the generator's test {by_grid}, by A* on the true map "
          f"{by_astar}, by both {both}")


if __name__ == "__main__":
    main()
