"""The trim-gimbal law (GTS), TIMEGMBL, PRETIMCK and the GTS/RCS alternation, hand-worked
(TRIM_GIMBAL_CONTROL_SYSTEM pp.1464-1476, Q,R-AXES TRYGTS/CHKINGTS p.1441, P-AXIS PRETIMCK p.1420)."""
from math import sqrt

from guidance.dap import PassInputs, dap_pass, fresh_start, one_over_accs, set_deadband
from guidance.dap.gts import acdt_c12, drive_of_channel12, pretimck, switching_function, timegmbl
from guidance.dap.state import DapState


def test_switching_function_hand_worked():
    k = 0.001                                        # K = 0.3 ACCDOT, rad/s^3
    # alpha = 0, omega = 0: DEL = 0 (both words zero), NEGUSUM = K theta
    negu, s, dl = switching_function(0.002, 0.0, 0.0, k)
    assert (negu, dl) == (1, 0) and s == k * 0.002
    # alpha = 0.01, omega = 0: a^2/(2K) = 0.05, DEL = +1, x = 0.05,
    # NEGUSUM = K theta + alpha (x - a^2/(6K)) + sqrt(K x) x
    negu, s, dl = switching_function(0.002, 0.0, 0.01, k)
    a2 = 0.01 ** 2 / (2 * k)
    assert dl == 1 and negu == 1
    assert abs(s - (k * 0.002 + 0.01 * (a2 - a2 / 3) + sqrt(k * a2) * a2)) < 1e-15
    # theta < 0, omega < 0, alpha = 0: DEL = -1, x = -omega, NEGUSUM = K theta - sqrt(K x) x
    negu, s, dl = switching_function(-0.01, -0.001, 0.0, k)
    assert dl == -1 and negu == -1 and abs(s - (k * -0.01 - sqrt(k * 0.001) * 0.001)) < 1e-15
    # moving fast toward zero error: the root term turns the drive before the error does
    negu, _, _ = switching_function(0.001, -0.01, 0.0, k)
    assert negu == -1                                 # K e = 1e-6 < sqrt(K 0.01) 0.01 = 3.2e-5
    # no authority: no drive
    assert switching_function(0.1, 0.1, 0.1, 0.0)[0] == 0


def test_acdt_c12_bits_and_signed_jerk():
    s = DapState()
    s.block.accdot = (0.003, 0.002)
    s.negu = [1, -1]
    s.callgmbl = True
    acdt_c12(s)
    assert s.channel12 == 0o1000 | 0o2000            # Q bit 10 (+pitch bell), R bit 11 (-roll bell)
    assert s.accdot_signed == [-0.003, 0.002] and not s.callgmbl
    assert drive_of_channel12(s.channel12) == (1, -1)


def test_timegmbl_drive_time_and_the_2_s_lockout():
    s = DapState()
    s.block.accdot = (0.003, 0.003)
    s.aos = [0.01, -0.004]                           # t = 0.4 |AOS| / ACCDOT: 1.33 s and 0.53 s
    timegmbl(s)
    assert s.allowgts == 1 and s.negu == [1, -1] and s.gimbal_timer == [13, 5]
    assert drive_of_channel12(s.channel12) == (1, -1) and s.accdot_signed == [-0.003, 0.003]
    s.aos = [0.02, 0.0]                              # 2.67 s > 2 s: timer 25, ALLOWGTS 0; R: AOS 0 -> off
    timegmbl(s)
    assert s.allowgts == 0 and s.gimbal_timer[0] == 25 and s.negu == [1, 0]
    assert s.gimbal_timer[1] == 5                    # TGOFFNOW leaves the timer alone


def test_pretimck_counts_down_then_turns_off():
    s = DapState()
    s.block.accdot = (0.003, 0.003)
    s.negu = [1, 1]
    acdt_c12(s)
    s.gimbal_timer = [2, -1]
    assert pretimck(s) == ["GIMBAL_TIMER_DOWN"] and s.gimbal_timer == [1, -1]
    assert pretimck(s) == ["GIMBAL_TIMER_DOWN"] and s.gimbal_timer == [0, -1]
    assert pretimck(s) == ["GIMBAL_TURNOFF"]         # +0: third pass after 2
    assert s.gimbal_timer == [-1, -1] and s.negu == [0, 1] and drive_of_channel12(s.channel12) == (0, 1)
    assert s.accdot_signed[0] == 0.0


def _descent_state():
    s = fresh_start()
    s.driftbit = False
    set_deadband(s, "P64")
    one_over_accs(s, 7400.0, 11000.0, useqrjts=False)
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))           # STARTDAP
    one_over_accs(s, 7400.0, 11000.0, useqrjts=False)    # DAP running, INGTS 0 -> TIMEGMBL: ALLOWGTS 1
    assert s.allowgts == 1 and s.block.flat > 0
    return s


def test_gts_and_rcs_passes_alternate_and_keep_the_drive():
    s = _descent_state()
    s.aos = [0.002, -0.001]
    s.cdud = [0, 3, 0]                               # small pitch error inside the deadband
    kinds = []
    for _ in range(6):
        r = dap_pass(s, PassInputs(cdu=(0, 0, 0)))
        kinds.append(r.gts)
        if r.gts:
            assert "TRYGTS_GTS" in r.segments and "GTS" in r.segments and "RCS_QR" not in r.segments
            assert s.cotroler == -1 and s.ingts == 2 and s.gimbal_timer == [2, 2]
        else:
            assert "RCS_QR" in r.segments and not any(x.startswith("TRYGTS") for x in r.segments)
    assert kinds == [True, False] * 3
    assert s.negu != [0, 0] and r.gimbal.timer == (1, 1)   # timers never run out while GTS alternates


def test_jets_on_at_a_trygts_pass_start_the_nulling_drive():
    s = _descent_state()
    s.aos = [0.006, 0.0]
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))           # GTS pass: INGTS 2
    dap_pass(s, PassInputs(cdu=(0, 0, 0)))           # RCS pass: COTROLER 0 again
    s.channel5 = 0o204                               # +U jets on at the TRYGTS pass
    r = dap_pass(s, PassInputs(cdu=(0, 0, 0)))
    assert "TRYGTS_JETSON" in r.segments and "CHKINGTS_TIMEGMBL" in r.segments and not r.gts
    aos = s.aos[0]                                   # WORKTIME has moved AOS by the drives since
    assert s.ingts == 0 and s.negu[0] == 1 and s.gimbal_timer[0] == int(10 * 0.4 * aos / s.block.accdot[0])


def test_useqrjts_and_attitude_hold_lock_gts_out():
    s = _descent_state()
    s.useqrjts = True
    for _ in range(3):
        assert not dap_pass(s, PassInputs(cdu=(0, 0, 0))).gts
    s = _descent_state()
    dap_pass(s, PassInputs(cdu=(0, 0, 0), mode="ATT_HOLD"))   # TRYGTS comes before QRCONTRL: may be GTS
    for _ in range(4):                               # then CHEKSTIK keeps COTROLER = -1: RCS only
        r = dap_pass(s, PassInputs(cdu=(0, 0, 0), mode="ATT_HOLD"))
        assert not r.gts and "CHEKSTIK" in r.segments and "DETENTCK" in r.segments
    assert s.cotroler == -1 and s.ingts == 0
