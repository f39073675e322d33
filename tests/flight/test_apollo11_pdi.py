"""Luminary 099's P63 from PDI on the machine (scenario apollo11-pdi): the ignition phase, P63ZOOM, the
braking phase closed loop to the throttle-down and STARTP64, P64 and the crew's P66; a restart in P63;
the flight checks of apollo11.md 8.1 (C1, C2, C4, C7, C14).

Hand-derived (Luminary099 BURN_BABY_BURN p.739-742, LLGE p.798-815; apollo11.md 3.1-3.5, 5):

- t = 0 is TIG; READACCS runs on the 2-s lattice 2, 4, ... s and P63ZOOM is due at ZOOMTIME = 26.00 s,
  beside the 26-s READACCS (the two tasks in waitlist order): that SERVICER's AVGEXIT is already LUNLAND, so the first
  braking-phase pass is the 26-s one and no P63 pass comes before 26 s (AVGEXIT = DSP2CADR: display only);
- FLATOUT then THROTTLE's first pass: FCOLD = -0 <= HIGHCRIT and FC > HIGHCRIT, so FCODD := FMAXPOS and
  PIFPSET := FEXTRA: pulses sent > 0, the engine at the stop (FCOLD > HIGHCRIT) until FC <= LOWCRIT, when
  PIFPSET := FP - FMAXODD < 0 (the throttle-down: the first P63 THROTTLE with negative pulses);
- EXTLOGIC switches to P64 when TTF/8 + TENDBRAK > 0, i.e. on the pass whose tgo < 62 s; the next pass's
  STARTP64 writes the program record P64; the ROD click at 615 s in ATT HOLD (603 s) gives P66;
- a 1202 during the guidance of a pass (group 3 at 05023, group 5 at 5.3, group 2 at 2.21) rebuilds the
  three groups: GUIDRESTART at PRIO21 resumes the pass after its FASTCHNG (the pass's outputs are not
  computed twice), REREADAC keeps READACCS on its lattice, and the next passes' tgo equals the run without
  the restart to within what one 2-s pass of different processor timing moves it.
"""
from __future__ import annotations

import numpy as np
import pytest

from executive.trace import Trace
from guidance.p64.braking import carry_back, load_pdi_data, throttle_up_state
from guidance.p64.core import MU_MOON, lunar_rate_sm
from tloss import runner
from tloss.errors import InputError

TPS = 1_024_000


def _run(tloss=None, duration_s=None, keys=True, crew=None):
    cfg = runner.build_config("apollo11-pdi", tloss=tloss)
    if duration_s is not None:
        cfg["duration_s"] = float(duration_s)
    cfg["crew"] = [c for c in cfg["crew"] if c["t_s"] < cfg["duration_s"] and (keys or c["action"] != "keys")]
    if crew is not None:
        cfg["crew"] = crew
    tr = Trace(detail=False)
    s = runner.run(cfg, tr)
    return s, list(tr.records)


def _s(t):
    return t / TPS


def _events(rec):
    """(throttle-down t, P64 t, P66 t, switch pass tgo) from the trace."""
    down = next((_s(t) for t, k, n, d in rec if k == "p63_throttle" and d[2] < 0), None)
    prog = {n: _s(t) for t, k, n, d in rec if k == "program" and d[0] != -1}
    switch = next((d[1] for t, k, n, d in rec if k == "p63_pass" and d[2]), None)
    return down, prog.get("P64"), prog.get("P66"), switch


# ------------------------------------------------------------------------------- guidance level

def test_the_throttle_up_state_is_the_ignalg_target():
    """RGU = CG (R - LAND) = (RIGNX, 0, RIGNZ); |V - WM x R| = VIGN, horizontal at R."""
    d = load_pdi_data()
    wm = lunar_rate_sm(0.6914, 269.0)
    r, v, land, cg = throttle_up_state(wm, 1735420.0, d["TLAND_AFTER_PDI"], 26.0, d["RIGNX"], d["RIGNZ"], d["VIGN"])
    assert cg @ (r - land) == pytest.approx([d["RIGNX"], 0.0, d["RIGNZ"]], abs=1e-6)
    vrel = v - np.cross(wm, r)
    assert np.linalg.norm(vrel) == pytest.approx(d["VIGN"], rel=1e-12)
    assert abs(np.dot(vrel, r / np.linalg.norm(r))) < 1e-9
    # 15.54 km above the site radius (51,000 ft), apollo11.md 7.2
    assert np.linalg.norm(r) - 1735420.0 == pytest.approx(15540.0, abs=30.0)


