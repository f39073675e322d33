"""V16N68 as the keyboard-initiated monitor it is (Luminary099 PINBALL p.437-465, DISPLAY_INTERFACE p.1358-1368;
apollo11.md 3.6, 4.2), on the LUMINARY099 hover (P66, the static V06N60 through REGODSPR), hand-worked.

Script: V16N68E keyed from t = 10 s, one key every 0.5 s (V at 10.0 ... ENTER at 13.0); KEY REL at 20 s.

- From the first key CHARIN sets DSPLOCK, so NVSUB is busy: every display job (MAKEPLAY, one per P66 pass:
  SERVICER's at PRIO20, the ROD job's at PRIO22) raises itself to PRIO33, wakes the previous NVSUBUSY
  sleeper into ENDOFJOB (XCHTOEND) and goes to sleep itself in NVSUBUSY, holding its core set.  So from
  the first busy pass on exactly one display job is asleep at every READACCS instant: one core set held
  for the whole time the monitor is up (none before the keying).
- ENTER at 13.0 s: MONITOR clears DSPLOCK, sets the external monitor bit (NVSUB stays busy) and
  WAITLISTs MONREQ in 1 cs; MONREQ then runs every MONDEL = 100 cs, each time NOVAC PRIO30 MONDO, which
  displays N68 (DSPLOCK clear, kill bit clear): MONDOs from 13.01 s to 19.01 s = 7 displays.
- KEY REL at 20.0 s (CHARIN ~9 ms later): old DSPLOCK clear -> RELDSP: the external monitor bit off, the
  sleeper woken to display again (PLAYJUM1).  MONREQ at 20.01 s finds the kill bit still clear (the woken
  job has not run yet), re-arms and starts one more MONDO; the woken display job (PRIO33) runs first, its
  NVSUB passes and sets the kill bit (KILMONON), so that MONDO (PRIO30) ends without a display and the
  MONREQ of 21.01 s ends the monitor (KILLMON): no MONDO after 20.1 s.
- A restart (STARTSB2) kills the monitor and the NVSUBUSY sleeper with every other job; re-keying brings
  it back (second script).
"""
from __future__ import annotations

import pytest

from executive.trace import Trace
from tloss import runner

TPS = 1_024_000

HOVER = """
[scenario]
name = "v16n68-hover"
program = "LUMINARY099"
duration_s = {duration}
seed = 1
[initial]
h_m = 40.0
vz_mps = 0.0
vh_mps = 0.0
[options]
lrbypass = true
[tloss]
percent = 0.0
[[crew]]
t_s = 0.0
action = "attitude"
value = "hold"
"""


def _keys(t, value):
    return f'[[crew]]\nt_s = {t}\naction = "keys"\nvalue = "{value}"\n'


def _run(tmp_path, text):
    p = tmp_path / "s.toml"
    p.write_text(text)
    tr = Trace(detail=False)
    s = runner.run(runner.build_config(str(p)), tr)
    return s, list(tr.records)


def _live_at(records, tick):
    """The jobs holding core sets just before ``tick``: {id: (name, asleep)} from the summary records."""
    live = {}
    for t, k, n, d in records:
        if t >= tick:
            break
        if k == "job_new":
            live[d[0]] = [n, False]
        elif k in ("job_end", "flush"):
            live.pop(d[0], None)
        elif k == "sleep" and d[0] in live:
            live[d[0]][1] = True
        elif k == "wake" and d[0] in live:
            live[d[0]][1] = False
    return {j: tuple(v) for j, v in live.items()}


@pytest.fixture(scope="module")
def keyed(tmp_path_factory):
    text = HOVER.format(duration=24.0) + _keys(10.0, "V16N68E") + _keys(20.0, "KEYREL")
    return _run(tmp_path_factory.mktemp("v16n68"), text)


def test_one_display_job_held_asleep_while_the_dsky_is_busy(keyed):
    s, rec = keyed
    assert s["alarms"] == [] and s["restarts"] == 0
    readaccs = [t for t, k, n, d in rec if k == "job_new" and n == "SERVICER"]
    for t in readaccs:
        held = list(_live_at(rec, t).values())
        if t < 10 * TPS:
            assert held == [], t / TPS                       # nothing held before the keying
        elif 11 * TPS < t < 20 * TPS:                        # exactly one display job asleep in NVSUBUSY
            assert [v for v in held if v[1]] == [("MAKEPLAY", True)], t / TPS
            assert {v[0] for v in held if not v[1]} <= {"CHARIN"}, t / TPS   # a key's CHARIN at 12.0 s
    # every busy display job wakes its predecessor into ENDOFJOB and sleeps: sleep, wake(previous), ...
    mk = [(k, d[0]) for t, k, n, d in rec if n == "MAKEPLAY" and k in ("sleep", "wake") and 10 * TPS < t < 20 * TPS]
    sleepers = [j for k, j in mk if k == "sleep"]
    assert len(sleepers) >= 8                                  # 2 P66 passes a second for ~9.4 s
    assert [j for k, j in mk if k == "wake"] == sleepers[:-1]  # each woken once, by the next one
    for prev, nxt in zip(sleepers, sleepers[1:]):
        i = mk.index(("sleep", nxt))
        assert mk[i - 1] == ("wake", prev)                     # OKTOPLAY's JOBWAKE comes before the new sleep


