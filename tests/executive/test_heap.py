"""executive.heap relies on SimPy internals; these tests pin every one of them (see its docstring)."""
from __future__ import annotations

import re
import tomllib
from importlib.metadata import version
from pathlib import Path

import simpy
import simpy.events

from executive import heap


def test_normal_is_simpys_timeout_priority():
    assert heap.NORMAL == simpy.events.NORMAL


def test_timeout_key_layout_is_time_priority_eid_event():
    env = simpy.Environment()
    ev = env.timeout(7, value="x")
    (key,) = env._queue
    assert len(key) == 4
    t, priority, eid, event = key
    assert (t, priority, event) == (7, heap.NORMAL, ev)
    assert isinstance(eid, int)
    env.timeout(7)
    assert env._queue[1][2] > eid or env._queue[0][2] > eid      # eids increase


def test_pushed_wake_runs_exactly_where_an_equal_timeout_would():
    """Timeouts and Wakes at one tick run in scheduling order (eid), earlier ticks first."""
    env = simpy.Environment()
    seen = []
    env.timeout(5).callbacks.append(lambda e: seen.append("timeout@5 first"))
    heap.push(env, 5, heap.Wake("w", lambda e: seen.append(f"wake@5 {e._value}")))
    env.timeout(5).callbacks.append(lambda e: seen.append("timeout@5 last"))
    push = heap.pusher(env)
    push(3, heap.Wake(None, lambda e: seen.append(f"wake@3 now={heap.now(env)}")))
    assert heap.next_time(env) == 3
    env.run()
    assert seen == ["wake@3 now=3", "timeout@5 first", "wake@5 w", "timeout@5 last"]
    assert heap.next_time(env) is None


def test_reserved_keys_run_where_the_timeouts_made_at_reservation_would():
    """Keys reserved at t = 0 for ticks 5 and 9, pushed only later: the events run exactly where two
    timeouts made at t = 0 would have run, ahead of a timeout at tick 5 made in between."""
    def run(reserve: bool) -> list:
        env = simpy.Environment()
        seen = []
        if reserve:
            k5, k9 = heap.reserve_keys(env, [5, 9])
        else:
            env.timeout(5).callbacks.append(lambda e: seen.append("change@5"))
            env.timeout(9).callbacks.append(lambda e: seen.append("change@9"))
        env.timeout(5).callbacks.append(lambda e: seen.append("other@5"))
        env.timeout(9).callbacks.append(lambda e: seen.append("other@9"))
        if reserve:
            def at5(e):
                seen.append("change@5")
                heap.push_keyed(env, k9, heap.Wake(None, lambda e: seen.append("change@9")))
            env.timeout(2).callbacks.append(lambda e: heap.push_keyed(env, k5, heap.Wake(None, at5)))
        env.run()
        return [s for s in seen]

    assert run(True) == run(False) == ["change@5", "other@5", "change@9", "other@9"]


def test_step_reads_ok_and_callbacks_only():
    """A Wake has no ``_defused``: SimPy's step must only need ``callbacks`` and ``_ok``."""
    env = simpy.Environment()
    heap.push(env, 1, heap.Wake(3, lambda e: None))
    env.step()
    assert env.now == 1


def test_pyproject_bounds_simpy_to_the_series_pinned_here():
    text = (Path(__file__).resolve().parents[2] / "pyproject.toml").read_text()
    deps = tomllib.loads(text)["project"]["dependencies"]
    (spec,) = [d for d in deps if d.startswith("simpy")]
    assert spec == "simpy>=4.1,<4.2"
    assert re.match(r"4\.1(\.|$)", version("simpy"))


def _schedule_mix(env, seen):
    """Timeouts and Wakes at shared ticks, some pushing more at the same tick and later."""
    push = heap.pusher(env)

    def chain(e, k=0):
        seen.append(("chain", heap.now(env), k))
        if k < 3:
            push(env._now, heap.Wake(None, lambda e, k=k: chain(e, k + 1)))       # same tick, after the rest
            push(env._now + 5, heap.Wake(None, lambda e, k=k: chain(e, k + 10)))
    for t in (0, 5, 5, 10, 20, 20):
        env.timeout(t).callbacks.append(lambda e, t=t: seen.append(("timeout", heap.now(env), t)))
    push(5, heap.Wake(None, chain))
    push(20, heap.Wake(None, lambda e: seen.append(("at the stop tick", heap.now(env)))))


def test_run_until_processes_what_env_run_processes_in_the_same_order():
    """heap.run_until(env, t) = env.run(until=t): same events, order and clock; events at t itself wait
    for the next run (the stop event is URGENT); it counts the events it ran."""
    runs = []
    for use_heap in (False, True):
        env = simpy.Environment()
        seen = []
        _schedule_mix(env, seen)
        counts = []
        for until in (5, 20, 40):
            if use_heap:
                counts.append(heap.run_until(env, until))
            else:
                env.run(until=until)
            seen.append(("stopped", env.now))
        runs.append((seen, env.now, len(env._queue), counts))
    (a, now_a, left_a, _), (b, now_b, left_b, counts) = runs
    assert a == b and now_a == now_b == 40 and left_a == left_b
    assert ("at the stop tick", 20) in a and a.index(("at the stop tick", 20)) > a.index(("stopped", 20))
    assert sum(counts) == len([x for x in b if x[0] != "stopped"]) + 3 + 2     # + 3 stops, + 2 left by them


def test_run_until_rejects_a_tick_not_ahead_and_raises_a_failed_event():
    env = simpy.Environment()
    heap.run_until(env, 3)
    try:
        heap.run_until(env, 3)
    except ValueError:
        pass
    else:
        raise AssertionError("run_until accepted a tick not ahead of now")
    ev = simpy.Event(env)
    ev.fail(RuntimeError("boom"))
    try:
        heap.run_until(env, 10)
    except RuntimeError as e:
        assert str(e) == "boom"
    else:
        raise AssertionError("a failed event did not crash the run")