def test_carrying_back_then_forward_returns_to_the_target():
    """carry_back is the exact reverse of the same RK4 integrated forward (to integration error)."""
    r1 = np.array([1.70e6, 0.0, -4.4e5])
    v1 = np.array([430.0, 0.0, 1640.0])
    d = np.array([-0.28, 0.0, -0.96])
    r0, v0, m0 = carry_back(r1, v1, d, 4670.6, 15100.0, 1.67, 26.0)
    assert m0 == pytest.approx(15100.0 + 1.67 * 26.0)
    r2, v2, m2 = carry_back(r0, v0, d, 4670.6, m0, 1.67, -26.0)   # forward = back over -26 s
    assert m2 == pytest.approx(15100.0)
    assert r2 == pytest.approx(r1, abs=1e-3)
    assert v2 == pytest.approx(v1, abs=1e-6)
    # gravity alone over 26 s changes V by about g t (1.6 m/s^2 x 26 s): the thrust term is there too
    dv = np.linalg.norm(v1 - v0)
    g = MU_MOON / np.linalg.norm(r1) ** 2
    assert 0.5 * g * 26.0 < dv < 2.0 * (g + 4670.6 / 15100.0) * 26.0


# ------------------------------------------------------------------------------- scenario and CLI

def test_only_luminary_099_starts_at_pdi():
    with pytest.raises(InputError, match="Luminary 099 only"):
        runner.build_config("apollo11-pdi", program="LM131R1")
    with pytest.raises(InputError, match="exclude each other"):
        runner.build_config("apollo11-pdi", p64={"config": "B"})


def test_tloss_replaces_the_rr_cdu_source_with_a_constant():
    own = runner.build_config("apollo11-pdi")["tloss"]
    assert own == {"sources": [{"rate": 6400.0, "start_s": 0.0, "stop_s": None}] * 2}   # CDUT + CDUS
    assert runner.build_config("apollo11-pdi", tloss=12)["tloss"] == {"percent": 12.0}


# ------------------------------------------------------------------------------- the ignition phase

@pytest.fixture(scope="module")
def early():
    return _run(tloss=0, duration_s=40.0)


def test_the_ignition_phase_then_p63zoom_at_26_s(early):
    s, rec = early
    zoom = [t for t, k, n, d in rec if k == "p63_zoom"]
    assert len(zoom) == 1 and 26 * TPS <= zoom[0] < 26.01 * TPS          # beside the 26-s READACCS
    passes = [t for t, k, n, d in rec if k == "p63_pass"]
    assert passes and min(passes) > 26 * TPS and min(passes) < 28 * TPS      # the 26-s SERVICER's pass
    assert len(passes) == 7                                                  # 26, 28, ... 38 s
    first = next(d for t, k, n, d in rec if k == "p63_throttle")
    assert first[2] > 0 and first[3] is True                                 # FLATOUT: to the stop
    assert [n for t, k, n, d in rec if k == "program"] == ["P63"]
    assert s["alarms"] == []


# ------------------------------------------------------------------------------- the whole descent

@pytest.fixture(scope="module")
def nominal():
    return _run(tloss=0)


@pytest.mark.slow
def test_p63_to_p64_to_p66_in_order_without_tloss(nominal):
    """C1 (no RR loss, the flight's keying): no alarm; the events in the listing's order."""
    s, rec = nominal
    assert s["alarms"] == [] and s["restarts"] == 0
    down, p64, p66, switch = _events(rec)
    assert [n for t, k, n, d in rec if k == "program"] == ["P63", "P64", "P66"]
    assert 26.0 < down < p64 < 603.0 < 615.0 < p66 < 620.0
    assert switch < 62.0                                     # EXTLOGIC: tgo < TENDBRAK
    # the engine is at the stop from FLATOUT to the throttle-down and never back (no FC > HIGHCRIT later)
    stop = [(t, d[3]) for t, k, n, d in rec if k == "p63_throttle"]
    assert all(a for t, a in stop if t < down * TPS - TPS)
    assert not any(a for t, a in stop if t > down * TPS)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="closed loop misses C14: throttle-down at 411.0 s (flight 384-386 +-6), "
                   "P64 at 496.9 s (flight 506 +-6); not tuned (sensitivity: the plant's Isp at the LGC's DPSVEX "
                   "301 s gives 403 s / 498.9 s; MASS_PDI 15,000 kg gives 393 s / 502.9 s; see the issue-13 note)")
def test_c14_throttle_down_and_p64_at_the_flights_times(nominal):
    s, rec = nominal
    down, p64, p66, switch = _events(rec)
    assert 378.0 <= down <= 392.0
    assert 500.0 <= p64 <= 512.0


