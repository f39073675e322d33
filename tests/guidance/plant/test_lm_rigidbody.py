"""The LM plant with ATT_MODEL = "rigidbody": the attitude follows the jets and the trim gimbal the DAP
commands (guidance/plant/lm.py wiring of guidance/plant/rigidbody.py)."""
from __future__ import annotations

import math

import pytest

from guidance.plant.jets import channels_from_jets
from guidance.plant.lm import ATT_MODELS, LM
from guidance.plant.rigidbody import one_jet_acceleration

HOVER = {"h_m": 40.0, "vz_mps": 0.0, "vh_mps": 0.0}


def _lm(model="rigidbody", **params):
    return LM(dict(HOVER), dict(params, ATT_MODEL=model))


def test_quiet_rigid_body_flies_like_the_approximation():
    """No jets, gimbal through the CG: the attitude stays put, so translation is the approximation's."""
    a, b = _lm("rigidbody"), _lm("approximation")
    a.advance(10.0)
    b.advance(10.0)
    assert a.gim == (0.0, 0.0, 0.0) and a.w == (0.0, 0.0, 0.0)
    for k in ("h_m", "vz_mps", "vh_mps", "mass_kg"):
        assert a.state()[k] == pytest.approx(b.state()[k], abs=1e-9)


def test_plus_u_pair_gives_two_one_jet_accelerations_in_q_and_r():
    """+U = jets 5, 14 (channel 5): torque +2 F a about Q and R, i.e. 2 x 1JACCQ, 2 x 1JACCR for 1 s."""
    lm = _lm()
    lm.advance(1.0)
    ch5, _ = channels_from_jets([5, 14])
    lm.set_jet_channels(ch5=ch5)
    assert lm.jets_on() == frozenset({5, 14})
    lm.advance(2.0)
    lm.set_jet_channels(ch5=0)
    _, jq, jr = one_jet_acceleration(lm.mass)
    p, q, r = lm.body_rates()
    assert q == pytest.approx(2 * jq, rel=2e-3) and r == pytest.approx(2 * jr, rel=2e-3)
    assert abs(p) < 0.02 * q                 # only the gyroscopic coupling of the tensor


def test_jets_off_after_touchdown_and_dap_pass_is_inert():
    lm = _lm()
    lm.dap_pass()                             # the machine's DAP commands this model, not dap_pass
    lm.advance(0.5)
    assert lm.w == (0.0, 0.0, 0.0)
    lm.touchdown = {"t_s": 0.5}
    lm.set_jet_channels(ch5=0o377, ch6=0o377)
    assert lm.jets_on() == frozenset()


def test_trim_gimbal_drive_tilts_the_thrust_and_pitches_the_body():
    """Channel 12 bit 10 (+pitch bell) at 0.2 deg/s for 5 s: the gimbal reaches 1 deg and the offset
    torque -T L sin(g) makes the Q rate negative."""
    lm = _lm()
    lm.set_channel12(1 << 9)
    lm.advance(5.0)
    gq, gr = lm.trim_gimbal_deg()
    assert gq == pytest.approx(1.0, rel=1e-9) and gr == 0.0
    assert lm.w[1] < 0.0


def test_approximation_names():
    assert ATT_MODELS["rcs"] == "approximation" and ATT_MODELS["gts"] == "approximation-gts"
    assert LM(dict(HOVER)).att_model == "approximation"       # a bare LM has no DAP to fly a rigid body
    with pytest.raises(ValueError):
        LM(dict(HOVER), {"ATT_MODEL": "magic"})
    with pytest.raises(ValueError):
        LM(dict(HOVER)).set_jet_channels(ch5=1)
