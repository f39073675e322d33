"""Guidance law identities, time to go, displays, window blend, redesignation sign."""
import math

import numpy as np
import pytest

from guidance.p64 import core
from guidance.p64.erasable import P64Erasable, P64Options
from guidance.p64.program import load_program


def test_quad_coefficients_without_lead_are_unity():
    assert core.quad_coefficients(-50.0, 0.0) == (1.0, 1.0, 1.0, 1.0)


def _st(ttf=-40.0):
    st = P64Erasable(prog=load_program("LUMINARY178"))
    st.ttf = ttf
    st.rgu = np.array([120.0, 3.0, -300.0])
    st.vgu = np.array([-5.0, 0.4, 12.0])
    return st


def test_quadguid_is_the_quartic_acceleration_leadtime_ahead():
    st = _st()
    p = st.prog
    RD, VD, AD = p.vec("R", 1), p.vec("V", 1), p.vec("A", 1)
    T = st.ttf
    L = -p.value("LEADTIME")
    acg = core.QUADGUID(st, 1)
    for k in range(3):
        # p(t) = RD + VD t + AD t^2/2 + c3 t^3 + c4 t^4 with p(T) = RG, p'(T) = VG
        m = np.array([[T ** 3, T ** 4], [3 * T ** 2, 4 * T ** 3]])
        rhs = np.array([st.rgu[k] - RD[k] - VD[k] * T - AD[k] * T * T / 2, st.vgu[k] - VD[k] - AD[k] * T])
        c3, c4 = np.linalg.solve(m, rhs)
        tl = T + L
        assert abs(acg[k] - (AD[k] + 6 * c3 * tl + 12 * c4 * tl * tl)) < 1e-9


def test_ttf_solves_the_cubic():
    st = _st(ttf=-30.0)
    core.TTF8CL(st, 1)
    p = st.prog
    T = st.ttf
    f = (p.star("J", 1) * T ** 3 + p.star("A", 1) * T ** 2
         + (p.star("V", 1) + 6 * st.vgu[2]) * T + 24 * (p.vec("R", 1)[2] - st.rgu[2]))
    assert abs(f) < 1e-6 * 24 * 300 and T < 0


def test_rootpsrs_gives_up_after_eight_passes():
    with pytest.raises(core.RootFailure):
        core.ROOTPSRS([1.0, 0.0, 1.0, 0.0], 0.3)     # x^2 + 1: no real root


def test_tredes_and_extlogic():
    st = _st(ttf=-20.0)
    core.TDISPSET(st)
    assert st.tredes == 10                           # 20 - 6 - 4
    st.ttf = -10.5
    core.TDISPSET(st)
    assert st.tredes == 0
    st.ttf = -12.1
    st.wchphase = st.wchphold = 1
    assert not core.EXTLOGIC(st)
    st.ttf = -11.9
    assert core.EXTLOGIC(st) and st.wchphase == 2 and st.flpass0 == 0
    c = P64Erasable(prog=load_program("LUMINARY178"), opts=P64Options(config="C"))
    core.apply_config(c)
    c.ttf = -20.0
    core.TDISPSET(c)
    assert c.tredes == 2                             # TCGFAPPR 14 s: zero at tgo 18 s


def test_window_blend():
    for lam, bz, bl in ((60.0, 0.0, math.cos(math.radians(60)) - 0.25882),
                        (70.0, 0.42262 - math.cos(math.radians(70)), math.cos(math.radians(70)) - 0.25882),
                        (80.0, 0.42262 - math.cos(math.radians(80)), 0.0)):
        got = core.lpd_blend(math.cos(math.radians(lam)))
        assert abs(got[0] - bz) < 1e-12 and abs(got[1] - bl) < 1e-12
    assert abs(core.lpd_blend(math.cos(math.radians(70)))[0] - 0.0806) < 1e-4


def test_exnorm_proj_is_cos_lpd_angle():
    st = _st()
    st.land = np.array([1738090.0, 0.0, 0.0])
    lam = math.radians(50.0)
    r = st.land + np.array([30.0 * math.tan(lam) * 0 + 30.0, 0.0, -30.0 / math.tan(lam)])
    xnb = np.array([1.0, 0.0, 0.0])                  # upright LM, LOS depression 50 deg
    proj = core.EXNORM(st, r, xnb)
    assert abs(proj - math.cos(lam)) < 1e-9
    assert np.allclose(st.unwc2 / np.linalg.norm(st.unwc2), core.unit(st.land - r))


def test_plus_az_click_moves_site_right():
    st = _st()
    st.land = np.array([1738090.0, 0.0, 0.0])
    st.land_true = st.land.copy()
    st.land_abs = 1738090.0
    st.mode, st.rupt10_enabled, st.redflag, st.tredes = 64, True, True, 30
    r = st.land + np.array([60.0, 0.0, -80.0])
    core.COUNTEM(st, az_clicks=+1)
    core.REDESIG(st, r, np.array([0.0, 1.0, 0.0]))
    # u' = u + 0.03491 YNB: lateral move ~ 0.03491 * slant range 100 / |u'_x| scale
    assert st.land[1] > 3.0 and st.land[1] * 8 == round(st.land[1] * 8)
    y_plus = st.land[1]
    core.COUNTEM(st, el_clicks=+1)
    z0 = st.land[2]
    core.REDESIG(st, r, np.array([0.0, 1.0, 0.0]))
    assert st.land[2] > z0 and y_plus > 0             # +EL: farther downrange
