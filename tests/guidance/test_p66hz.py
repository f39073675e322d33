"""P66 horizontal channel: AHZLIM table, gain table, the law itself."""
import math

import pytest

from guidance.erasable import Erasable
from guidance.padload import load_pad
from guidance.p66 import p66hz_command, p66hz_limit

PAD = load_pad("LM131R1")
LSB = 2.0 ** -18 * 1e4     # SP LSB of UNFC/2 and AHZLIM, m/s^2

# Memo 143 AHZLIM table: angle, m/s^2 (3 digits), octal
MEMO143_AHZLIM = [(15, .435, 0o13), (20, .591, 0o17), (25, .757, 0o24), (30, .936, 0o31),
                  (35, 1.135, 0o36), (40, 1.360, 0o44), (45, 1.623, 0o53), (60, 2.810, 0o112)]


@pytest.mark.parametrize("deg,mps2,octal", MEMO143_AHZLIM)
def test_ahzlim_table_from_g_tan_angle(deg, mps2, octal):
    g = PAD.GHZ_DECIMAL                         # 1.62292, the DEC card of GHZ
    a = g * math.tan(math.radians(deg))
    assert round(a / LSB) == octal              # every octal entry reproduced exactly
    assert a == pytest.approx(mps2, abs=0.002)  # decimals are 3-digit approximations


def test_flown_ahzlim_is_the_20_degree_row():
    assert round(PAD.AHZLIM / LSB) == 0o17


def _state(v, unfc_prev, vhzc=(0.0, 0.0, 0.0)):
    e = Erasable()
    e.V = v
    e.UNFC2 = unfc_prev
    e.VHZC = vhzc
    return e


def test_law_hand_example():
    # V_y - VHZC_y = 1 m/s, previous command y = 0.1: -0.4*0.1 - 1/5 = -0.24 m/s^2 (within the limit)
    e = _state((-1.3, 1.0, 0.0), (1.62, 0.1, 0.0))
    cmd = p66hz_limit(e, PAD, p66hz_command(e, PAD))
    assert cmd[0] == PAD.GHZ
    assert cmd[1] == pytest.approx(-PAD.QHZ * 0.1 - 1.0 / 5.0, abs=1e-9)
    assert cmd[2] == pytest.approx(-PAD.QHZ * 0.0, abs=1e-12)


def test_law_uses_vhzc_and_limits_each_axis():
    e = _state((0.0, 5.0, -5.0), (1.62, 0.0, 0.0), vhzc=(0.0, 1.0, 0.0))
    cmd = p66hz_limit(e, PAD, p66hz_command(e, PAD))
    assert cmd[1] == pytest.approx(-PAD.AHZLIM)   # -(5-1)/5 = -0.8 -> limited to -0.572
    assert cmd[2] == pytest.approx(PAD.AHZLIM)


def test_law_unlimited_y_value():
    e = _state((0.0, 2.0, 0.0), (1.62, 0.0, 0.0), vhzc=(0.0, 1.0, 0.0))
    cmd = p66hz_limit(e, PAD, p66hz_command(e, PAD))
    assert cmd[1] == pytest.approx(-0.2)


def _spectral_radius(tau, q, k=1.0, n=60):
    """Run the law in the one-period-delay model e(i+1) = e(i) + k T a(i-1) (guidance_math.md 1.5)
    with the real p66hz_command (limit off) and measure the asymptotic 2-s ratio."""
    pad = PAD.replace(TAUHZ=tau, QHZ=q, AHZLIM=1e9)
    e = _state((0.0, 1.0, 0.0), (1.62, 0.0, 0.0))
    a_prev = 0.0
    hist = []
    for _ in range(n):
        cmd = p66hz_limit(e, pad, p66hz_command(e, pad))
        vy = e.V[1] + k * 2.0 * a_prev     # the acceleration commanded last pass acts over this period
        a_prev = cmd[1]
        e.UNFC2 = cmd
        e.V = (0.0, vy, 0.0)
        hist.append(math.hypot(vy, a_prev))
    return (hist[-1] / hist[-21]) ** (1 / 20)


@pytest.mark.parametrize("tau,q,rho", [(5.0, 0.4, 0.6), (4.0, 0.45, 0.435), (3.448, 0.5, 0.283),
                                       (2.857, 0.525, 0.418)])
def test_memo143_gain_table_rows(tau, q, rho):
    # Hand-derived roots of z^2 + (Q-1) z + (T/tau - Q) = 0: row 1 -> 0 and 0.6 ("dead beat", ~4 s);
    # rows 2-4 -> |z|max 0.435, 0.283 (complex), 0.418 (complex)
    assert _spectral_radius(tau, q) == pytest.approx(rho, abs=0.01)


def test_memo143_gain_octals_decode():
    for octal_tau, octal_q, tau, q in [(0o7640, 0o14632, 5.0, .40), (0o6200, 0o16315, 4.0, .45),
                                       (0o5306, 0o20000, 3.448, .50), (0o4356, 0o20632, 2.857, .525)]:
        assert octal_tau / 16384 * 2048 / 100 == pytest.approx(tau, abs=1e-3)
        assert octal_q / 16384 == pytest.approx(q, abs=1e-4)


def test_one_period_delay_unstable_above_k_3_5():
    assert _spectral_radius(5.0, 0.4, k=3.4) < 1.0 < _spectral_radius(5.0, 0.4, k=3.6)
