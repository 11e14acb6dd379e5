"""Navigation metrics against hand-computed episodes."""

import math

import numpy as np
import pytest

from sacnav.envs.rollout import outcome_of
from sacnav.navigation.metrics import (
    EpisodeRecord,
    mean_interval,
    paired_success,
    summarize,
    wilson_interval,
)


def record(outcome, time=10.0, path=5.0, ref=4.0, ped=math.inf, discomfort=0, steps=50, **kw):
    return EpisodeRecord("c", "w", "standard", kw.pop("episode", 0), 0, outcome, steps, time, path, ref,
                         ref, ped, discomfort, **kw)


def test_outcome_precedence():
    hit = {"collision": True, "collision_with": "static", "is_success": False}
    assert outcome_of(hit, terminated=True, truncated=False) == "collision_static"
    ped = {"collision": True, "collision_with": "pedestrian", "is_success": False}
    assert outcome_of(ped, terminated=True, truncated=False) == "collision_pedestrian"
    # The env reports contact and success in one step only where contact does not end episodes
    # (penalty-only mode): the goal was reached, the contact is counted apart (contact_steps).
    both = {"collision": True, "collision_with": "static", "is_success": True}
    assert outcome_of(both, terminated=True, truncated=False) == "success"
    # Penalty-only mode again: a contact on the last step of a truncated episode is no collision end.
    assert outcome_of(hit, terminated=False, truncated=True) == "timeout"
    assert outcome_of({"collision": False, "is_success": True}, True, False) == "success"
    assert outcome_of({"collision": False, "is_success": False}, False, True) == "timeout"
    with pytest.raises(ValueError, match="without success or collision"):
        outcome_of({"collision": False, "is_success": False}, True, False)


def test_spl_by_hand():
    assert record("success", path=5.0, ref=4.0).spl == pytest.approx(0.8)
    # A path shorter than the reference (the reference is inflated) counts as 1, not more.
    assert record("success", path=3.0, ref=4.0).spl == 1.0
    assert record("timeout", path=4.0, ref=4.0).spl == 0.0


def test_wilson_interval_known_values():
    # 8 of 10: Wilson 95 % interval [0.4902, 0.9433] (standard tables).
    e = wilson_interval(8, 10)
    assert e.value == 0.8
    assert e.low == pytest.approx(0.4902, abs=1e-4)
    assert e.high == pytest.approx(0.9433, abs=1e-4)
    # All successes: the upper end stays at 1, the lower end below it.
    e = wilson_interval(20, 20)
    assert e.high == 1.0 and e.low == pytest.approx(0.8389, abs=1e-4)
    assert wilson_interval(0, 20).low == 0.0
    assert math.isnan(wilson_interval(0, 0).value)


def test_mean_interval_student_t():
    # Mean 2, sample std 1, n = 3: half-width t(0.975, 2) / sqrt(3) = 4.3027 / 1.7321 = 2.4841.
    e = mean_interval([1.0, 2.0, 3.0])
    assert e.value == 2.0
    assert e.high - e.value == pytest.approx(2.4841, abs=1e-4)
    assert mean_interval([5.0]).low == 5.0
    # Clipped to the metric's range: SPL near 1 cannot have an upper end above 1.
    assert mean_interval([1.0, 1.0, 0.5], (0.0, 1.0)).high == 1.0


def test_summary_of_hand_made_episodes():
    recs = [
        record("success", time=10.0, path=5.0, ref=4.0, ped=0.5, discomfort=0, steps=50),
        record("success", time=20.0, path=4.0, ref=4.0, ped=0.1, discomfort=10, steps=100),
        record("collision_static", time=3.0, path=1.0, ped=1.0, steps=15),
        record("collision_pedestrian", time=4.0, path=2.0, ped=-0.01, discomfort=5, steps=20),
        record("timeout", time=160.0, path=9.0, ped=math.inf, steps=800),
    ]
    s = summarize(recs)
    assert s["success_rate"].value == 0.4
    assert s["collision_rate"].value == 0.4
    assert s["collision_static_rate"].value == 0.2
    assert s["collision_pedestrian_rate"].value == 0.2
    assert s["timeout_rate"].value == 0.2
    # Navigation time over successes only.
    assert s["navigation_time"].value == 15.0 and s["navigation_time"].n == 2
    assert s["path_length"].value == pytest.approx(21.0 / 5)
    assert s["spl"].value == pytest.approx((0.8 + 1.0) / 5)
    # Episodes without people (inf) are left out of the pedestrian metrics.
    assert s["min_pedestrian_distance"].n == 4
    assert s["min_pedestrian_distance"].value == pytest.approx((0.5 + 0.1 + 1.0 - 0.01) / 4)
    assert s["discomfort_frequency"].value == pytest.approx((0 + 0.1 + 0 + 0.25) / 4)
    assert s["collision_pedestrian_active_rate"].value == 0.0  # the person walked into the robot
    # Contacts the robot moved into count only where the episode ended on a person (penalty-only
    # episodes keep going through theirs).
    recs[3] = record("collision_pedestrian", pedestrian_contacts_active=1)
    recs[4] = record("timeout", pedestrian_contacts_active=3)
    s = summarize(recs)
    assert s["collision_pedestrian_active_rate"].value == 0.2 and s["collision_pedestrian_rate"].value == 0.2
    assert s["pedestrian_contacts_active"].value == pytest.approx(4 / 5)


def test_paired_success_mcnemar_exact():
    a = [record("success", episode=k) for k in range(10)]
    # b fails episodes 0-5, solves 6-9; a solves everything: 6 discordant, all for a.
    b = [record("timeout" if k < 6 else "success", episode=k) for k in range(10)]
    c = paired_success(a, b)
    assert (c.both, c.only_a, c.only_b, c.neither) == (4, 6, 0, 0)
    # Two-sided exact binomial: 2 * 0.5^6 = 0.03125.
    assert c.p_value == pytest.approx(0.03125)
    assert paired_success(a, a).p_value == 1.0
    with pytest.raises(ValueError, match="same episodes"):
        paired_success(a, b[:5])


def test_bad_outcome_rejected():
    with pytest.raises(ValueError, match="outcome must be one of"):
        record("crashed")


def test_csv_row_round_trip():
    r = record("success", replans=3, final_distance=0.2, contact_steps=4, plan_failures=2, plan_retries=1,
               pedestrian_contacts_active=1, shield_steps=7, fallback_steps=5, critic_picks=6, relaxed_plans=8)
    row = {k: str(v) for k, v in r.row().items()}
    assert EpisodeRecord.from_row(row) == r
    # The later columns come last, after the derived ones, and older files without them still load.
    later = ["contact_steps", "plan_failures", "plan_retries", "pedestrian_contacts_active", "shield_steps",
             "fallback_steps", "critic_picks", "relaxed_plans"]
    assert list(row)[-10:] == ["spl", "discomfort_frequency", *later]
    old = {k: v for k, v in row.items() if k not in later}
    loaded = EpisodeRecord.from_row(old)
    assert loaded.plan_retries == loaded.pedestrian_contacts_active == loaded.shield_steps == 0
    assert loaded.fallback_steps == loaded.critic_picks == loaded.relaxed_plans == 0


def test_path_length():
    from sacnav.planning import path_length

    assert path_length(np.array([[0, 0], [3, 4], [3, 5]], float)) == pytest.approx(6.0)
    assert path_length(np.zeros((1, 2))) == 0.0
