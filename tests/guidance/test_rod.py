"""P66 vertical (ROD) channel: RODCOMP steps against hand-derived values."""
import pytest

from guidance.erasable import Erasable
from guidance.padload import load_pad
from guidance.servicer import init_state
from guidance.p66 import (rodcomp_clicks, rodcompa, rodcomp_itrpnt1, rodcomp_measure, strtp66a, startp66,
                          lateness_ok, omit_pass, rstcthrt, incr_cntthrot)

PAD = load_pad("LM131R1")
RM = 1738090.0
G = 4.902778e12 / (RM + 40.0) ** 2


def _e(vz=-1.3):
    e = Erasable()
    init_state(e, PAD, (RM + 40.0, 0.0, 0.0), (vz, 0.0, 0.0), 7400.0, 1000, (RM, 0.0, 0.0), (0.0, 0.0, 0.0))
    e.THISTPIP = 1000
    e.VDGVERT = vz
    e.RODSCAL1 = PAD.RODSCALE
    return e


def test_one_rod_click_is_0p3048_over_taurod():
    e = _e()
    rodcomp_itrpnt1(e, PAD, (0.0, 0.0, 0.0), (0, 0, 0))
    a0 = e.AFC
    assert a0 == pytest.approx(G, rel=1e-9)            # on the commanded rate, upright: A = g
    e.RODCOUNT = 1
    rodcomp_clicks(e, PAD, auto_throttle=True)
    assert e.RODCOUNT == 0
    assert e.VDGVERT == pytest.approx(-1.3 + 0.30479431)
    rodcomp_itrpnt1(e, PAD, (0.0, 0.0, 0.0), (0, 0, 0))
    assert e.AFC - a0 == pytest.approx(0.3048 / 1.5, abs=2e-4)   # before the lag term


def test_click_command_divided_by_tilt_cosine():
    import math
    e = _e()
    e.VDGVERT = -1.3 + 0.3
    rodcomp_itrpnt1(e, PAD, (0.0, math.radians(20.0), 0.0), (0, 0, 0))
    assert e.AFC == pytest.approx((0.3 / 1.5 + G) / math.cos(math.radians(20.0)), rel=1e-6)


def test_manual_throttle_resets_vdgvert_to_hdotdisp():
    e = _e()
    e.HDOTDISP = -2.0
    e.RODCOUNT = 3
    rodcomp_clicks(e, PAD, auto_throttle=False)
    assert e.VDGVERT == -2.0 and e.RODCOUNT == 0
    # Luminary 210 with CHANBKUP bit 4: channel 30 bit 5 ignored, auto throttle assumed
    e = _e()
    e.HDOTDISP = -2.0
    rodcomp_clicks(e, load_pad("LUMINARY210").replace(CHANBKUP=0o11), auto_throttle=False)
    assert e.VDGVERT == -1.3


def test_rodcompa_delta_v_bookkeeping_across_a_readaccs():
    e = _e()
    e.OLDPIPA = (100, 0, 0)      # last RODCOMP saw 100 pulses
    e.TEM = (-160, 0, 0)          # READACCS then read 160 and zeroed the counters
    e.PIPATMP = (160, 0, 0)       # ... and COPYCYCL has not yet run
    mpac = rodcompa(e, PAD, (55, 0, 0), 1035)
    assert e.DELVROD == (-115, 0, 0)        # -(160 - 100 + 55)
    assert mpac == (215.0, 0, 0)            # delta-V since PIPTIME = 55 + 160
    assert e.TEM == (0, 0, 0) and e.OLDPIPA == (55, 0, 0) and e.THISTPIP == 1035


