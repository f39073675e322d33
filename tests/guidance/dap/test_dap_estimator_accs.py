"""The rate / offset-acceleration estimator (KALMAN_FILTER, P-AXIS BACKP/WORKTIME) and 1/ACCS + 1/ACCONT
(AOSTASK_AND_AOSJOB), hand-worked."""
from math import pi

import pytest

from guidance.dap.accs import coupling, jet_accelerations, one_over_accs
from guidance.dap.constants import C
from guidance.dap.estimator import TRAP_LIMIT_RADPS, estimate, rateloop
from guidance.dap.state import fresh_start, rad_to_cdu

IDENTITY_M = (0.0, 1.0, 0.0, 0.0, 1.0)              # OG = MG = 0: P = dX, Q = dY, R = dZ


def _state():
    s = fresh_start()
    s.driftbit = False
    one_over_accs(s, 7400.0, 11000.0, useqrjts=True)
    s.cdu_old = [0, 0, 0]
    return s


def test_rateloop_credits_short_and_long_jet_times():
    s = fresh_start()
    s.tj = [100, -300, 161]                         # P short, U long, V short (161 is credited whole)
    s.no_jets = [2, 1, 2]
    credits, path = rateloop(s)
    assert credits[0] == pytest.approx(100 * 11 / 16384 * 2)      # "10.24 PLUS": 11/16384 jet-s per count
    assert credits[1] == pytest.approx(-0.1 * 1)                  # 0.1 jet-s, TJ keeps -140 for next pass
    assert credits[2] == pytest.approx(161 * 11 / 16384 * 2)
    assert s.tj == [0, -140, 0]
    assert path == ["RATELOOP", "RATELOOP_SHORT_TJ", "RATELOOP_LONG_TJ", "RATELOOP_SHORT_TJ"]


def test_trap_dead_zone_holds_a_rate_error_until_0_14_deg():
    """A steady 0.1 deg/s the estimator does not know: the accumulated angle error passes 512 LSB at pi/4
    (0.1406 deg) after 15 passes (1.5 s), then the trap corrects OMEGA by the mean residual."""
    s = _state()
    rate = 0.1 * pi / 180
    assert TRAP_LIMIT_RADPS == pytest.approx(512 * pi / 4 / 16384)
    first_trap = None
    for k in range(1, 40):
        s.sample = [rad_to_cdu(rate * 0.1 * k), 0, 0]
        r = estimate(s, IDENTITY_M)
        if r.traps[0] and first_trap is None:
            first_trap = k
    assert first_trap is not None and 13 <= first_trap <= 16      # CDU quantisation: 0.011 deg counts
    assert s.omega[0] == pytest.approx(rate, rel=0.15)


def test_aos_estimate_converges_on_a_known_offset_acceleration():
    """Constant pitch offset acceleration, no jets, no gimbal drive: AOSQ rises toward it from below
    (gain 1/((N + KAOS) 0.1 s), KAOS = 60) and is within 2.5 % after 40 s, 1 % after 60 s."""
    s = _state()
    alpha = 0.002
    history = []
    for k in range(1, 601):
        t = 0.1 * k
        s.sample = [0, rad_to_cdu(0.5 * alpha * t * t), 0]
        estimate(s, IDENTITY_M)
        history.append(s.aos[0])
    assert 0.0 < history[49] < alpha                 # 5 s: on its way, from below
    assert abs(history[399] - alpha) < 0.025 * alpha
    assert abs(history[599] - alpha) < 0.01 * alpha
    assert s.aos[1] == 0.0                           # no R offset seen
    assert s.omega[1] == pytest.approx(alpha * 60.0, rel=0.01)


def test_worktime_propagates_aos_by_the_gimbal_jerk_and_driftbit_zeroes_it():
    s = _state()
    s.accdot_signed = [-0.003, 0.0]
    s.sample = [0, 0, 0]
    estimate(s, IDENTITY_M)
    assert s.aos[0] == pytest.approx(-0.003 * 26 / 256)           # CALLCODE oct 32 = 0.1016 s
    assert s.aosterm[0] == pytest.approx(s.aos[0] * 0.1)
    s.driftbit = True
    r = estimate(s, IDENTITY_M)
    assert s.aos == [0.0, 0.0] and "AOS_ZERO_DRIFT" in r.path


