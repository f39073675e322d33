"""The one place that touches SimPy's private event heap.

The processor schedules the end of every piece of work, and the periodic counters their next
overflow, by pushing a bare event straight onto ``Environment._queue`` instead of building a
``Timeout`` (about a third of the machine's run time went into Timeout's checks).  That relies on
three internals of SimPy 4.1, which this module alone knows and ``tests/executive/test_heap.py``
pins:

- ``env._now``: the current time;
- ``env._queue``: a heapq of ``(time, priority, eid, event)`` tuples, ``priority`` 1 (NORMAL) for a
  timeout, ``eid`` from the counter ``env._eid`` so that events at one time and priority run in the
  order they were scheduled;
- ``env.step()`` pops the smallest key and calls each of ``event.callbacks`` with the event, after
  checking ``event._ok`` (a failed event without ``_defused`` raises).

An event pushed here therefore runs exactly where ``env.timeout(delay, value)`` with one callback
would have run it.  pyproject bounds SimPy to the 4.1 series for this reason.
"""
from __future__ import annotations

from heapq import heappush

__all__ = ["NORMAL", "Wake", "push", "pusher", "now"]

NORMAL = 1
"""``simpy.events.NORMAL``: the priority with which ``env.timeout`` schedules."""


class Wake:
    """A minimal SimPy event: what ``env.timeout(d, value)`` with one callback is, without Timeout's
    checks.  ``value`` is handed to the callback as ``event._value``."""

    __slots__ = ("callbacks", "_value")
    _ok = True              # SimPy's step reads it after the callbacks: a Wake never fails

    def __init__(self, value, callback):
        self.callbacks = [callback]
        self._value = value


def pusher(env):
    """A function ``push(t, event)`` that puts ``event`` on ``env``'s heap at absolute tick ``t``,
    keyed exactly as ``env.timeout(t - env.now)`` would key it (the processor's hot path binds it once)."""
    queue = env._queue
    eid = env._eid

    def push(t, event, _queue=queue, _eid=eid, _heappush=heappush, _normal=NORMAL):
        _heappush(_queue, (t, _normal, next(_eid), event))

    return push


def push(env, t, event) -> None:
    """Put ``event`` on ``env``'s heap at absolute tick ``t`` (see ``pusher``)."""
    heappush(env._queue, (t, NORMAL, next(env._eid), event))


def now(env) -> int:
    """The environment's current tick, read without the ``Environment.now`` property."""
    return env._now


def next_time(env):
    """The time of the earliest event on the heap, or None when it is empty."""
    queue = env._queue
    return queue[0][0] if queue else None