def test_monitor_refreshes_every_second_and_ends_after_key_release(keyed):
    s, rec = keyed
    mondo_new = [t for t, k, n, d in rec if k == "job_new" and n == "MONDO"]
    # MONREQ: ENTER at 13.0 s + CHARIN + 1 cs, then every 100 cs; the last one at 20.01 s
    assert len(mondo_new) == 8
    assert 13.0 * TPS < mondo_new[0] < 13.03 * TPS
    gaps = [b - a for a, b in zip(mondo_new, mondo_new[1:])]
    assert all(abs(g - TPS) < 0.002 * TPS for g in gaps)      # 100 cs apart (TIME3 and dispatch jitter)
    assert mondo_new[-1] < 20.1 * TPS and not [t for t in mondo_new if t > 20.1 * TPS]
    # the display sleeper at KEY REL is woken (RELDSP) and ends; nothing left asleep after 20.2 s
    assert [v for v in _live_at(rec, int(21.9 * TPS)).values() if v[1]] == []


def test_mondo_never_sleeps_and_the_last_one_is_killed(tmp_path):
    text = HOVER.format(duration=22.0) + _keys(10.0, "V16N68E") + _keys(20.0, "KEYREL")
    tr = Trace(detail=True)
    p = tmp_path / "s.toml"
    p.write_text(text)
    runner.run(runner.build_config(str(p)), tr)
    rec = tr.records
    mondo = {d[0] for t, k, n, d in rec if k == "job_new" and n == "MONDO"}
    assert not [r for r in rec if r[1] == "sleep" and r[3][0] in mondo]
    shown = [d[0] for t, k, n, d in rec if k == "display" and n == "MONDO"]
    assert len(shown) == len(mondo) - 1 == 7                  # 13.01 ... 19.01 s; the 20.01 s one killed
    woken = next(t for t, k, n, d in rec if k == "wake" and n == "MAKEPLAY" and t > 20 * TPS)
    shown_again = next(t for t, k, n, d in rec if k == "display" and n == "MAKEPLAY" and t > 20 * TPS)
    assert woken < shown_again < 20.2 * TPS                   # PLAYJUM1: the V06N60 goes out after KEY REL


def test_restart_kills_the_monitor_and_re_keying_restores_it(tmp_path):
    text = (HOVER.format(duration=32.0) + _keys(10.0, "V16N68E")
            + '[[crew]]\nt_s = 16.0\naction = "extra_jobs"\nvalue = 8\n' + _keys(22.0, "V16N68E"))
    s, rec = _run(tmp_path, text)
    assert [a["code"] for a in s["alarms"]] == ["01202"] and s["restarts"] == 1
    t_restart = next(t for t, k, n, d in rec if k == "restart")
    flushed = [n for t, k, n, d in rec if k == "flush" and t == t_restart]
    assert "MAKEPLAY" in flushed                               # the NVSUBUSY sleeper goes with the restart
    mondo = [t for t, k, n, d in rec if k == "job_new" and n == "MONDO"]
    assert [t for t in mondo if t_restart < t < 25 * TPS] == []   # no monitor after the restart ...
    assert [t for t in mondo if t > 25 * TPS]                  # ... until it is keyed again (ENTER at 25 s)
    # and no display job is held asleep between the restart and the re-keying
    for t in [t for t, k, n, d in rec if k == "job_new" and n == "SERVICER" and t_restart < t < 22 * TPS]:
        assert [v for v in _live_at(rec, t).values() if v[1]] == []


@pytest.mark.parametrize("event, message", [
    ('value = "V37E"', "keys value must be one of V16N68E, KEYREL"),
    ('value = "V16N68E"\ninterval_s = 0.0', "interval_s = 0 is out of range"),
])
def test_bad_key_events_are_one_line_input_errors(tmp_path, event, message):
    from tloss.errors import InputError
    p = tmp_path / "s.toml"
    p.write_text(HOVER.format(duration=20.0) + f'[[crew]]\nt_s = 5.0\naction = "keys"\n{event}\n')
    with pytest.raises(InputError, match=message):
        runner.build_config(str(p))


def test_in_job_reflash_sleeps_in_nvsubusy_on_lm131r1(tmp_path):
    """LM131R1's P66 display is REFLASH inside the guidance job (GOFLASH2 -> MAKEPLAY): with the DSKY busy
    the SERVICER/ROD job wakes the previous sleeper into ENDOFJOB (WITCHONE) and sleeps in NVSUBUSY holding
    its core set and VAC, without showing V06N60; after KEY REL the sleeper shows it (PLAYJUM1) and goes on
    to ENDIDLE as a flashing display."""
    text = (HOVER.format(duration=22.0).replace('program = "LUMINARY099"', 'program = "LM131R1"')
            + _keys(10.0, "V16N68E") + _keys(20.0, "KEYREL"))
    p = tmp_path / "s.toml"
    p.write_text(text)
    tr = Trace(detail=True)
    s = runner.run(runner.build_config(str(p)), tr)
    rec = tr.records
    assert s["alarms"] == []
    shown = [t for t, k, n, d in rec if k == "display" and d[1] == "V06N60"]
    assert shown and not [t for t in shown if 10.7 * TPS < t < 20 * TPS]   # none while the DSKY is busy
    assert [t for t in shown if 20 * TPS < t < 20.3 * TPS]                 # the released sleeper shows it
    for t in [t for t, k, n, d in rec if k == "job_new" and n == "SERVICER" and 11 * TPS < t < 20 * TPS]:
        asleep = [(v[0]) for v in _live_at(rec, t).values() if v[1]]
        assert len(asleep) == 1 and asleep[0] in ("SERVICER", "RODJOB")     # one guidance job in NVSUBUSY
    vac_of = {d[0]: d[2] for t, k, n, d in rec if k == "job_new"}
    sleepers = [d[0] for t, k, n, d in rec if k == "sleep" and 11 * TPS < t < 20 * TPS]
    assert sleepers and all(vac_of[j] for j in sleepers)                   # each holds its VAC (no VACRLEAS)
