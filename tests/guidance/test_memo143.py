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

Trim-gimbal attitude model (ATT_MODEL = "gts": Q,R on the 0.2 deg/s DPS gimbal, third-order GTS law with
K = 0.3 ACCDOT, RCS only outside DB + FLAT = 1.1 deg; otherwise default parameters):
  k    rcs (default)             gts
  1.0  no crossing (dead beat)   decays to a ~0.02 m/s residual limit cycle (-31 %/cycle, ~10 s)
  2.3  10.9 s, -93 %/cycle       9.9 s, ~+3 %/cycle: a sustained ~0.25 m/s limit cycle (tilt <= 4 deg)
  2.9  10.4 s, -81 %/cycle       9.8 s, ~+3 %/cycle: a sustained ~0.4 m/s limit cycle (tilt <= 10 deg)
  3.6  9.6 s,  -51 %/cycle       9.3 s, +52 %/cycle: divergent until the tilt (34 deg) bounds it
So gts reproduces the memo's qualitative split (divergent at maximum thrust, damped at hover) but NOT its
12-14 s period: the attitude lag stays small because the RCS takes over once the error passes 1.1 deg, so
the period stays at the guidance law's ~9-10 s, and at k = 2.3-2.9 it gives a neutral limit cycle rather
than +20 %/cycle.  The period is set by the RCS band: with GTS_RCS_DEADBAND = 3 deg (RCS a rare backup)
k = 3.6 gives ~13 s and strong growth (+175 %/cycle), k = 2.9 ~11.4 s (+60 %), but hover then shows a slow
~18 s low-amplitude wander.  The unmodelled pieces (TJETLAW's real FIREDB/COASTDB zones, the AOS estimator,
ALLOWGTS) decide where between these the flown DAP sat.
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


def test_att_model_argument_is_the_params_override():
    a = oscillation(43450.0, att_model="gts")
    b = oscillation(43450.0, plant_params={"ATT_MODEL": "gts"})
    assert a == b
    assert oscillation(43450.0, att_model="rcs") == oscillation(43450.0)


def test_gts_hover_is_damped():
    o = oscillation(12000.0, att_model="gts")
    assert o["growth_per_cycle"] < 0.0
    assert max(o["peaks"]) < 0.05          # 0.3 m/s initial error -> <= ~0.02 m/s residual limit cycle
    assert o["max_tilt_deg"] < 4.0


@pytest.mark.parametrize("thrust_N, amp_lo, amp_hi", [(27600.0, 0.15, 0.4), (34800.0, 0.25, 0.6)])
def test_gts_mid_throttle_is_a_neutral_limit_cycle_near_10s(thrust_N, amp_lo, amp_hi):
    o = oscillation(thrust_N, att_model="gts")
    assert 9.0 < o["period_s"] < 11.0           # not the memo's ~14 s at the soft stop
    assert abs(o["growth_per_cycle"]) < 0.15     # neither decaying nor the memo's +20 %/cycle
    late = o["peaks"][4:12]
    assert amp_lo < min(late) and max(late) < amp_hi


def test_gts_full_thrust_diverges_but_with_the_laws_period_not_memo143s():
    o = oscillation(43450.0, att_model="gts")
    assert o["k_start"] > 3.5
    assert o["growth_per_cycle"] > 0.2           # divergent, as Memo 143 (+30 %/cycle)
    assert 8.5 < o["period_s"] < 10.5            # ... but ~9.3 s, not ~12 s
    assert o["max_tilt_deg"] > 20.0


def test_gts_wide_rcs_band_gives_memo143_like_period_at_full_thrust():
    pp = {"GTS_RCS_DEADBAND": 3.0}
    o = oscillation(43450.0, plant_params=pp, att_model="gts")
    assert 12.0 < o["period_s"] < 14.5
    assert o["growth_per_cycle"] > 0.5
    mid = oscillation(34800.0, plant_params=pp, att_model="gts")
    assert 10.5 < mid["period_s"] < 12.5 and mid["growth_per_cycle"] > 0.2
