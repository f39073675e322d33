"""Whole passes: the costed paths, the [dap] cost section, and invariants over random states."""
from math import pi

from hypothesis import given, settings
from hypothesis import strategies as st

from executive.data_tables import Costs
from guidance.dap import (SEGMENTS, PassInputs, dap_pass, fresh_start, one_over_accs, set_deadband,
                          t6rupt)

COSTS = Costs()


def mct(names) -> int:
    return sum(COSTS("dap", n) for n in names)


def test_every_segment_has_a_cost_and_every_cost_a_segment():
    dap_keys = {k for (section, k) in COSTS.mct if section == "dap"}
    assert set(SEGMENTS) == dap_keys
    assert all(COSTS.sources[("dap", k)] for k in dap_keys)


def _running(useqrjts: bool, p66: bool = False):
    s = fresh_start()
    s.driftbit = False
    s.xovinhib = not p66
    set_deadband(s, "P64")
    one_over_accs(s, 7400.0, 11000.0, useqrjts=useqrjts)
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))           # STARTDAP
    one_over_accs(s, 7400.0, 11000.0, useqrjts=useqrjts)
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))           # first pass: STARTDAP's +0 timers turn off
    return s


def _quiet(s):
    """Attitude on CDUD, small positive rate errors in P, U and V (EDOT > 0: no NEGEDOT), no jets."""
    s.omega = [0.0004, 0.0002, 0.0006]
    s.traped = [0.0, 0.0, 0.0]
    return dap_pass(s, PassInputs(cdu=(0, 0, 0)))


QUIET_RCS_JASK = ("RATELOOP", "ROTORQUE", "BACKP_RATES", "BACKP_TRAPS", "WORKTIME", "PRETIMCK", "CHKVISFZ",
                  "STATE_LOGIC", "PURGENCY", "TJETLAW_ZONE4_COAST", "P_JETSOFF", "QRAXIS", "TRYGTS_USEJETS",
                  "RCS_QR", "UV_AXIS", "TJETLAW_ZONE4_COAST", "UV_NOROTAT", "UV_AXIS", "TJETLAW_ZONE4_COAST",
                  "UV_NOROTAT", "CLOSEOUT")


def test_quiet_rcs_pass_is_the_static_count_and_near_the_rope_measurement():
    """GTS locked out (USEQRJTS): the listing count 1,763 (error loading) / 1,876 (NEEDLER) of dap.md 12.3;
    the flown rope measured 1,784 / 1,966, mean 1,875 (cost_model 0a): the mean is within 5 %."""
    s = _running(useqrjts=True)
    totals = []
    for _ in range(2):
        r = _quiet(s)
        assert r.segments == QUIET_RCS_JASK and not r.gts and r.jets.channel5 == r.jets.channel6 == 0
        totals.append(mct(r.front) + mct(r.segments))
    assert sorted(totals) == [1763, 1876]
    assert abs(sum(totals) / 2 - 1875) / 1875 < 0.05
    assert mct(r.front) in (197, 310)                # the inhibited front end, 2.3 / 3.6 ms


def test_p66_adds_detentck():
    s = _running(useqrjts=True, p66=True)
    r = _quiet(s)
    assert "DETENTCK" in r.segments and mct(r.segments) == mct(QUIET_RCS_JASK) + 16


def test_quiet_gts_alternation_costs():
    s = _running(useqrjts=False)
    s.aos = [0.001, -0.001]
    seen = {}
    for _ in range(4):
        r = _quiet(s)
        seen[r.gts] = mct(r.segments)
    # the GTS pass replaces TRYGTS_USEJETS + RCS (RCS_QR, 2 x (UV_AXIS, TJETLAW, UV_NOROTAT)) by
    # TRYGTS_GTS + GTS; both pass types count the two running gimbal timers down (2 x 4)
    rcs_part = mct(("RCS_QR",)) + 2 * mct(("UV_AXIS", "TJETLAW_ZONE4_COAST", "UV_NOROTAT"))
    base = mct(QUIET_RCS_JASK) + 8
    assert seen[False] == base - mct(("TRYGTS_USEJETS",))
    gts_pass = base - mct(("TRYGTS_USEJETS",)) - rcs_part + mct(("TRYGTS_GTS", "GTS"))
    assert seen[True] - gts_pass in (0, 6, 12, 17, 23, 34)   # + 6 per started/stopped, 17 per reversed drive


