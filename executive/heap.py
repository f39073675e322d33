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

``queue_and_eids(env)`` hands the heap and its eid counter to the one hot path that keys an event
before deciding whether to push it (``Processor.start_periodic``'s ``fire``: the next periodic request
takes its key where the push would take it, and is pushed as ``key + (event,)`` only when it is not the
very next event; otherwise it is handled at once, at its tick, and no event is made for it).

``run_until(env, until)`` is ``env.run(until)`` for an int ``until`` without SimPy's per-event
``step`` call: the same stop event (``URGENT`` at ``until``, scheduled exactly as ``run`` schedules
it, and left on the heap afterwards as ``step`` leaves it), the same pops in the same order, the same
check of a failed event; it returns the number of events it popped, the stop event included (what
counting ``env.step`` calls gives).
"""
from __future__ import annotations

from heapq import heappop, heappush

from simpy.events import URGENT, Event, EventPriority

__all__ = ["NORMAL", "Wake", "push", "pusher", "now", "next_time", "queue_and_eids", "reserve_keys",
           "push_keyed", "run_until"]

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


def reserve_keys(env, ticks) -> list:
    """The heap keys ``(tick, NORMAL, eid)`` that ``env.timeout(tick - env.now)`` made now, once for each of
    ``ticks`` in order, would give those timeouts: the eids are taken from the counter now, so that events
    pushed later with ``push_keyed`` run exactly where those timeouts would have run, without every one of
    them sitting on the heap from the start."""
    eid = env._eid
    return [(t, NORMAL, next(eid)) for t in ticks]


def push_keyed(env, key: tuple, event) -> None:
    """Put ``event`` on ``env``'s heap under a key from ``reserve_keys``."""
    heappush(env._queue, key + (event,))


def now(env) -> int:
    """The environment's current tick, read without the ``Environment.now`` property."""
    return env._now


def queue_and_eids(env):
    """``(env._queue, env._eid)``: SimPy's heap list and the counter its keys' eids come from."""
    return env._queue, env._eid


def next_time(env):
    """The time of the earliest event on the heap, or None when it is empty."""
    queue = env._queue
    return queue[0][0] if queue else None


def run_until(env, until: int) -> int:
    """``env.run(until=until)`` for an int ``until`` (see the module doc); the number of events processed."""
    if not isinstance(until, int):
        raise TypeError(f"run_until needs an int tick, not {until!r}")
    if until <= env._now:
        raise ValueError(f"until ({until}) must be greater than the current simulation time")
    stop = Event(env)
    stop._ok = True
    stop._value = None
    env.schedule(stop, URGENT, until - env._now)
    queue = env._queue
    n = 0
    while True:
        env._now, _, _, event = heappop(queue)
        n += 1
        if event is stop:
            # what step does with the stop event's StopSimulation: the event, with no callbacks left,
            # rescheduled at the same tick ahead of everything (popped, doing nothing, by the next run)
            stop.callbacks = []
            env.schedule(stop, EventPriority(-1))
            return n
        callbacks, event.callbacks = event.callbacks, None
        for callback in callbacks:
            callback(event)
        if not event._ok and not hasattr(event, "_defused"):
            exc = type(event._value)(*event._value.args)
            exc.__cause__ = event._value
            raise exc
