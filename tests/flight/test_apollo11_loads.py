"""Apollo 11's two extra loads on a descent state (scenario apollo11-loads-lm131r1-p64: LM131R1's P64 from
high gate, the RR-CDU counters at 15 % from 0 s, V16N68E keyed at 10 s, ENTER at 13 s).

Shown (the mechanism of apollo11.md 4.4 (2), 5.3): the 15 % alone leaves P64 below overload (no alarm);
the monitor's MONDO (PRIO30, every second) pushes each SERVICER past the next READACCS, SERVICERs stack up
holding VACs (READACCS's FINDVAC is unconditional) and the sixth FINDVAC finds none: 31201, a restart
that drops the monitor (STARTSB2), after which the load is below 1 again and no alarm follows.
"""
from __future__ import annotations

import tomllib

from executive.trace import Trace
from tloss import runner
from tloss.scenario import BUILTIN

TPS = 1_024_000


def _run(path_or_name):
    tr = Trace(detail=False)
    s = runner.run(runner.build_config(path_or_name), tr)
    return s, list(tr.records)


def test_the_monitor_tips_p64_at_15_percent_into_1201(tmp_path):
    s, rec = _run("apollo11-loads-lm131r1-p64")
    assert [a["code"] for a in s["alarms"]] == ["31201"] and s["restarts"] == 1
    t_alarm = next(t for t, k, n, d in rec if k == "alarm")
    assert 13 * TPS < t_alarm < 33 * TPS                     # within 20 s of the ENTER at 13 s
    # the VAC holders at the alarm: five SERVICER jobs (one of them the sleeping in-job V06N64 display)
    live, vac = {}, {}
    for t, k, n, d in rec:
        if t > t_alarm:
            break
        if k == "job_new":
            live[d[0]], vac[d[0]] = n, d[2]
        elif k in ("job_end", "flush") and t < t_alarm:
            live.pop(d[0], None)
        elif k == "vacrleas":
            vac[d[0]] = 0
    holders = [live[j] for j in live if vac[j]]
    assert holders == ["SERVICER"] * 5
    # the restart killed the monitor: no MONDO after it
    assert not [t for t, k, n, d in rec if k == "job_new" and n == "MONDO" and t > t_alarm]
    # the same run without the keying: no alarm at all
    raw = tomllib.loads((BUILTIN / "apollo11-loads-lm131r1-p64.toml").read_text())
    raw["crew"] = [ev for ev in raw["crew"] if ev["action"] != "keys"]
    p = tmp_path / "nokeys.toml"
    p.write_text(_dump(raw))
    s0, _ = _run(str(p))
    assert s0["alarms"] == [] and s0["restarts"] == 0


def _dump(raw: dict) -> str:
    """A minimal TOML writer for this scenario's tables (strings, numbers, booleans, inline tables)."""
    def val(v):
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return f'"{v}"'
        if isinstance(v, dict):
            return "{ " + ", ".join(f"{k} = {val(x)}" for k, x in v.items()) + " }"
        return repr(v)
    out = []
    for sect, body in raw.items():
        if isinstance(body, list):
            for ev in body:
                out.append(f"[[{sect}]]")
                out += [f"{k} = {val(v)}" for k, v in ev.items()]
        else:
            out.append(f"[{sect}]")
            out += [f"{k} = {val(v)}" for k, v in body.items()]
    return "\n".join(out) + "\n"
