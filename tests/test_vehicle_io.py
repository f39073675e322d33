"""jobs/vehicle.py: every read brings the plant up to the machine's instant, and only once per instant."""
from __future__ import annotations

from executive.clock import TICKS_PER_SECOND
from jobs.vehicle import VehicleIO


class Clock:
    def __init__(self):
        self.now = 0


class Plant:
    """Records the instants it is advanced to."""

    def __init__(self):
        self.calls = []
        self.crew = {"attitude_hold": True}
        self.touchdown = None

    def advance(self, t_s):
        self.calls.append(t_s)

    def cdus(self):
        return (0.0, 0.0, 0.0)


def test_one_advance_per_machine_tick():
    env, lm = Clock(), Plant()
    v = VehicleIO(lm, env)
    v.cdus()
    assert v.crew["attitude_hold"] and v.touchdown is None
    assert lm.calls == [0.0]
    env.now = TICKS_PER_SECOND // 2
    v.cdus()
    v.cdus()
    env.now += 1
    v.catch_up()
    assert lm.calls == [0.0, 0.5, (TICKS_PER_SECOND // 2 + 1) / TICKS_PER_SECOND]
