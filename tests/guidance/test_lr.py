"""R12 (guidance/lr.py) by hand: each test states the arithmetic of the listing (LM131R1 SERVICER p.867-890,
Luminary210 SERVICER p.877-894) it checks."""
from __future__ import annotations

import math

import pytest

from guidance import lr
from guidance.erasable import Erasable
from guidance.padload import load_pad
from guidance.servicer import mungrav
from guidance.vec import norm

RM = 1_737_400.0


@pytest.fixture
def pad():
    return load_pad("LM131R1")


def _e(pad, h=100.0, modreg=66):
    """An erasable at altitude h over the site on the SM X axis, body axes = SM axes (CDUs zero)."""
    e = Erasable()
    e.LAND = (RM, 0.0, 0.0)
    e.R1S = e.R = (RM + h, 0.0, 0.0)
    e.UNIT_R = (1.0, 0.0, 0.0)
    e.HCALC = h
    e.MODREG = modreg
    lr.initial_state(e, pad, high_gate_passed=True)
    return e


def test_setpos_with_zero_angles_is_the_antenna_frame(pad):
    """SETPOS with LRALPHA2 = LRBETA2 = 0: M = I, so VX/VY/VZBEAMNB are the unit axes (VZ = VX x VY) and
    HBEAMNB the unit HBEAMANT (-.4687018041, 0, -.1741224271)/0.5 = (-0.9374036, 0, -0.3482449)."""
    p = pad.replace(LRALPHA2=0.0, LRBETA2=0.0)
    e = Erasable()
    lr.setpos(e, p, 2)
    assert e.VXBEAMNB == pytest.approx((1, 0, 0)) and e.VYBEAMNB == pytest.approx((0, 1, 0))
    assert e.VZBEAMNB == pytest.approx((0, 0, 1))
    assert e.HBEAMNB == pytest.approx((-0.9374036082, 0.0, -0.3482448542))
    assert e.LRPOS == 2


def test_delta_h_is_the_slant_range_times_the_beam_cosine_less_hcalc(pad):
    """POSUPDAT: altitude = HMEAS (-HBEAM_SM . UNIT/R/).  Position 2 tilts the beam by LRALPHA2 about X and
    LRBETA2 about Y; with the body on the SM axes the cosine is -HBEAMNB[0].  A slant range of
    100 / cos gives DELTAH = 0; 5 m more range gives 5 cos."""
    e = _e(pad, h=100.0)
    cos = -e.HBEAMNB[0]
    assert 0.93 < cos < 0.95                       # 20.4 deg beam, nearly untouched by the 0.04-deg beta
    e.HMEAS = 100.0 / cos
    assert lr.delta_h(e) == pytest.approx(0.0, abs=1e-9)
    e.HMEAS = 100.0 / cos + 5.0
    assert lr.delta_h(e) == pytest.approx(5.0 * cos)


def test_reasonableness_is_delqfix_plus_h_over_8_and_over_4_in_210():
    """LM131R1 p.878: |DH| < DELQFIX + H/8 = 60.9375 + 12.5 = 73.4375 at H = 100 m; Luminary 210 p.888:
    DELQFIX + H/4 = 30.5 + 25 = 55.5."""
    for rev, limit in (("LM131R1", 73.4375), ("LUMINARY210", 55.5)):
        p = load_pad(rev)
        e = _e(p, h=100.0)
        for dh, ok in ((limit - 0.01, True), (-(limit - 0.01), True), (limit + 0.01, False)):
            e.DELTAH = dh
            assert lr.altitude_reasonable(e, p) is ok, (rev, dh)
        assert e.LRLCTR == 3


def test_position_update_weight_and_lrhmax(pad):
    """NOREASN1: W = LRWH (LRHMAX - H)/LRHMAX = 0.35 (15240 - 100)/15240 = 0.347703; R1S += DH W UNIT/R/,
    then MUNGRAV of the new R1S.  At H >= LRHMAX no update."""
    e = _e(pad, h=100.0)
    e.DELTAH = 10.0
    assert lr.position_update(e, pad)
    assert e.R1S[0] == pytest.approx(RM + 100.0 + 10.0 * 0.35 * 15140.0 / 15240.0)
    assert e.GDT1_2 == pytest.approx(mungrav(pad, e.R1S))
    e = _e(pad, h=15240.0)
    e.DELTAH = 10.0
    assert not lr.position_update(e, pad) and e.R1S[0] == RM + 15240.0


