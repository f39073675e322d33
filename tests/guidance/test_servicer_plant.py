"""SERVICER average-G and the plant model."""
import math
import random

import pytest

from guidance.erasable import Erasable
from guidance.padload import load_pad
from guidance.servicer import piparead, average_g, copycycl, init_state
from guidance.plant.lm import LM

PAD = load_pad("LM131R1")
RM = 1738090.0


def test_piparead_cells():
    e = Erasable()
    e.PIPTIME = 800
    piparead(e, (162, -3, 4), 1000, (0.1, 0.2, 0.3))
    assert e.PIPTIME1 == 1000 and e.PGUIDE == 200 and e.TEM == (-162, 3, -4)
    assert e.DELV == (162.0, -3.0, 4.0) and e.PIPATMP == (162, -3, 4) and e.CDUTEMP == (0.1, 0.2, 0.3)


def test_munrvg_free_fall_and_massmon_and_copycycl():
    e = Erasable()
    r0 = RM + 100.0
    init_state(e, PAD, (r0, 0.0, 0.0), (0.0, 0.0, 0.0), 7400.0, 0, (RM, 0.0, 0.0), (0.0, 0.0, 0.0))
    g = 4.902778e12 / r0 ** 2
    piparead(e, (0, 0, 0), 200, (0.0, 0.0, 0.0))
    average_g(e, PAD)
    assert e.R1S[0] == pytest.approx(r0 - 2.0 * g, abs=1e-6)       # R + GDT/2 * 2 s = r - g t^2 / 2
    assert e.V1S[0] == pytest.approx(-2.0 * g, rel=1e-4)
    # R lies on the x axis, so UNIT/R/ = (1, 0, 0) and the altitude rate HDOTDISP = UNIT/R/ . V1S is
    # V1S's x component: -g x 2 s (falling); ABVEL = |V1S| is the same 2 g; HCALC = |R1S| - |LAND| is the
    # 100 m less the g t^2 / 2 = 2 g fallen in the 2 s; PIPATMP holds the zero counts just read
    assert e.UNIT_R == pytest.approx((1.0, 0.0, 0.0))
    assert e.HDOTDISP == pytest.approx(e.V1S[0]) and e.HDOTDISP == pytest.approx(-2.0 * g, rel=1e-4)
    assert e.ABVEL == pytest.approx(2.0 * g, rel=1e-4)
    assert e.HCALC == pytest.approx(100.0 - 2.0 * g, abs=1e-6)
    assert e.PIPATMP == (0, 0, 0)
    copycycl(e, PAD)
    assert e.PIPTIME == 200 and e.R == e.R1S and e.PIPATMP == (0, 0, 0)
    # 10 m/s of thrust delta-V: MASS1 = MASS (1 - 10/2955.89); state gains the delta-V
    piparead(e, (1000, 0, 0), 400, (0.0, 0.0, 0.0))
    average_g(e, PAD)
    assert e.MASS1 == pytest.approx(7400.0 * (1 - 10.0 / 2955.89))
    assert e.PIPATMP == (1000, 0, 0)
    copycycl(e, PAD)
    assert e.MASS == e.MASS1 and e.PIPATMP == (0, 0, 0)


def test_pipa_quantisation_keeps_the_residual():
    lm = LM({"h_m": 40.0, "vz_mps": 0.0, "vh_mps": 0.0})
    lm.advance(0.5)
    c1 = lm.pipa_counts()
    assert all(isinstance(c, int) for c in c1)
    assert c1[0] == int(lm.pipa_acc[0])
    lm.zero_pipas()
    lm.advance(1.0)
    c2 = lm.pipa_counts()
    assert c1[0] + c2[0] == int(lm.pipa_acc[0])       # nothing lost at the read


def test_thrust_slews_at_3200_pulses_per_second_with_lag():
    lm = LM({"h_m": 400.0, "vz_mps": 0.0, "vh_mps": 0.0}, params={"ENGINE_TAU": 1e-3})
    f0 = lm.thrust_N
    lm.thrust_pulses(1600)
    lm.advance(0.25)
    assert lm.thrust_N - f0 == pytest.approx(800 * 12.532, rel=0.01)   # half-way after 0.25 s
    lm.advance(1.0)
    assert lm.thrust_N - f0 == pytest.approx(1600 * 12.532, rel=1e-3)
    lm.thrust_pulses(10000)
    lm.advance(5.0)
    assert lm.thrust_N == pytest.approx(43450.0)                       # the hardware stop


def test_advance_noop_and_determinism():
    a = LM({"h_m": 40.0}, rng=random.Random(5))
    b = LM({"h_m": 40.0}, rng=random.Random(5))
    for lm in (a, b):
        lm.advance(1.0)
        t = lm.t
        r = lm.r
        lm.advance(0.5)
        assert lm.t == t and lm.r == r
    assert a.r == b.r and a.radar() == b.radar()


def test_touchdown_record():
    lm = LM({"h_m": 10.0, "vz_mps": -1.0, "vh_mps": 0.5}, params={"ENGINE_TAU": 0.2})
    while lm.touchdown is None and lm.t < 30:
        lm.advance(lm.t + 0.1)
    td = lm.touchdown
    assert td is not None and lm.contact is not None and lm.contact["t_s"] < td["t_s"]
    # nav base 10 m above the surface, pads 4 m below it, falling about 1 m/s
    assert 5.0 < td["t_s"] < 6.5 and td["vz_mps"] == pytest.approx(-1.0, abs=0.05)
    assert td["vh_mps"] == pytest.approx(0.5, abs=0.01)


def test_dap_follows_ramp_and_shows_stale_commands():
    from guidance.findcduw import FindcduwResult
    lm = LM({"h_m": 400.0, "vz_mps": 0.0, "vh_mps": 0.0})
    d = math.radians(0.5)                         # 10 deg over 2 s in IGA
    cmd = FindcduwResult((0.0, d, 0.0), (0.0, 5 * d, 0.0), (0.0, 0.0, 0.0), False, (), (0, 0, 0))
    lm.dap_load(cmd)
    for j in range(20):
        lm.dap_pass()
        lm.advance(0.1 * (j + 1))
    assert math.degrees(lm.cdud()[1]) == pytest.approx(10.0, abs=1e-9)
    assert abs(math.degrees(lm.gim[1]) - 10.0) < 2.0
    for j in range(20, 40):                        # no new FINDCDUW: the DAP keeps ramping
        lm.dap_pass()
        lm.advance(0.1 * (j + 1))
    assert math.degrees(lm.cdud()[1]) == pytest.approx(20.0, abs=1e-9)
