"""The plant's landing radar (guidance/plant/radar.py) by hand: beam geometry to the spherical Moon, the four
Doppler beams resolved into antenna-axis components, data-good limits, the antenna drive, determinism."""
from __future__ import annotations

import math
import random

import pytest

from guidance.plant.lm import LM, load_plant_params
from guidance.plant.radar import LandingRadar, slant_range
from guidance.vec import sm_to_nb

R = 1_737_400.0


def _params(**over):
    p = dict(load_plant_params())
    p.update(LR_ALT_SIGMA=0.0, LR_ALT_SIGMA_FRAC=0.0, LR_VEL_SIGMA=0.0, LR_POS2_DEG=[0.0, 0.0])
    p.update(over)
    return p


def test_slant_range_straight_down_and_tilted():
    """Straight down from R + h: h.  At angle t off the vertical, the sphere gives
    s = (R+h) cos t - sqrt(R^2 - (R+h)^2 sin^2 t), a little more than h / cos t; pointing up: None."""
    h, t = 1000.0, math.radians(20.0)
    r = (R + h, 0.0, 0.0)
    assert slant_range(r, (-1.0, 0.0, 0.0), R) == pytest.approx(h)
    d = (-math.cos(t), 0.0, math.sin(t))
    want = (R + h) * math.cos(t) - math.sqrt(R * R - (R + h) ** 2 * math.sin(t) ** 2)
    assert slant_range(r, d, R) == pytest.approx(want, rel=1e-9)
    assert h / math.cos(t) < want < h / math.cos(t) * 1.001
    assert slant_range(r, (1.0, 0.0, 0.0), R) is None


def test_altitude_beam_from_hbeamant():
    """Position 2 at (0, 0) deg, body = SM: the beam is unit(HBEAMANT) = (-0.9374, 0, -0.3482), 20.38 deg
    off -X toward -Z; at 100 m the slant range is 100 / cos(20.38 deg) (sphere correction < 1 mm)."""
    rad = LandingRadar(_params(), random.Random(0))
    out = rad.altitude(0.0, (R + 100.0, 0.0, 0.0), sm_to_nb((0.0, 0.0, 0.0)), R)
    cos = 0.4687018041 / 0.5
    assert out["good"] and out["range_m"] == pytest.approx(100.0 / cos, abs=1e-3)


def test_four_beams_resolve_the_surface_velocity():
    """Noise-free: each beam's Doppler is v . b; X = -(sum)/(4 cos g), Y, Z from the differences over
    4 sin g / sqrt 2: the antenna-axis components of v exactly (antenna = body = SM here)."""
    rad = LandingRadar(_params(), random.Random(0))
    v = (-1.5, 2.0, 3.0)
    nb = sm_to_nb((0.0, 0.0, 0.0))
    got = {axis: rad.velocity(0.0, axis, (R + 100.0, 0.0, 0.0), v, nb, R) for axis in (0, 1, 2)}
    assert got[2]["vel_mps"] == pytest.approx(-1.5) and got[1]["vel_mps"] == pytest.approx(2.0)
    assert got[0]["vel_mps"] == pytest.approx(3.0)
    assert all(g["good"] and len(g["doppler"]) == 4 for g in got.values())


def test_data_good_limits():
    """Altitude good only up to LR_RANGE_MAX_M of slant range; velocity bad when a Doppler exceeds
    LR_VEL_DOPPLER_MAX_MPS; no return at all while the antenna moves."""
    p = _params(LR_RANGE_MAX_M=500.0, LR_VEL_DOPPLER_MAX_MPS=10.0)
    rad = LandingRadar(p, random.Random(0))
    nb = sm_to_nb((0.0, 0.0, 0.0))
    assert rad.altitude(0.0, (R + 400.0, 0.0, 0.0), nb, R)["good"]          # 427 m slant
    assert not rad.altitude(0.0, (R + 480.0, 0.0, 0.0), nb, R)["good"]      # 512 m slant
    # 50 m/s along Z: each beam sees 50 sin(20 deg)/sqrt 2 = 12.1 m/s > 10; 30 m/s: 7.3, good
    assert rad.velocity(0.0, 0, (R + 100.0, 0.0, 0.0), (0.0, 0.0, 30.0), nb, R)["good"]
    assert not rad.velocity(0.0, 0, (R + 100.0, 0.0, 0.0), (0.0, 0.0, 50.0), nb, R)["good"]
    rad.reposition(0.0, 1)
    assert rad.discrete(1.0) is None and not rad.altitude(1.0, (R + 100.0, 0.0, 0.0), nb, R)["good"]


def test_antenna_drive_takes_lr_reposition_s():
    """LRPOS2 from position 1: neither discrete for LR_REPOSITION_S (10 s), then position 2."""
    rad = LandingRadar(_params(), random.Random(0), position=1)
    assert rad.discrete(0.0) == 1
    rad.reposition(5.0, 2)
    assert rad.discrete(14.99) is None and rad.discrete(15.0) == 2


def test_lm_radar_is_deterministic_and_noisy():
    """LM.radar draws its noise from the plant's generator: the same seed gives the same readings, another
    seed other ones (sigma 0.3 m + 1 % of the range)."""
    def readings(seed):
        lm = LM({"h_m": 40.0, "vz_mps": 0.0, "vh_mps": 0.0}, rng=random.Random(seed))
        return [lm.radar("altitude")["range_m"] for _ in range(3)] + [lm.radar("velocity", 1)["vel_mps"]]
    assert readings(3) == readings(3) != readings(4)
