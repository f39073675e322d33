"""THROTTLE+3: pulses, FWEIGHT, LOWCRIT/HIGHCRIT hysteresis and the maximum-thrust stop."""
import pytest

from guidance.erasable import Erasable
from guidance.padload import load_pad
from guidance.throttle import throttle, massmult

PAD = load_pad("LM131R1")
K = 0.0797959872


def _e(afc):
    e = Erasable()
    e.MASS = 7400.0
    e.AFC = afc
    e.TTHROT = 0
    e.THISTPIP = 10000 - 5
    return e


def test_massmult_12p532_newton_per_pulse():
    assert massmult(PAD, 1.6, 7400.0) == pytest.approx(1.6 * 7400 / 12.532, rel=1e-4)
    assert massmult(PAD, 1000.0, 7400.0) == 16383


def test_normal_throttling_and_fweight():
    e = _e(1.7)
    pulses, fc = throttle(e, PAD, 10000, 1.6)
    fc_p, fp_p = 1.7 * 7400 * K, 1.6 * 7400 * K          # 1003.83, 944.79
    assert pulses == int(fc_p - fp_p) == 59
    assert fc == pytest.approx(int(fc_p) / K)
    assert e.TTHROT == 10000 & 0o37777 and e.FCOLD == int(fc_p)
    # FWEIGHT = PIF (t - THISTPIP + THROTLAG)/1 s + PIF|PIF|/(2 * 1 s * FRATE) = 59*25/100 + int(3481/6400)
    assert e.FWEIGHT == pytest.approx(59 * 25 / 100.0 + 0)


def test_fweight_used_only_within_3_s():
    e = _e(1.7)
    e.FWEIGHT, e.TTHROT = 20.0, 10000 - 299
    p1, _ = throttle(e, PAD, 10000, 1.6)
    e = _e(1.7)
    e.FWEIGHT, e.TTHROT = 20.0, 10000 - 300
    p2, _ = throttle(e, PAD, 10000, 1.6)
    assert p1 == p2 - 20


def test_throttle_up_to_the_stop():
    a = 2400.0 / (7400 * K)        # FC = 2400 > HIGHCRIT 2348 from the throttleable region
    e = _e(a)
    pulses, _ = throttle(e, PAD, 10000, 1.6)
    fp = 1.6 * 7400 * K
    assert pulses == int(3467 - fp) + 4096 and e.FCOLD == 3467


def test_stay_at_stop_inside_the_hysteresis_band():
    e = _e(2200.0 / (7400 * K))    # LOWCRIT 2124 < FC 2200, FCOLD at the stop
    e.FCOLD = 3467.0
    pulses, _ = throttle(e, PAD, 10000, 5.8)
    assert pulses == 4096 and e.PIF == 0


def test_return_below_lowcrit_uses_fmaxodd():
    e = _e(2000.0 / (7400 * K))
    e.FCOLD = 3467.0
    fp = 5.8 * 7400 * K
    pulses, _ = throttle(e, PAD, 10000, 5.8)
    assert pulses == int(2000.0 - fp) + int(fp - 3841)      # = FC - FMAXODD (+- truncation)
    assert abs(pulses - (2000 - 3841)) <= 1


def test_hysteresis_fc_between_crit_from_below_is_normal():
    e = _e(2200.0 / (7400 * K))    # below HIGHCRIT from the throttleable region: normal throttling
    pulses, _ = throttle(e, PAD, 10000, 1.6)
    assert pulses == int(2200.0 - 1.6 * 7400 * K) and e.PIFPSET == 0
