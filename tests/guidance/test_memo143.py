"""Memo 143 high-throttle behaviour of the horizontal channel (guidance/memo143.py).

What this model gives (ideal timing, LM131R1, 7400 kg, 0.3 m/s initial downrange error):
  hover throttle (12 kN, k = 1):    no zero crossing -> well damped (dead beat), as Memo 143 says.
  default DAP (alpha = 2 x 1JACC):  full thrust (43.45 kN, k = 3.6) oscillates with period ~9.5-10 s but
                                    DECAYS (~ -45 %/cycle): the law plus a well-tracking DAP stays stable
                                    (guidance_math.md Errata 9).
  slow attitude (alpha = 0.5-0.6 x 1JACC, ~1.1-1.4 deg/s^2): full thrust oscillates with period ~10-12 s and
                                    GROWS (+20 % .. +300 %/cycle) until AHZLIM / the tilt bounds it, while
                                    60 % thrust still decays: Memo 143's 12-14 s divergence needs the slower
                                    attitude response of the real DAP.
"""
import pytest

from guidance.memo143 import oscillation


def test_hover_throttle_is_well_damped():
    o = oscillation(12000.0)
    assert o["n_crossings"] == 0


def test_full_thrust_default_dap_oscillates_near_10s_and_decays():
    o = oscillation(43450.0)
    assert o["k_start"] > 3.5
    assert 8.5 < o["period_s"] < 11.5
    assert o["growth_per_cycle"] < 0.0


def test_full_thrust_slow_attitude_diverges_with_memo143_like_period():
    o = oscillation(43450.0, plant_params={"JET_ACCEL_FACTOR": 0.5})
    assert 10.0 < o["period_s"] < 13.5
    assert o["growth_per_cycle"] > 0.2
    lo = oscillation(28000.0, plant_params={"JET_ACCEL_FACTOR": 0.5})
    assert lo["growth_per_cycle"] < 0.0
