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


def add_navigator_arguments(parser: argparse.ArgumentParser) -> None:
    """``--navigator KEY=VALUE ...``: NavigatorConfig fields beyond spacing and reach, as the
    study benches set them (e.g. ``bounds=[0,0,12,6] relaxed_margin=0.0 miss_probability=0.45``
    for the mapped navigator of ``two_rooms_bench_via05_mapped``)."""
    parser.add_argument("--navigator", nargs="*", default=[], metavar="KEY=VALUE",
                        help="NavigatorConfig fields (YAML values), e.g. bounds=[0,0,12,6] miss_probability=0.45")


def navigator_overrides(items: list[str]) -> dict:
    """The ``--navigator`` items as a mapping of YAML values, for ``sacnav.config.from_dict``
    (which names an unknown key and checks each value's type); a clear error for an item
    without ``=``."""
    import yaml

    out = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep:
            raise SystemExit(f"--navigator {item!r}: expected KEY=VALUE")
        out[key] = yaml.safe_load(text)
    return out
