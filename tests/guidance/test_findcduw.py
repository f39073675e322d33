"""FINDCDUW against Memo 27 and the listing."""
import math

import pytest
from hypothesis import given, strategies as st

from guidance.erasable import Erasable
from guidance.padload import load_pad
from guidance.findcduw import findcduw, nb2cdusp, parltest, fltrsub, initcduw
from guidance.servicer import one_over_accs
from guidance.vec import sm_to_nb, scale

PAD = load_pad("LM131R1")
D = math.radians


def _e(cdud):
    e = Erasable()
    initcduw(e)
    e.XNBPIP, e.YNBPIP, e.ZNBPIP = sm_to_nb(cdud)
    e.DELV = (0.0, 0.0, 0.0)
    e.ONEJACC = one_over_accs(PAD, 7400.0)
    return e


def test_modular_subtraction_177_minus_minus178_is_minus5():
    cdud = (0.0, D(-178.0), 0.0)
    e = _e(cdud)
    x1 = (math.cos(D(177.0)), 0.0, -math.sin(D(177.0)))        # IGA = atan2(-X_z, X_x) = 177 deg
    res = findcduw(e, PAD, scale(1.6, x1), cdud, cdud)
    assert math.degrees(res.cphi[1]) == pytest.approx(177.0, abs=1e-6)
    assert math.degrees(res.delcdu[1]) == pytest.approx(0.05 * -5.0, abs=1e-6)   # not +355 deg
    assert math.degrees(res.delcdu[0]) == pytest.approx(0.0, abs=1e-6)
    assert math.degrees(res.delcdu[2]) == pytest.approx(0.0, abs=1e-6)
    # rates: Q = cos(MGA)cos(OGA) dY / 2 s = -2.5 deg/s; lag = w|w| / (4 1JACC_Q)
    wq = D(-2.5)
    assert res.omegad[1] == pytest.approx(wq, rel=1e-6)
    assert res.lag[1] == pytest.approx(wq * abs(wq) / (4 * e.ONEJACC[1]), rel=1e-6)
    assert not res.stoprate and res.alarms == ()


def test_00402_when_the_thrust_command_will_not_unitize():
    e = _e((0.0, 0.0, 0.0))
    e.DELCDU = (1.0, 1.0, 1.0)
    res = findcduw(e, PAD, (0.0, 0.0, 0.0), (0, 0, 0), (0, 0, 0))
    assert res.alarms == (0o402,) and res.stoprate and e.DELCDU == (0.0, 0.0, 0.0)
    assert 0o402 in e.ALARMS
    e.UNWC2 = (0.0, 0.0, 0.0)       # the window vector too
    res = findcduw(e, PAD, (1.6, 0.0, 0.0), (0, 0, 0), (0, 0, 0))
    assert res.alarms == (0o402,)


def test_middle_gimbal_limit_and_00401():
    e = _e((0.0, 0.0, 0.0))
    x1 = (math.cos(D(80.0)), math.sin(D(80.0)), 0.0)
    res = findcduw(e, PAD, x1, (0, 0, 0), (0, 0, 0))
    assert 0o401 in res.alarms
    assert math.degrees(res.cphi[2]) == pytest.approx(70.0, abs=1e-9)
    assert math.degrees(res.delcdu[2]) == pytest.approx(0.05 * 20.0, abs=1e-9)   # 20 deg per 2 s limit


def test_parltest_15_degrees():
    x = (1.0, 0.0, 0.0)
    assert not parltest((math.cos(D(14.0)), math.sin(D(14.0)), 0.0), x, PAD.DOTSWFMX)
    assert parltest((math.cos(D(16.0)), math.sin(D(16.0)), 0.0), x, PAD.DOTSWFMX)
    assert not parltest((-math.cos(D(14.0)), math.sin(D(14.0)), 0.0), x, PAD.DOTSWFMX)   # anti-parallel


