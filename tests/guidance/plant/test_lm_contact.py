"""The LM plant's contact test (guidance/plant/lm.py ``_check_contact``): the early return far above the
surface (issue 14) changes nothing, since the foot height cannot reach the probe length there."""
from __future__ import annotations

from math import cos, radians, sin

import pytest

from guidance.plant.lm import LM


class FullCheck(LM):
    """The contact test as it was before the early return: the surface-relative state every step."""

    def _check_contact(self):
        h, vz, vh, tilt = self._surface_rel()
        st = sin(radians(tilt))
        ct = cos(radians(tilt))
        low = h - self.p["NB_HEIGHT"] * ct - self.p["PAD_RADIUS"] * st
        first = self.contact is None and low <= self.p["PROBE_LENGTH"]
        if first or low <= 0.0:
            rec = {"t_s": self.t, "vz_mps": vz, "vh_mps": vh, "tilt_deg": tilt}
            if first:
                self.contact = rec
            if low <= 0.0:
                self.touchdown = rec
                self.u = (0.0, 0.0, 0.0)


# clearance of the plant data: |NB_HEIGHT| 4.0 + |PAD_RADIUS| 4.7 + PROBE_LENGTH 1.73 + the 1-m margin
CLEARANCE_M = 4.0 + 4.7 + 1.73 + 1.0


@pytest.mark.parametrize("model", ["rigidbody", "approximation"])
@pytest.mark.parametrize("cdu_deg", [(0.0, 0.0, 0.0), (0.0, 0.0, 20.0)])
def test_contact_and_touchdown_records_are_those_of_the_full_test(model, cdu_deg):
    init = {"h_m": 30.0, "vz_mps": -3.0, "vh_mps": 0.5, "cdu_deg": cdu_deg}
    a, b = LM(dict(init), {"ATT_MODEL": model}), FullCheck(dict(init), {"ATT_MODEL": model})
    for k in range(1, 400):
        a.advance(0.05 * k)
        b.advance(0.05 * k)
    assert b.touchdown is not None and b.contact is not None
    assert a.contact == b.contact and a.touchdown == b.touchdown
    assert (a.t, a.r, a.v, a.gim) == (b.t, b.r, b.v, b.gim)


def test_surface_state_is_not_computed_above_the_clearance(monkeypatch):
    lm = LM({"h_m": CLEARANCE_M + 0.01, "vz_mps": 0.0, "vh_mps": 0.0})
    calls = []
    monkeypatch.setattr(lm, "_surface_rel", lambda: calls.append(lm.t) or LM._surface_rel(lm))
    lm._check_contact()
    assert calls == []
    lm.r = (lm.rm + CLEARANCE_M - 0.01, 0.0, 0.0)
    lm._check_contact()
    assert calls == [0.0] and lm.contact is None
