"""The loop's time: :class:`Clock` (s, monotonic), the wall clock on the robot, and a fake one
that advances only when slept, for dry runs and tests at full speed."""

from __future__ import annotations

import time
from typing import Protocol


class Clock(Protocol):
    """Time in s, monotonic; ``sleep`` returns once ``seconds`` have passed on this clock."""

    def now(self) -> float: ...

    def sleep(self, seconds: float) -> None: ...


class RealClock:
    """Monotonic wall-clock time (s)."""

    def now(self) -> float:
        return time.monotonic()

    def sleep(self, seconds: float) -> None:
        time.sleep(max(seconds, 0.0))


class FakeClock:
    """Simulated time that advances only when slept: dry runs and tests at full speed."""

    def __init__(self, start: float = 0.0):
        self.t = start

    def now(self) -> float:
        return self.t

    def sleep(self, seconds: float) -> None:
        self.t += max(seconds, 0.0)
