"""The thesis's reward functions (eqs. 4.6 to 4.10); see :class:`sacnav.config.RewardConfig`."""

from __future__ import annotations

import numpy as np

from sacnav.config import RewardConfig
from sacnav.sim.lidar import bin_center_angles


def collision_constants(config: RewardConfig, n_bins: int) -> tuple[np.ndarray, np.ndarray]:
    """Per-bin sigmoid constants (a, b) of eq. 4.10: front/back bins and side bins apart."""
    centers = bin_center_angles(n_bins)
    # Angle from the robot's long axis, 0 ahead or behind, pi/2 to the side.
    off_axis = np.abs(np.arctan2(np.sin(centers), np.abs(np.cos(centers))))
    front_back = off_axis <= np.deg2rad(config.front_back_half_angle_deg) + 1e-9
    a = np.where(front_back, config.front_back_a, config.side_a)
    b = np.where(front_back, config.front_back_b, config.side_b)
    return a, b


def collision_penalty(bins: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Eq. 4.10: ``r_c = -sum_i a_i / (1 + exp(b_i X_i))`` over the lidar bins ``X`` (m)."""
    return -float(np.sum(a / (1.0 + np.exp(b * bins))))


class Reward:
    """Computes the configured reward from one step's quantities."""

    def __init__(self, config: RewardConfig, n_bins: int, per_step_contact: bool = False):
        """``per_step_contact``: contact does not end the episode, so each step with contact costs
        ``config.contact_reward`` (the ``contact`` term, present only then)."""
        self.config = config
        self.per_step_contact = per_step_contact
        self.a, self.b = collision_constants(config, n_bins)

    def __call__(
        self,
        distance: float,
        action: np.ndarray,
        previous_action: np.ndarray,
        bins: np.ndarray,
        reached: bool,
        collided: bool,
        contact: bool = False,
        via_point: bool = False,
        wheels: np.ndarray | None = None,
    ) -> tuple[float, dict[str, float]]:
        """Reward and its terms, for the goal ``distance`` (m) after the step, the clipped policy
        ``action`` and the one before it, the lidar ``bins`` (m), how the step ended (``collided``:
        it ended the episode in a collision), whether the robot touched anything (``contact``) and
        the (left, right) ``wheels`` speeds that drove (rad/s; needed by ``turn_weight``)."""
        c = self.config
        terms = {"distance": -c.distance_weight * distance}
        if c.mode in ("eq4_7", "eq4_8_smooth"):
            terms["action"] = -c.action_weight * float(np.abs(action).sum())
            terms["smoothness"] = -c.smoothness_weight * float(np.square(action - previous_action).sum())
        if c.turn_weight:
            if wheels is None:
                raise ValueError("reward.turn_weight > 0 needs the step's wheel speeds (wheels=)")
            # The turn half-difference, not |A2|: in the coupled mapping clipping the faster wheel
            # takes some of the turn away, and this charges what is left.
            terms["turn"] = -c.turn_weight * abs(float(wheels[0]) - float(wheels[1])) / 2.0
        if c.mode in ("eq4_8", "eq4_8_smooth"):
            terms["collision_penalty"] = c.collision_weight * collision_penalty(bins, self.a, self.b)
        terms["terminal"] = c.terminal_reward if reached else 0.0
        if via_point:  # an intermediate via-point of the planner in the loop (task.via_point_spacing)
            terms["via_point"] = c.terminal_reward if c.via_point_reward is None else c.via_point_reward
        collision = c.collision_reward
        if c.collision_mode == "discounted":
            # Staying at this distance for ever would cost distance_weight * d / (1 - gamma): a
            # crash must cost at least that, or ending the episode pays when the goal is far.
            collision -= c.distance_weight * distance / (1.0 - c.discount)
        terms["collision"] = collision if collided else 0.0
        if self.per_step_contact:
            terms["contact"] = c.contact_reward if contact else 0.0
        return float(sum(terms.values())), terms
