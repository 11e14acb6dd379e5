"""The command-line arguments that name a test set and its navigator, shared by the scripts that
replay episodes of ``sacnav.evaluate`` (critic_view, failure_analysis, navigator_escapes,
parked_actions), with the evaluation CLI's defaults."""

from __future__ import annotations

import argparse


def add_test_set_arguments(parser: argparse.ArgumentParser, via_spacing: float = 0.5,
                           reach_radius: float | None = 0.25) -> None:
    """``--world --scenario --episodes --seed`` (the test set) and ``--via-spacing
    --reach-radius`` (m; ``reach_radius`` None: NavigatorConfig's default)."""
    parser.add_argument("--world", default="two_rooms")
    parser.add_argument("--scenario", default="long_range")
    parser.add_argument("--episodes", type=int, default=100)
    parser.add_argument("--seed", type=int, default=2_000_000, help="the evaluation CLI's default test set")
    parser.add_argument("--via-spacing", type=float, default=via_spacing, help="m, navigator.via_spacing")
    default = " (default: NavigatorConfig's)" if reach_radius is None else ""
    parser.add_argument("--reach-radius", type=float, default=reach_radius, help="m, navigator.reach_radius" + default)
