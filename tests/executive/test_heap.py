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