def test_dapidler_pass_mode_off_is_near_the_measured_idler():
    s = fresh_start()
    r = dap_pass(s, PassInputs(cdu=(0, 0, 0), mode="OFF"))
    assert r.kind == "DAPIDLER" and r.t5_rephase and r.novac == (("1/ACCSET", 27),)
    assert r.front == ("T5_LEADIN", "DAPIDLER_ENTRY", "DAPIDLER_NOVAC", "CHEKBITS_OFF", "MOREIDLE", "SHUTDOWN")
    idle = mct(r.front) - mct(("DAPIDLER_NOVAC",))
    assert idle == 216 and abs(idle - 220) / 220 < 0.05   # cost_model 0a: T5 DAP idler (P00) 220


def test_overrun_is_bailout_32000_and_restart_idles_the_dap():
    s = _running(useqrjts=True)
    r = dap_pass(s, PassInputs(cdu=(0, 0, 0), jask_in_progress=True))
    assert r.kind == "BAILOUT" and r.bailout == 0o32000 and r.segments == ()
    from guidance.dap import restart
    restart(s)
    r = dap_pass(s, PassInputs(cdu=(0, 0, 0)))
    assert r.kind == "DAPIDLER" and r.novac == (("1/ACCSET", 27),)   # idle until 1/ACCSET has run
    one_over_accs(s, 7400.0, 11000.0)
    assert dap_pass(s, PassInputs(cdu=(0, 0, 0))).kind == "STARTDAP"


def test_findcduw_ramp_steps_cdud_every_pass():
    class Cmd:
        delcdu = (0.0, 0.05 * pi / 180 * 0 + 10 * pi / 16384, 0.0)   # 10 counts per pass in Y
        omegad = (0.0, 0.01, 0.0)
        lag = (0.0, 0.0, 0.0)
    s = _running(useqrjts=True)
    dap_pass(s, PassInputs(cdu=(0, 0, 0), command=Cmd()))
    assert s.cdud == [0, 10, 0] and s.delcdu == [0, -10, 0]         # the LGC keeps the negative
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))                           # the ramp persists
    assert s.cdud[1] == 20


P_PLUS, P_MINUS = 0o125, 0o252                        # channel 6: +P jets 4,7,12,15 / -P 3,8,11,16
U_PLUS, U_MINUS, V_PLUS, V_MINUS = 0o204, 0o110, 0o041, 0o022


@settings(max_examples=60, deadline=None)
@given(mass=st.floats(7000, 15000), thrust=st.floats(4000, 45000), useqrjts=st.booleans(),
       aos=st.tuples(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05)),
       omega=st.tuples(*[st.floats(-0.2, 0.2)] * 3), errors=st.tuples(*[st.integers(-3000, 3000)] * 3),
       steps=st.lists(st.tuples(*[st.integers(-40, 40)] * 3), min_size=1, max_size=5),
       phase=st.sampled_from(["P63", "P64"]), loscalar=st.integers(0, 3), mode=st.sampled_from(["AUTO", "ATT_HOLD"]))
def test_pass_invariants(mass, thrust, useqrjts, aos, omega, errors, steps, phase, loscalar, mode):
    s = fresh_start()
    s.driftbit = False
    set_deadband(s, phase)
    one_over_accs(s, mass, thrust, useqrjts=useqrjts)
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))
    s.aos = list(aos)
    one_over_accs(s, mass, thrust, useqrjts=useqrjts)
    s.omega = list(omega)
    s.cdud = [e % 32768 for e in errors]
    cdu = [0, 0, 0]
    for step in steps:
        cdu = [(c + d) % 32768 for c, d in zip(cdu, step)]
        r = dap_pass(s, PassInputs(cdu=tuple(cdu), loscalar=loscalar, mode=mode))
        names = r.front + r.segments
        assert set(names) <= set(SEGMENTS)           # every path is a costed path
        for ch5, ch6 in [(r.jets.channel5, r.jets.channel6)] + [e[1:] for e in r.jets.events]:
            assert not (ch6 & P_PLUS and ch6 & P_MINUS)          # never opposing jets on one axis
            assert not (ch5 & U_PLUS and ch5 & U_MINUS)
            assert not (ch5 & V_PLUS and ch5 & V_MINUS)
        for counts, _, _ in r.jets.events:           # short firings: 13.75 .. 150 ms
            assert 22 <= counts <= 240
        assert all(abs(tj) <= 6400 for tj in s.tj)   # at most 4 s (RUFLAW), FULLTIME 250 ms otherwise
        assert len(r.jets.events) <= 3
        while s.t6.time6 != 16383:                   # run the T6RUPTs before the next pass
            t = t6rupt(s)
            assert set(t.segments) <= set(SEGMENTS)