def test_lroff_clears_the_permit_below_hlroff_in_lm131r1_only():
    """LM131R1 NOREASON -> LROFF?: H - HLROFF = 10 - 15.25 < 0 -> CLEAR LRINH, no incorporation.
    Luminary 131 (no LROFF?) incorporates at the same altitude."""
    for rev, style, cleared in (("LM131R1", "NOREASON", True), ("LUMINARY131", "none", False)):
        p = load_pad(rev)
        e = _e(p, h=10.0)
        e.RNGEDBIT = True
        e.HMEAS = 10.5 / -e.HBEAMNB[0]
        pieces, requests, go_on = lr.r12_position_part(e, p, lr.R12Style("LRHTASK", False, style), 2, None)
        assert go_on and requests == []
        assert e.LRINH is (not cleared)
        assert ("LR_POS_INCORP" in pieces) is (not cleared) and ("LR_LROFF" in pieces) is cleared


def test_velocity_weights(pad):
    """VUPDAT/WSTOR: V below LRVF (60.9) -> LRWVF 0.2; between, LRWV (LRVMAX - V)/LRVMAX = 0.3 (609.4 -
    300)/609.4; above LRVMAX 0; MODREG above 64 (P65-P67) -> LRWVFF 0.1 whatever V."""
    beam = (0.0, 0.0, 1.0)
    cases = ((50.0, 64, 0.2), (300.0, 64, 0.3 * 309.4 / 609.4), (700.0, 64, 0.0), (300.0, 66, 0.1))
    for v, modreg, w in cases:
        e = _e(pad, modreg=modreg)
        e.ABVEL = v
        e.V1S = (0.0, 0.0, 0.0)
        e.VSELECT = 1
        assert lr.velocity_update(e, pad, 2.0, beam)
        assert e.V1S[2] == pytest.approx(2.0 * w), (v, modreg)


def test_vxinh_after_a_failed_z_skips_the_next_x(pad):
    """VFAIL on VSELECT 0 (Z) sets VXINH; the next passed reading clears it, and if it is X (VSELECT 2) it
    is not incorporated (ENDVDAT); a passed Y reading with VXINH clear is."""
    e = _e(pad)
    e.VSELECT = 0
    lr.vfail(e)
    assert e.VXINH
    e.VSELECT = 2
    assert not lr.velocity_update(e, pad, 1.0, (1.0, 0.0, 0.0)) and not e.VXINH
    e.VSELECT = 1
    assert lr.velocity_update(e, pad, 1.0, (0.0, 1.0, 0.0))


def test_velocity_test_bound_is_velbias_plus_vu_over_8(pad):
    """VELUPDAT (Luminary 210 form, VU = V1S - WM x R1S): bound VELBIAS + |VU|/8 = 0.762 + 8/8 = 1.762 m/s
    for VU = (0, 0, 8) and the Z beam; VMEAS 9.7 passes (DV 1.7), 9.8 fails (DV 1.8)."""
    e = _e(pad)
    e.WM = (0.0, 0.0, 0.0)
    e.V1S = (0.0, 0.0, 8.0)
    e.VSELECT = 0
    e.VZBEAMNB = (0.0, 0.0, 1.0)
    for vm, ok in ((9.7, True), (9.8, False)):
        e.VMEAS = vm
        passed, dv, beam = lr.velocity_test(e, pad, at_piptime=True)
        assert passed is ok and dv == pytest.approx(vm - 8.0) and beam == pytest.approx((0, 0, 1))


def test_lm131r1_velocity_estimate_is_at_rdgims_time(pad):
    """LM131R1 VU = V + KPIP PIPTEM + (LRVTIME - PIPTIME)/1 s GDT/2 + DELVS: V = (1, 0, 0), 50 pulses of
    0.01 m/s on Z, 0.5 s after PIPTIME with GDT/2 = (-1.6, 0, 0), DELVS 0 -> (1 - 0.8, 0, 0.5)."""
    e = _e(pad)
    e.V, e.PIPTEM, e.PIPTIME, e.LRVTIME = (1.0, 0.0, 0.0), (0, 0, 50), 1000, 1050
    e.GDT_2, e.DELVS = (-1.6, 0.0, 0.0), (0.0, 0.0, 0.0)
    assert lr.velocity_estimate(e, pad, at_piptime=False) == pytest.approx((0.2, 0.0, 0.5))


def test_valtchk_speed_per_revision():
    """VALTCHK: LM131R1 reads velocity below 6KFT/SEC = 1828.8 m/s, Luminary 099 below 2,000 ft/s = 609.6
    (apollo11.md 3.3); once READVEL is set it stays set."""
    p = load_pad("LM131R1")
    e = _e(p)
    e.ABVEL = 1830.0
    assert not lr.valtchk(e, p) and not e.READVEL
    e.ABVEL = 1820.0
    assert lr.valtchk(e, p) and e.READVEL
    e.ABVEL = 5000.0
    assert lr.valtchk(e, p)
    p99 = load_pad("LUMINARY099")
    e = _e(p99)
    e.ABVEL = 1000.0
    assert not lr.valtchk(e, p99)
    e.ABVEL = 600.0
    assert lr.valtchk(e, p99)


