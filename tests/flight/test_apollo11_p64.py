"""Luminary 099's P64 on the machine (scenario apollo11-p64): the A11 approach targets as the flown words,
the R-form V06N64 displays, the crew's take-over into P66 (GUILDENSTERN), and the P65 switch that is not
modelled.

Hand-derived (Luminary099 LLGE p.798-815, DISPLAY_INTERFACE p.1358-1368; machine.toml priority words):

- each P64 pass before PRO ends with REFLASHR: a FINDVAC display job MAKEFLASH at the SERVICER's PRIO20
  (word 0o20 << 9 | its VAC's low 9 bits), created at the tick the SERVICER ends (ENDLLJOB); it raises
  itself to PRIO33, wakes the previous MAKEFLASH into ENDOFJOB (WITCHONE/XCHTOEND) and sleeps in ENDIDLE
  holding its core set and VAC, so between passes exactly one display job holds a VAC;
- PRO at 62 s: the sleeping MAKEFLASH runs ENDIT (PRIOCHNG back to PRIO20) and P64CEED; from then on the
  static V06N64 is REGODSPR: a NOVAC MAKEPLAY (word 0o20120), no VAC held between passes;
- the ROD click at 109 s (MARKRUPT: RODCOUNT = +1) in attitude hold (97 s): the next SERVICER pass's
  GUILDENSTERN goes to STARTP66 (STABL?/P66NOW?), and P66 passes follow;
- TTF at the first pass: about -(TENDBRAK + |DELTTFAP|) = -(62 + 110) s = -172 s from the A11 targets.
"""
from __future__ import annotations

import pytest

from executive.trace import Trace
from guidance.padload import decode_octal
from guidance.p64.program import load_program
from tloss import runner
from tloss.errors import InputError

TPS = 1_024_000
VAC_LOW9 = [0o366, 0o442, 0o516, 0o572, 0o646]

# (name, octal of the flown A11 load, scaling exponent), apollo11.md 6.1-6.2
FLOWN = [("RBRFGX", "00000 01506", 24), ("RBRFGZ", "77774 72222", 24), ("VBRFGX", "77772 72612", 10),
         ("ABRFGZ", "77667 50111", -4), ("JBRFG*", "77472 72437", -21), ("RAPFGZ", "77777 77574", 24),
         ("AAPFG*", "77747 56422", -4), ("JAPFG*", "00022 35646", -21), ("TENDBRAK", "01407", 17),
         ("DELTTFAP", "75240", 17), ("LEADTIME", "77743", 17), ("TCGIAPPR", "04704", 17)]


@pytest.mark.parametrize("name, octal, scale", FLOWN)
def test_the_targets_are_the_flown_words(name, octal, scale):
    prog = load_program("LUMINARY099")
    it = prog.items[name]
    got = prog.dp(it.addr, scale) if it.kind == "DP" else prog.word(it.addr) * 2.0 ** (scale - 14)
    want = decode_octal(octal, scale)
    lsb = 2.0 ** (scale - 28 if it.kind == "DP" else scale - 14)
    assert got == pytest.approx(want, abs=lsb)


@pytest.fixture(scope="module")
def flight():
    tr = Trace(detail=False)
    s = runner.run(runner.build_config("apollo11-p64", tloss=0, duration_s=116.0), tr)
    return s, list(tr.records)


def test_flashing_v06n64_is_a_findvac_display_job_that_holds_its_vac(flight):
    s, rec = flight
    first = next(d for t, k, n, d in rec if k == "p64_pass")
    assert first[1] == pytest.approx(172.0, abs=2.0)          # tgo = TENDBRAK + |DELTTFAP|
    mk = [(t, d) for t, k, n, d in rec if k == "job_new" and n == "MAKEFLASH"]
    assert len(mk) >= 25                                      # one per pass until PRO at 62 s
    ends = {t for t, k, n, d in rec if k == "job_end" and n == "SERVICER"}
    for t, (jid, cs, vac, prio, word) in mk:
        assert vac and prio == 0o20 and word == (0o20 << 9) | VAC_LOW9[vac - 1]
        # REFLASHR returns, ENDLLJOB at once: the SERVICER's ENDOFJOB follows with none of its own work
        # between, though an interrupt (the DAP's T5RUPT jask, at most ~28 ms) may come first
        assert any(0 <= end - t <= 30 * TPS // 1000 for end in ends)
    assert all(t < 62 * TPS for t, _ in mk)
    ids = [d[0] for _, d in mk]
    sleeps = [d[0] for t, k, n, d in rec if k == "sleep" and d[0] in set(ids)]
    wakes = [d[0] for t, k, n, d in rec if k == "wake" and d[0] in set(ids)]
    assert sleeps == ids and wakes == ids                     # each sleeps once, is woken once
    # after PRO: the woken MAKEFLASH goes back to PRIO20 (ENDIT), and static displays are NOVAC MAKEPLAYs
    back = [d for t, k, n, d in rec if k == "prio" and n == "MAKEFLASH" and d[2] == 0o20]
    assert len(back) == 1 and back[0][0] == ids[-1]
    static = [d for t, k, n, d in rec if k == "job_new" and n == "MAKEPLAY" and 62 * TPS < t < 108 * TPS]
    assert static and all(d[2] == 0 and d[4] == (0o20 << 9) | 0o120 for d in static)


def test_the_crew_takes_p66_with_a_rod_click_in_attitude_hold(flight):
    s, rec = flight
    hand = [t for t, k, n, d in rec if k == "p64_handover"]
    readaccs = sorted(t for t, k, n, d in rec if k == "piptime" and t > 109 * TPS)
    assert len(hand) == 1 and readaccs[0] < hand[0] < readaccs[1]   # the first pass after the click
    assert not [t for t, k, n, d in rec if k == "p64_pass" and t > hand[0]]
    assert [t for t, k, n, d in rec if k == "throttle" and t > hand[0]]   # P66's RODCOMP throttles


def test_p65_is_not_modelled_and_says_so():
    """Without the take-over P64 runs to TENDAPPR (tgo 12 s, about 172 - 12 = 160 s after high gate plus
    the first passes' convergence) and 099 switches to P65START: one line, no traceback."""
    cfg = runner.build_config("apollo11-p64", tloss=0, duration_s=240.0)
    cfg["crew"] = [ev for ev in cfg["crew"] if ev["action"] == "proceed"]
    with pytest.raises(InputError, match=r"LUMINARY099 switches from P64 to P65START at 1[56]\d\.\d s: P65 is not"):
        runner.run(cfg)