def test_measured_acceleration_lag_and_fweight_terms():
    e = _e()
    e.LASTTPIP = 900
    e.THISTPIP = 1000
    e.DELVROD = (-int(round((G + 0.5) * 100)), 0, 0)   # (g + 0.5) m/s^2 over 1 s
    pdl = rodcomp_itrpnt1(e, PAD, (0.0, 0.0, 0.0), (0, 0, 0))
    am = rodcomp_measure(e, PAD, pdl)
    assert am == pytest.approx(round((G + 0.5) * 100) / 100.0)
    assert e.LASTTPIP == 1000
    assert e.AFC == pytest.approx(G + 0.41333 * (G - am), abs=1e-6)
    # FWEIGHT = 100 pulses adds 100 / (7400 * 0.0797959872) = 0.16935 m/s^2 to the measured value
    e.LASTTPIP, e.FWEIGHT = 900, 100.0
    pdl = rodcomp_itrpnt1(e, PAD, (0.0, 0.0, 0.0), (0, 0, 0))
    rodcomp_measure(e, PAD, pdl)
    assert e.AFC == pytest.approx(G + 0.41333 * (G - am - 0.169347), abs=1e-5)


def test_force_limits_and_overflow():
    e = _e()
    e.VDGVERT = 50.0
    e.LASTTPIP, e.DELVROD = 900, (-162, 0, 0)
    rodcomp_measure(e, PAD, rodcomp_itrpnt1(e, PAD, (0.0, 0.0, 0.0), (0, 0, 0)))
    assert e.AFC == pytest.approx(28023.8 / 7400.0)
    e.VDGVERT = -50.0
    e.LASTTPIP = 900
    rodcomp_measure(e, PAD, rodcomp_itrpnt1(e, PAD, (0.0, 0.0, 0.0), (0, 0, 0)))
    assert e.AFC == pytest.approx(4359.3 / 7400.0)
    # two jobs in RODCOMP: PERP66 = 0 is a DDV overflow
    e.LASTTPIP = e.THISTPIP
    rodcomp_measure(e, PAD, rodcomp_itrpnt1(e, PAD, (0.0, 0.0, 0.0), (0, 0, 0)))
    assert e.OVFIND


def test_strtp66a_reinit_and_startp66():
    e = _e()
    e.TEM = (-7, -1, 2)
    e.FWEIGHT, e.FCOLD, e.HDOTDISP = 33.0, 1000.0, -1.25
    e.WM = (2.66e-6, 0.0, 0.0)
    e.R = (RM + 40.0, 0.0, 100.0)
    startp66(e, PAD)
    assert e.VDGVERT == -1.25 and e.MODREG == 66 and e.RODFLAG
    assert e.OLDPIPA == (7, 1, -2) and e.DELVROD == (0, 0, 0) and e.LASTTPIP == e.PIPTIME
    assert e.FWEIGHT == 0.0 and e.FCOLD == 0.0 and e.CNTTHROT == -3
    assert e.VHZC == pytest.approx((0.0, -2.66e-6 * 100.0, 0.0))  # WM x R
    vhzc = e.VHZC
    e.CNTTHROT, e.VDGVERT = 5, -0.7
    e.R = (RM + 40.0, 0.0, 0.0)
    strtp66a(e, PAD)           # omission / restart re-init keeps VHZC, CNTTHROT, VDGVERT (LM131R1)
    assert e.VHZC == vhzc and e.CNTTHROT == 5 and e.VDGVERT == -0.7


def test_lateness_and_01466_rule():
    assert lateness_ok(1150, 1000, PAD) and not lateness_ok(1151, 1000, PAD)
    e = _e()
    rstcthrt(e, PAD)                         # -3
    for _ in range(3):
        incr_cntthrot(e)                     # -2, -1, -0
    assert e.CNTTHROT_NEG0
    assert omit_pass(e, PAD) == 0o1466 and not e.RODFLAG   # 3 throttlings <= TOOFEW: alarm
    for _ in range(4):
        incr_cntthrot(e)                     # -2 -1 -0 +1
    assert e.CNTTHROT == 1
    assert omit_pass(e, PAD) is None         # 4 throttlings: silent omission
