"""Reward equations 4.6 to 4.10 on hand-computed states."""

import math
from pathlib import Path

import numpy as np
import pytest

from sacnav.config import RewardConfig
from sacnav.envs.reward import Reward, collision_constants, collision_penalty

FAR = np.full(18, 8.0)


def test_eq4_6_distance_and_terminal():
    r = Reward(RewardConfig(mode="eq4_6"), 18)
    value, _ = r(2.5, np.zeros(2), np.zeros(2), FAR, reached=False, collided=False)
    assert value == pytest.approx(-2.5)
    value, _ = r(0.2, np.zeros(2), np.zeros(2), FAR, reached=True, collided=False)
    assert value == pytest.approx(-0.2 + 10000.0)


def test_eq4_7_action_and_smoothness_penalties():
    r = Reward(RewardConfig(mode="eq4_7", action_weight=0.5, smoothness_weight=0.1), 18)
    value, terms = r(1.0, np.array([2.0, -1.0]), np.array([1.0, 1.0]), FAR, False, False)
    # -1 - 0.5 (2 + 1) - 0.1 ((2-1)^2 + (-1-1)^2)
    assert value == pytest.approx(-1.0 - 1.5 - 0.5)
    assert terms["smoothness"] == pytest.approx(-0.5)


def test_eq4_10_sigmoid_collision_penalty_by_hand():
    cfg = RewardConfig()
    a, b = collision_constants(cfg, 18)
    front_back = [0, 1, 17, 8, 9, 10]
    assert np.all(a[front_back] == cfg.front_back_a) and np.all(b[front_back] == cfg.front_back_b)
    side = [2, 3, 4, 5, 6, 7, 11, 12, 13, 14, 15, 16]
    assert np.all(a[side] == cfg.side_a) and np.all(b[side] == cfg.side_b)
    bins = FAR.copy()
    bins[0] = 0.3
    bins[4] = 0.3
    expected = -(5.0 / (1 + math.exp(4.0 * 0.3)) + 2.0 / (1 + math.exp(8.0 * 0.3)))
    expected -= sum(a[i] / (1 + math.exp(b[i] * 8.0)) for i in range(18) if i not in (0, 4))
    assert collision_penalty(bins, a, b) == pytest.approx(expected)
    # The same gap costs more ahead than beside the robot.
    ahead, beside = FAR.copy(), FAR.copy()
    ahead[0], beside[4] = 0.3, 0.3
    assert collision_penalty(ahead, a, b) < collision_penalty(beside, a, b)


def test_eq4_8_combines_distance_collision_and_terminal():
    cfg = RewardConfig(mode="eq4_8", distance_weight=2.0, collision_weight=3.0)
    r = Reward(cfg, 18)
    bins = FAR.copy()
    bins[9] = 0.5
    pen = collision_penalty(bins, *collision_constants(cfg, 18))
    value, _ = r(1.5, np.zeros(2), np.zeros(2), bins, reached=True, collided=False)
    assert value == pytest.approx(-3.0 + 3.0 * pen + 10000.0)
    value, terms = r(1.5, np.zeros(2), np.zeros(2), bins, reached=False, collided=True)
    assert value == pytest.approx(-3.0 + 3.0 * pen - 1000.0)
    assert terms["collision"] == -1000.0


def test_eq4_8_smooth_is_eq4_8_plus_the_smoothness_penalty():
    cfg = RewardConfig(mode="eq4_8_smooth", action_weight=0.0, smoothness_weight=0.02)
    bins = FAR.copy()
    bins[0] = 0.4
    eq4_8 = Reward(RewardConfig(mode="eq4_8"), 18)
    smooth = Reward(cfg, 18)
    flip, before = np.array([5.0, -5.0]), np.array([-5.0, 5.0])
    value, terms = smooth(2.0, flip, before, bins, False, False)
    # A full flip of both actions: 0.02 (10^2 + 10^2) = 4, on top of eq. 4.8.
    assert terms["smoothness"] == pytest.approx(-4.0) and terms["action"] == 0.0
    assert value == pytest.approx(eq4_8(2.0, flip, before, bins, False, False)[0] - 4.0)
    steady, _ = smooth(2.0, flip, flip, bins, False, False)
    assert steady == pytest.approx(eq4_8(2.0, flip, flip, bins, False, False)[0])
    # The preset's weights are these.
    from omegaconf import OmegaConf

    preset = OmegaConf.load(Path(__file__).resolve().parents[1] / "conf" / "reward" / "eq4_8_smooth.yaml")
    assert (preset.mode, preset.action_weight, preset.smoothness_weight) == ("eq4_8_smooth", 0.0, 0.02)


@pytest.mark.parametrize("mode", ["eq4_6", "eq4_7", "eq4_8", "eq4_8_smooth"])
def test_per_step_contact_term_in_every_mode(mode):
    cfg = RewardConfig(mode=mode, contact_reward=-7.0)
    plain, counted = Reward(cfg, 18), Reward(cfg, 18, per_step_contact=True)
    args = (1.5, np.array([1.0, -2.0]), np.zeros(2), FAR, False, False)
    base, terms = plain(*args, contact=True)
    assert "contact" not in terms  # contact ending episodes: collision_reward is the only cost
    value, terms = counted(*args, contact=True)
    assert terms["contact"] == -7.0 and value == pytest.approx(base - 7.0)
    value, terms = counted(*args, contact=False)
    assert terms["contact"] == 0.0 and value == pytest.approx(base)
    # Reaching the goal while touching pays the terminal reward and the contact.
    value, _ = counted(0.2, np.zeros(2), np.zeros(2), FAR, True, False, contact=True)
    assert value == pytest.approx(plain(0.2, np.zeros(2), np.zeros(2), FAR, True, False)[0] - 7.0)


def test_turn_penalty_charges_the_half_difference_of_the_wheels_that_drove():
    r = Reward(RewardConfig(mode="eq4_8", turn_weight=0.2), 18)
    plain = Reward(RewardConfig(mode="eq4_8"), 18)
    args = (1.0, np.array([5.0, 3.0]), np.zeros(2), FAR, False, False)
    # Coupled A = (5, 3) clips the left wheel at 5: wheels (5, 2), half-difference 1.5 not |A2| = 3.
    value, terms = r(*args, wheels=np.array([5.0, 2.0]))
    assert terms["turn"] == pytest.approx(-0.2 * 1.5)
    assert value == pytest.approx(plain(*args)[0] - 0.3)
    assert r(*args, wheels=np.array([-4.0, 4.0]))[1]["turn"] == pytest.approx(-0.8)
    assert r(*args, wheels=np.array([3.0, 3.0]))[1]["turn"] == 0.0  # straight is free
    assert "turn" not in plain(*args)[1]  # off by default: the thesis's rewards are unchanged
    with pytest.raises(ValueError, match="turn_weight > 0 needs the step's wheel speeds"):
        r(*args)