@pytest.fixture(scope="module")
def rr_cdu_unkeyed():
    return _run(keys=False)


@pytest.mark.slow
def test_c2_no_alarm_in_p63_at_15_percent_without_keying(rr_cdu_unkeyed):
    s, rec = rr_cdu_unkeyed
    assert [x["rate"] for x in s["tloss_model"]["sources"]] == [6400.0, 6400.0]
    assert [a for a in s["alarms"] if a["program"] == "P63"] == []


@pytest.fixture(scope="module")
def rr_cdu_keyed():
    return _run()


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="C3/C5 missed since the landing radar's whole workload (issue 13): no alarm at "
                   "15 % (measured: the first is a 1202 at 362 s at 20 %, 16 s after the 346-s keying); the model's "
                   "P63 work is 73 % of a cycle before the velocity reads begin (350 s) and 81 % after, below Eyles's "
                   "~85-87 %; with every job cost x1.10 the first 1202 is at 367 s; not tuned (see the issue-13 note)")
def test_the_flight_replay_alarms_in_p63_after_each_monitor_keying(rr_cdu_keyed):
    """C3/C5: an alarm within 10-14 s of the V16N68 keyings at 304 and 346 s, none after 374/380 (C6),
    each in P63 and followed by a restart the program survives (P64 and P66 still reached)."""
    s, rec = rr_cdu_keyed
    p63 = [a for a in s["alarms"] if a["program"] == "P63"]
    assert len(p63) == 2
    assert 304.0 + 10.0 <= p63[0]["t_s"] <= 304.0 + 14.0 + 4.0
    assert 346.0 + 10.0 <= p63[1]["t_s"] <= 346.0 + 14.0 + 4.0
    assert not [a for a in p63 if a["t_s"] > 374.0]
    assert s["restarts"] >= 2
    assert [n for t, k, n, d in rec if k == "program"][-2:] == ["P64", "P66"]


@pytest.fixture(scope="module")
def keyed_20():
    """The flight's keying at 20 %, where the model alarms (measured: 1202s in P63 at 362, 458 and 478 s, a
    1202 at 497 s just after P64 begins)."""
    return _run(tloss=20)


@pytest.mark.slow
def test_c7_never_1201_in_p63(rr_cdu_keyed, keyed_20):
    """C7: the static P63 displays use no VAC, so P63's pool alarms are 1202s (measured at 20 %: three, at
    362, 458 and 478 s; from 22 % on the stacked SERVICERs' VACs run out first and P63 has 1201s too)."""
    for s, rec in (rr_cdu_keyed, keyed_20):
        assert not [a for a in s["alarms"] if a["program"] == "P63" and a["code"] == "01201"]
    s, rec = keyed_20
    assert [a["code"] for a in s["alarms"] if a["program"] == "P63"] == ["01202"] * 3


# ------------------------------------------------------------------------------- a restart in P63 (C4)

@pytest.mark.slow
def test_a_restart_in_p63_rebuilds_groups_3_and_5_and_guidance_goes_on():
    # nine jobs at 200.6 s, during the 200-s pass's guidance (group 3 at 05023: its pass ends about
    # 200.8 s without the burst; measured), so the ninth finds no core set
    burst = [{"t_s": 200.6, "action": "extra_jobs", "value": 9, "prio": 0o10}]
    ref_s, ref = _run(tloss=0, duration_s=230.0, crew=[])
    s, rec = _run(tloss=0, duration_s=230.0, crew=burst)
    assert [a["code"] for a in s["alarms"]] == ["01202"] and s["alarms"][0]["program"] == "P63"
    restart = next(d for t, k, n, d in rec if k == "restart")
    assert {3, 5} <= set(restart[0])
    # program still 63: no program record after the start
    assert [n for t, k, n, d in rec if k == "program"] == ["P63"]
    # the restarted guidance (GUIDRESTART, PRIO21) finishes the pass, then one pass every 2 s
    after = [(t, n, d) for t, k, n, d in rec if k == "p63_pass" and t > 200.95 * TPS]
    assert after[0][1] == "GUIDRESTART"
    # the READACCS lattice is kept: every PIPA read at 2k s + the same offset as without the restart
    lattice = lambda r: sorted({t % (2 * TPS) for t, k, n, d in r if k == "piptime"})
    assert lattice(rec) == lattice(ref)
    # TTF continuous: each pass's tgo as in the run without the restart (same PIPTIMEs)
    tgo = lambda r: [d[1] for t, k, n, d in r if k == "p63_pass" and t > 200 * TPS]
    a, b = tgo(rec), tgo(ref)
    assert len(a) == len(b)
    assert max(abs(x - y) for x, y in zip(a, b)) < 0.05
    assert ref_s["alarms"] == []