def test_stilbad_waits_two_good_readings_after_bad_data(pad):
    """LRHJOB: HBAD -> STILBADH := 2; then CCS STILBADH: 2 -> 1 (discard), 1 -> 0 (discard), 0 -> store."""
    e = _e(pad)
    good = {"range_m": 50.0, "good": True}
    assert lr.store_altitude(e, {"range_m": 0.0, "good": False}) == "bad" and e.STILBADH == 2
    assert [lr.store_altitude(e, good) for _ in range(3)] == ["wait", "wait", "stored"]
    assert e.RNGEDBIT and e.HMEAS == 50.0


def test_vselect_sequence_is_x_y_z():
    """LRVJOB/ENDLRV: CCS VSELECT, zero -> TWO: 0 -> 2 -> 1 -> 0 (X, Y, Z)."""
    seq, v = [], 0
    for _ in range(4):
        v = lr.next_vselect(v)
        seq.append(v)
    assert seq == [2, 1, 0, 2]


def test_higatchk_time_and_attitude(pad):
    """HIGATCHK: TTF + RPCRTIME (62 s) > 0 and QSW (-1) - UXBXP <= 0: TTF -70 s no; -60 s yes (any
    attitude, since UXBXP >= -1); no TTF (no guidance phase) no."""
    e = _e(pad)
    e.XNBPIP = (0.9, 0.0, 0.436)
    assert not lr.higatchk(e, pad, -70.0)
    assert lr.higatchk(e, pad, -60.0)
    assert not lr.higatchk(e, pad, None)


def test_higatask_and_the_511_alarm(pad):
    """Before high gate: HIGATCHK true -> HIGATASK (PSTHIGAT, NOLRREAD set, FINDVAC HIGATJOB asked, R12 ends
    at CONTSERV); false with the antenna not in position 1 -> alarm 511.  NOLRREAD -> nothing but the
    gates."""
    e = _e(pad)
    e.PSTHIGAT = False
    e.RNGEDBIT = True
    pieces, req, go_on = lr.r12_position_part(e, pad, lr.R12Style(), 1, -50.0)
    assert req == ["HIGATASK"] and not go_on and e.PSTHIGAT and e.NOLRREAD and not e.RNGEDBIT
    assert lr.r12_position_part(e, pad, lr.R12Style(), 1, -50.0)[0] == ["LR_GATES"]
    e = _e(pad)
    e.PSTHIGAT = False
    pieces, req, go_on = lr.r12_position_part(e, pad, lr.R12Style(), 2, -100.0)
    assert req == ["ALARM_511"] and not go_on


def test_luminary210_postst_counts_five_passes_before_511():
    """Luminary 210 POSTST: no single position discrete -> 511CTR 4, 3, 2, 1, 0 ... CCS: the fifth pass
    alarms (511CTR 0), then -0 bypasses further alarms; a discrete again re-arms it (4)."""
    p = load_pad("LUMINARY210")
    e = _e(p)
    style = lr.R12Style("R12READ", False, "MUNRETRN")
    alarms = [lr.r12_position_part(e, p, style, None, None)[1] for _ in range(7)]
    assert alarms == [[], [], [], [], ["ALARM_511"], [], []]
    lr.r12_position_part(e, p, style, 2, None)
    assert e.CTR511 == 4


def test_luminary210_lroff_runs_before_r12():
    """Luminary 210 MUNRETRN: XORFLG set -> LROFF?: H 10 < HLROFF -> LRINH cleared even with no reading."""
    p = load_pad("LUMINARY210")
    e = _e(p, h=10.0)
    lr.r12_position_part(e, p, lr.R12Style("R12READ", False, "MUNRETRN"), 2, None)
    assert not e.LRINH


def test_readlr_gate_of_luminary099():
    """Luminary 099 35KCHK: READLR set once HCALC < 50,000 ft (15,240 m); until then R12 is only the gates."""
    p = load_pad("LUMINARY099")
    e = _e(p, h=16000.0)
    e.READLR = False
    style = lr.R12Style("LRHTASK", True, "none")
    assert lr.r12_position_part(e, p, style, 1, None) == (["LR_GATES"], [], False)
    e.HCALC = 15000.0
    assert lr.r12_position_part(e, p, style, 2, None)[2] and e.READLR


def test_xorchk_sets_the_override_inhibit_once(pad):
    """30KCHK: XORFLG clear and H < 9,144 m -> XOVINFLG and XORFLG set; a second pass does nothing."""
    e = _e(pad, h=9000.0)
    e.XORFLG = e.XOVINFLG = False
    assert lr.xorchk(e, pad) and e.XOVINFLG and e.XORFLG
    e.XOVINFLG = False
    assert not lr.xorchk(e, pad) and not e.XOVINFLG
    assert math.isclose(pad.ALT_30KFT, 30000 * 0.3048)
    assert norm(e.UNIT_R) == pytest.approx(1.0)