def test_one_jet_accelerations_match_the_spec_table():
    """dap.md 14.2 at 7,000 kg: one-jet alpha 2.45, 2.59, 2.11 deg/s^2 (P, Q, R)."""
    (jp, jq, jr), l_ft = jet_accelerations(7000.0)
    assert [round(x * 180 / pi, 2) for x in (jp, jq, jr)] == [2.45, 2.59, 2.11]
    assert l_ft == pytest.approx(5.27, abs=0.01)
    coeffq, coeffr, jaccu = coupling(jq, jr)         # 1JACCQ > 1JACCR: eps = 1 - R/Q
    eps = 1 - jr / jq
    assert coeffr == pytest.approx(0.70711 * (1 + eps / 2)) and coeffq == pytest.approx(-coeffr * (1 - eps))
    assert jaccu == pytest.approx(-coeffq * jq + coeffr * jr)


def test_one_over_accs_clamps_mass_and_computes_accdot():
    s = fresh_start()
    r = one_over_accs(s, 20000.0, 40000.0)
    assert r.mass_clamped and r.lemmass_kg == 15300.0               # HIDESCNT
    r = one_over_accs(s, 1000.0, 4000.0)
    assert r.lemmass_kg == C.HIASCENT_KG + C.LODESCNT_KG
    r = one_over_accs(s, 7400.0, 11000.0)
    b = s.block
    thrust_lbf = (100 * 11000.0 / 7400.0) * 7400.0 / 446.0         # ABDELV MASS / GFACTM
    assert b.accdot[0] == pytest.approx(thrust_lbf * b.l_pvt_cg_ft * b.jacc[1] / 157584.0)
    assert b.k == pytest.approx((0.3 * b.accdot[0], 0.3 * b.accdot[1]))
    assert s.accsokay and r.segments == ("ONE_OVER_ACCS", "ONE_OVER_ACCS_DOWNGTS")   # DAP not running


def _uv_laws(aos_q, aos_r, allowgts=0, db_phase=0.3 * pi / 180):
    s = fresh_start()
    s.driftbit = False
    s.db = db_phase
    s.aos = [aos_q, aos_r]
    s.allowgts = allowgts
    s.t5adr = "PAXIS"
    s.ingts = 1                                       # GTS "in control": no TIMEGMBL, ALLOWGTS kept
    one_over_accs(s, 7400.0, 11000.0, useqrjts=False)
    return s


def test_one_over_accont_deadbands_without_gts():
    db = 0.3 * pi / 180
    s = _uv_laws(0.0, 0.0)
    u = s.block.u
    assert s.block.flat == 0.0 and u.firedb == (db, db) and u.coastdb == (db, db) and u.axisdist == (0, 0)
    # aided/opposed accelerations with no AOS: 2 jets and 1 jet of 1JACCU, coast AMIN
    assert u.inv_anet[2] == pytest.approx(1 / (2 * s.block.jaccu)) and u.inv_anet[0] == pytest.approx(1 / s.block.jaccu)
    # 0.0017 < |AOSU| < AMIN, positive (pure R offset gives AOSU = AOSV = COEFFR AOSR)
    s = _uv_laws(0.0, 0.01 / s.block.coeffr)
    u = s.block.u
    assert s.block.aos_uv[0] == pytest.approx(0.01)
    assert u.coastdb == pytest.approx((db, db / 2)) and u.axisdist == pytest.approx((db / 2, 0.0))
    # |AOSU| >= AMIN: FIREDB (1 - 16a/pi) DB, 2 DB; COASTDB: 2 DB (ADS leaves 2 DB in A; the comment and
    # dap.md 11.3 say DB), -0.75 DB; AXISDIST FIREDB[0] + 0.75 DB, 0
    a = 0.05
    s = _uv_laws(0.0, a / s.block.coeffr)
    u = s.block.u
    assert u.firedb == pytest.approx(((1 - 16 * a / pi) * db, 2 * db))
    assert u.coastdb == pytest.approx((2 * db, -0.75 * db))
    assert u.axisdist == pytest.approx(((1 - 16 * a / pi) * db + 0.75 * db, 0.0))
    assert u.inv_acoast == pytest.approx((1 / C.AMIN_RADPS2, 1 / (1.125 * a)))
    assert u.inv_anet[3] == pytest.approx(1 / (2 * s.block.jaccu + a))           # aided, positive jets
    assert u.inv_anet[2] == pytest.approx(1 / (2 * s.block.jaccu - a))           # opposed


def test_one_over_accont_with_gts_allowed_uses_flat():
    db = 0.3 * pi / 180
    s = _uv_laws(0.0, 0.05, allowgts=1)
    b = s.block
    assert b.flat == pytest.approx(0.8 * pi / 180, rel=1e-3) and b.zone3lim == 0.0
    for axis in (b.p, b.u, b.v):
        assert axis.firedb == (db, db) and axis.coastdb == pytest.approx((db + b.flat,) * 2)
        assert axis.axisdist == (0.0, 0.0)