def test_a_restart_in_the_ignition_phase_keeps_p63zoom():
    """Group 3 at 3.3 from TIG (the ZOOM restart point): a 1202 at 10 s clears the Waitlist, GOPROG3
    re-creates P63ZOOM at TBASE3 + ZOOMTIME = 26 s, and the braking phase starts as without the restart."""
    # nine jobs at once: the ninth cannot find a core set whatever else is in core at 10.5 s (eight
    # were enough while a radar job ran every pass; with the radar's whole workload none is there then)
    burst = [{"t_s": 10.5, "action": "extra_jobs", "value": 9, "prio": 0o10}]
    s, rec = _run(tloss=0, duration_s=32.0, crew=burst)
    assert [a["code"] for a in s["alarms"]] == ["01202"]
    assert 3 in next(d for t, k, n, d in rec if k == "restart")[0]
    zoom = [t for t, k, n, d in rec if k == "p63_zoom"]
    assert len(zoom) == 1 and 26 * TPS <= zoom[0] < 26.01 * TPS
    assert [t for t, k, n, d in rec if k == "p63_pass"]


@pytest.mark.slow
def test_a_restart_at_readaccs_goes_on_from_redo55_without_a_second_pipa_read(keyed_20):
    """Luminary 099 READACCS sets phase 5.5 after PIPASR (SERVICER p.858): the 1201/1202 of its FINDVAC
    restarts through REDO5.5 -- the SERVICER for the DELV already read, no second PIPA read, and the next
    READACCS 2 s after REDO5.5's GOREADAX (the lattice slips by the restart's few ms, < 50 ms: C4/C12)."""
    s, rec = keyed_20
    reads = [t for t, k, n, d in rec if k == "piptime"]
    restarts = [t for t, k, n, d in rec if k == "restart"]
    # the restarts of READACCS's own FINDVAC: within 10 ms of its PIPA read (at 20 % 2 of the 4 are;
    # the others come from another core-set request elsewhere in the cycle)
    at_readaccs = [r for r in restarts if r - max(t for t in reads if t <= r) < 0.01 * TPS]
    assert len(at_readaccs) >= 2
    for r in at_readaccs:
        before = max(t for t in reads if t <= r)
        after = min(t for t in reads if t > r)
        assert 2.0 * TPS <= after - before < 2.05 * TPS   # one read per 2 s: none repeated


@pytest.mark.slow
def test_the_summary_names_the_p63_events_from_the_trace(nominal):
    s, rec = nominal
    down, p64, p66, switch = _events(rec)
    p63 = s["p63"]
    assert p63["zoom_s"] == pytest.approx(26.0, abs=0.01)
    assert p63["throttle_down"]["t_s"] == pytest.approx(down, abs=1e-6)
    assert p63["phase_switch"]["tgo_s"] == pytest.approx(switch, abs=1e-6)
    assert p63["passes"] == sum(1 for t, k, n, d in rec if k == "p63_pass")
    assert "p63" not in runner.run(runner.build_config("apollo13-p66", tloss=0, duration_s=10.0))


def test_the_same_inputs_give_the_same_summary():
    import json
    a = runner.run(runner.build_config("apollo11-pdi", tloss=15, duration_s=40.0, sets=[("crew", [])]))
    b = runner.run(runner.build_config("apollo11-pdi", tloss=15, duration_s=40.0, sets=[("crew", [])]))
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)


@pytest.mark.parametrize("key, value, words", [("p63.mass_pdi", "heavy", "p63.mass_pdi must be a number"),
                                               ("p63.nope", 1, "nope"),
                                               ("p63.start", "high gate", "p63.start must be 'pdi'")])
def test_bad_p63_input_is_one_line(key, value, words):
    with pytest.raises(InputError, match=words):
        runner.build_config("apollo11-pdi", sets=[(key, value)])


def test_a_p63_override_reaches_the_state():
    """mass_pdi is the LM's (and the erasable's MASS) at t = 0."""
    r = runner.Run(runner.build_config("apollo11-pdi", tloss=0, duration_s=4.0, sets=[("crew", []),
                                                                                     ("p63.mass_pdi", 15000.0)]))
    assert r.lm.mass_kg == pytest.approx(15000.0)
    assert r.e.MASS == pytest.approx(15000.0)
    assert r.e.MODREG == 63 and r.e.WCHPHASE == 0
