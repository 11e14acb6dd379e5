"""A recovery behaviour for a learned local controller: when it stops making progress along the
plan, a classic one drives for a while.

A policy behind the safety filter can deadlock: at a door frame it keeps pushing into the frame
and the filter keeps holding it 3 cm off, until the episode times out. A policy alone can also
circle or hover short of a via-point. :class:`ProgressMonitor` watches the length of A* path left
to the goal (m), the measure of progress that a detour around a wall does not spoil (the straight
distance to the goal grows on a detour); when it has not shrunk by ``min_progress`` within
``patience`` s, the episode is *stuck*, and the controller hands ``handover`` s of control to a
DWA on the same path, then gives it back. This is the progress checker plus recovery behaviour of
classic navigation stacks (Nav2 fails a controller that has not moved 0.5 m in 10 s), with the
planner's local controller as the recovery.

``fallback="sample"`` keeps the policy in charge instead: for the handover it draws each command
from the policy's own Gaussian, the stochastic policy that training ran, rather than taking its
mean. A deterministic policy can park where its mean command is zero and the zero command it
feeds back as the encoder stand-in keeps it there, a fixed point that the stochastic policy of
training left at once (docs/benchmarks.md, "where the obs_scaled policies fail").

The steps driven by the recovery are counted (``fallback_steps`` in the evaluation's CSV), so a
table says how much of an episode the learned part drove.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sacnav.config import ConfigError, check_non_negative, check_positive

FALLBACKS = ("dwa", "sample")  # who drives a handover: the planner's DWA, or the policy's own samples


@dataclass
class RecoveryConfig:
    """Options of :class:`ProgressMonitor` (m, s). ``patience`` 0 turns the recovery off."""

    patience: float = 0.0  # s the remaining path may go without shrinking by min_progress; 0: never recover
    min_progress: float = 0.5  # m the remaining path must shrink by within patience
    handover: float = 5.0  # s the fallback controller drives once the episode is stuck
    fallback: str = "dwa"  # "dwa": DWA on the A* path; "sample": the policy's actions drawn from its Gaussian
    seed: int = 0  # fallback "sample": its generator's seed, mixed with each episode's start pose and goal

    @property
    def enabled(self) -> bool:
        return self.patience > 0

    def validate(self) -> RecoveryConfig:
        """Check every value; raise :class:`~sacnav.config.ConfigError` naming the first bad one."""
        check_non_negative("recovery.patience", self.patience)
        check_positive("recovery.min_progress", self.min_progress)
        check_positive("recovery.handover", self.handover)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ConfigError(f"recovery.seed must be an integer >= 0, got {self.seed!r}")
        if self.fallback not in FALLBACKS:
            raise ConfigError(f"unknown recovery.fallback {self.fallback!r}; valid choices: {', '.join(FALLBACKS)}")
        return self


class ProgressMonitor:
    """Counts control steps of ``dt`` s and says, each step, whether the fallback drives it.

    :meth:`step` takes the path length left to the goal (m). Progress is a drop of
    ``min_progress`` below the length at the last progress (the baseline). After
    ``patience`` s without one, the next ``handover`` s are the fallback's; then the clock starts
    again from the length reached.
    """

    def __init__(self, config: RecoveryConfig, dt: float):
        self.config = config.validate()
        check_positive("dt", dt)
        self.patience_steps = max(1, math.ceil(config.patience / dt - 1e-9))
        self.handover_steps = max(1, math.ceil(config.handover / dt - 1e-9))
        self.fallback_steps = 0
        self.reset(math.inf)

    def reset(self, remaining: float, plans: int = 0) -> None:
        """Start an episode with ``remaining`` m of path to the goal, ``plans`` paths found so far."""
        self.fallback_steps = 0  # steps of this episode driven by the fallback
        self._baseline, self._plans = remaining, plans
        # Steps since the last progress. The first step of an episode sees the reset's own state,
        # so it starts at -1: the fallback takes over after ``patience`` s, not one step sooner.
        self._idle = -1
        self._left = 0  # steps of the current handover still to drive

    def step(self, remaining: float, plans: int = 0) -> bool:
        """Whether the fallback drives this step, given ``remaining`` m of path to the goal and the
        number of paths the planner has found so far (a new path that is longer, around what the
        scan has just shown, moves the baseline up to it; the clock keeps running; a failed plan
        leaves the path, and so the baseline, as it was)."""
        if plans != self._plans:
            self._plans = plans
            self._baseline = max(self._baseline, remaining)
        if self._left == 0:
            if remaining <= self._baseline - self.config.min_progress:
                self._baseline, self._idle = remaining, 0
                return False
            self._idle += 1
            if self._idle < self.patience_steps:
                return False
            self._left = self.handover_steps
        self._left -= 1
        self.fallback_steps += 1
        if self._left == 0:  # the policy drives again, with a fresh allowance from here
            self._baseline, self._idle = remaining, 0
        return True
