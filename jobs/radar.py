"""Landing-radar read jobs (SERVICER LRHTASK/LRHJOB, READV/LRVJOB, RDGIMS; NOVAC PRIO32).

LRHJOB sleeps about 95 ms while the radar samples altitude and LRVJOB about 500 ms for five velocity
samples, RDGIMS running 170 ms into the velocity read (spec 7.1).  The radar's sample-end interrupt
(RADARUPT) wakes them.  Their processor time is the LR allowance of the cost table (estimated).
"""
from __future__ import annotations

from executive import ops
from executive.clock import TICKS_PER_MS

__all__ = ["lrhjob", "lrvjob", "rdgims", "register"]


def _radar_wake(m, key):
    def handler(m):
        yield m.w("interrupts", "RADARUPT")
        yield from m.jobwake(key)
    m.vectors["RADAR"] = handler
    m.request("RADAR")


def lrhjob(m, job, fp):
    """LRHJOB: start an altitude sample, sleep until RADARUPT (about 95 ms), store the reading."""
    yield m.w("jobs", "LRHJOB")
    key = ("LRH", job.id)
    m.at(m.env.now + 95 * TICKS_PER_MS, _radar_wake, m, key)
    yield ops.sleep(key)


def lrvjob(m, job, fp):
    """LRVJOB: five velocity samples over about 500 ms; RDGIMS 170 ms in (a waitlist task)."""
    yield m.w("jobs", "LRVJOB")
    yield from m.waitlist(17, "RDGIMS")
    yield ops.REL_OP
    key = ("LRV", job.id)
    m.at(m.env.now + 500 * TICKS_PER_MS, _radar_wake, m, key)
    yield ops.sleep(key)


def rdgims(m, task, fp):
    """RDGIMS: read the gimbal angles during the velocity read."""
    yield m.w("tasks", "RDGIMS")


def register(m, fp) -> None:
    m.entries["LRHJOB"] = lambda m, job: lrhjob(m, job, fp)
    m.entries["LRVJOB"] = lambda m, job: lrvjob(m, job, fp)
    m.entries["RDGIMS"] = lambda m, task: rdgims(m, task, fp)