def test_z_parallel_to_thrust_falls_back_to_minus_x():
    e = _e((0.0, 0.0, 0.0))
    res = findcduw(e, PAD, (0.0, 0.0, 1.6), (0, 0, 0), (0, 0, 0))   # thrust along ZNB: use -XNB
    # commanded frame X = +Z_sm, Z = -X_sm -> MGA 0, IGA -90 deg; the change is limited to 20 deg / 2 s
    assert math.degrees(res.cphi[1]) == pytest.approx(-90.0, abs=1e-6)
    assert math.degrees(res.cphi[2]) == pytest.approx(0.0, abs=1e-6)
    assert math.degrees(res.delcdu[1]) == pytest.approx(-1.0, abs=1e-9)
    assert not e.FLAGOODW


def test_x_override_and_45_degree_false_start_rule():
    cdud = (0.0, 0.0, 0.0)
    e = _e(cdud)
    e.XOVINFLG = True                             # X override inhibited: window good
    e.UNWC2 = (0.0, math.sin(D(10.0)), math.cos(D(10.0)))      # window rotated 10 deg about X
    res = findcduw(e, PAD, (1.6, 0.0, 0.0), cdud, cdud)
    assert e.FLAGOODW and math.degrees(res.delcdu[0]) == pytest.approx(0.05 * -10.0, abs=1e-6)
    e = _e(cdud)
    e.XOVINFLG = False                            # X override permitted (P66): no X-axis change
    e.UNWC2 = (0.0, math.sin(D(10.0)), math.cos(D(10.0)))
    res = findcduw(e, PAD, (1.6, 0.0, 0.0), cdud, cdud)
    assert res.delcdu[0] == pytest.approx(0.0, abs=1e-12)
    e = _e(cdud)
    e.XOVINFLG = True
    e.UNWC2 = (0.0, math.sin(D(10.0)), math.cos(D(10.0)))
    tilt = (math.cos(D(50.0)), 0.0, -math.sin(D(50.0)))       # IGA change 50 deg > 45: FLAGOODW := 0
    res = findcduw(e, PAD, tilt, cdud, cdud)
    assert not e.FLAGOODW


def test_docked_limits_are_2_degrees():
    e = _e((0.0, 0.0, 0.0))
    e.CSMDOCKD = True
    res = findcduw(e, PAD, (math.cos(D(30.0)), 0.0, -math.sin(D(30.0))), (0, 0, 0), (0, 0, 0))
    assert math.degrees(res.delcdu[1]) == pytest.approx(0.05 * 2.0, abs=1e-9)


def test_thrust_direction_filter_step_and_total_limits():
    assert fltrsub(0.0, 0.05, 0.2, 0.007, 0.129) == pytest.approx(0.007)       # 0.2*0.05 = 0.01 > 7 mrad
    assert fltrsub(0.0, 0.02, 0.2, 0.007, 0.129) == pytest.approx(0.004)
    assert fltrsub(0.125, 0.5, 0.2, 0.007, 0.129) == pytest.approx(0.129)
    e = _e((0.0, 0.0, 0.0))
    e.DELV = (1000.0, 50.0, 0.0)                   # measured thrust 50 mrad off X toward +Y
    findcduw(e, PAD, (1.6, 0.0, 0.0), (0, 0, 0), (0, 0, 0))
    assert e.UNFV2[0] == pytest.approx(0.007) and e.UNFV2[1] == pytest.approx(0.0)


def test_not_pngcs_auto_stoprate_but_cphi_updated():
    e = _e((0.0, 0.0, 0.0))
    res = findcduw(e, PAD, (math.cos(D(5.0)), 0.0, -math.sin(D(5.0))), (0, 0, 0), (0, 0, 0), pngcs_auto=False)
    assert res.stoprate and res.alarms == () and math.degrees(res.cphi[1]) == pytest.approx(5.0)


@given(st.floats(-3.1, 3.1), st.floats(-3.1, 3.1), st.floats(-1.3, 1.3))
def test_nb2cdusp_inverts_the_gimbal_matrix(o, i, m):
    x, y, z = sm_to_nb((o, i, m))
    oo, ii, mm = nb2cdusp(x, y, z)
    for a, b in ((o, oo), (i, ii), (m, mm)):
        assert math.remainder(a - b, 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
