"""Memo 194 Fig. 4: the 1/8-m landing-site truncation, computed by TTFINCR itself."""
import math

import numpy as np
from hypothesis import given, settings, strategies as hs

import importlib.util
from pathlib import Path

# the Memo 194 study lives with its report (docs/memo194/memo194.py), loaded by path
_spec = importlib.util.spec_from_file_location(
    "memo194", Path(__file__).resolve().parents[1] / "docs/memo194/memo194.py")
memo194 = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(memo194)
LAT, R_LS, truncation_error = memo194.LAT, memo194.R_LS, memo194.truncation_error

# Hand derivation: the site moves d_y = w R cos(lat) dt cos(Az) per pass (WM x LAND, Y component);
# D = 2.6616995e-6 * 1738090 * cos(3.67 deg) * 2 = 9.2336 m.
D = 2.6616995e-6 * R_LS * math.cos(math.radians(LAT)) * 2.0


def test_apollo14_step_is_exactly_2_125_m():
    step, err = truncation_error(283.7)
    assert step == 2.125                      # M194 Fig. 5: "precisely 2.125 m each 2 seconds"
    assert abs(err + 0.060) < 0.005           # M194: -.059 m; D cos Az = 2.1869 -> -0.0619


def test_hand_values():
    assert abs(D - 9.2336) < 1e-3
    for az, e in ((275.0, -0.055), (280.0, -0.103), (290.0, -0.033), (300.0, -0.117), (0.0, -0.109)):
        assert abs(truncation_error(az)[1] - e) < 1.5e-3, az


@settings(max_examples=60, deadline=None)
@given(hs.floats(min_value=-89.0, max_value=89.0))
def test_sawtooth_formula_and_bound(az):
    d = D * math.cos(math.radians(az))
    step, err = truncation_error(az)
    expect = -math.copysign(1, d) * ((8 * abs(d)) % 1) / 8
    assert abs(err - expect) < 1e-3 or abs(abs(err - expect) - 0.125) < 1e-3  # tooth edge
    assert -0.125 <= err <= 0.0 and (step * 8) == round(step * 8)


def test_fix_halves_the_maximum_error():
    # azimuths just below each tooth edge (d = k q - 1 mm): error ~ -(q - 1 mm)
    def az_for(d):
        return math.degrees(math.acos(d / D))
    before = [truncation_error(az_for(k / 8 - 1e-3))[1] for k in range(1, 73, 7)]
    after = [truncation_error(az_for(k / 16 - 1e-3), fix=True)[1] for k in range(1, 147, 13)]
    assert all(abs(e + 0.124) < 2e-4 for e in before)
    assert all(abs(e + 0.0615) < 2e-4 for e in after)
    az = np.linspace(0.0, 89.0, 300)
    assert max(abs(truncation_error(a, fix=True)[1]) for a in az) <= 0.0625
    # at 283.7 deg the error is the same (-0.0619 < 1/16): the fix halves the maximum only
    assert abs(truncation_error(283.7, fix=True)[1] - truncation_error(283.7)[1]) < 1e-9
    # 280 deg: 1.6034 m -> 1.5 (err -0.103) before, 1.5625 (err -0.041) after
    assert abs(truncation_error(280.0, fix=True)[1] + 0.0409) < 1e-3


def test_literal_coordinate_truncation_gives_the_opposite_sign_when_land_y_negative():
    # toward-zero truncation of the coordinate, site still left of the platform XZ plane
    step, err = truncation_error(283.7, quant_mode="coordinate", land_y=-50.0)
    assert step == 2.25 and abs(err - 0.0631) < 1e-3
    step, err = truncation_error(283.7, quant_mode="coordinate", land_y=+50.0)
    assert step == 2.125
