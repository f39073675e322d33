"""Closed loop with ideal timing (guidance/ideal.py) on the plant."""
import pytest

from guidance.ideal import run_p66

INIT = {"h_m": 40.0, "vz_mps": -1.3, "vh_mps": 1.0}


def _settled(tr, t_from):
    return [i for i, t in enumerate(tr["t"]) if t >= t_from]


def test_auto_p66_lands_nulling_horizontal_velocity_and_holding_the_rate():
    r = run_p66(INIT)
    td = r.touchdown
    assert td is not None and r.alarms == []
    assert td["vh_mps"] < 0.3
    assert abs(td["tilt_deg"]) < 2.0
    tr = r.trace
    idx = _settled(tr, 6.0)
    err = max(abs(tr["vz"][i] - tr["vdgvert"][i]) for i in idx)
    assert err < 0.15                      # commanded descent rate held within 0.15 m/s
    assert td["vz_mps"] == pytest.approx(tr["vdgvert"][-1], abs=0.15)
    # the rate is held, so the LM comes down at |VDGVERT| all the way: the probes touch when the
    # navigation base, 40 m up at t = 0, is NB_HEIGHT + PROBE_LENGTH above the surface, the footpads
    # when it is NB_HEIGHT above (plant.toml); 0.4 s allows for the first seconds' settling and the
    # small tilt (the pads' lowest point is a little below the plane under the navigation base)
    rate = abs(tr["vdgvert"][-1])
    p = r.lm.p
    assert td["t_s"] == pytest.approx((INIT["h_m"] - p["NB_HEIGHT"]) / rate, abs=0.4)
    assert r.contact["t_s"] == pytest.approx((INIT["h_m"] - p["NB_HEIGHT"] - p["PROBE_LENGTH"]) / rate, abs=0.4)
    assert td["t_s"] - r.contact["t_s"] == pytest.approx(p["PROBE_LENGTH"] / rate, abs=0.15)


def test_rod_clicks_change_the_rate_by_one_foot_per_second_each():
    base = run_p66(dict(INIT, h_m=60.0))
    up = run_p66(dict(INIT, h_m=60.0), rod_clicks=[(9.0, +1)])
    dn = run_p66(dict(INIT, h_m=60.0), rod_clicks=[(9.0, -1), (9.1, -1)])
    def rate_at(r, t):
        tr = r.trace
        i = min(range(len(tr["t"])), key=lambda k: abs(tr["t"][k] - t))
        return tr["vz"][i], tr["vdgvert"][i]
    vb, cb = rate_at(base, 20.0)
    vu, cu = rate_at(up, 20.0)
    vd, cd = rate_at(dn, 20.0)
    assert cu - cb == pytest.approx(0.3048, abs=1e-3) and cd - cb == pytest.approx(-0.6096, abs=1e-3)
    assert vu - vb == pytest.approx(0.3048, abs=0.06)
    assert vd - vb == pytest.approx(-0.6096, abs=0.06)


def test_manual_throttle_then_auto_keeps_the_current_rate():
    r = run_p66(dict(INIT, h_m=60.0), crew_events=[(8.0, "auto_throttle", False), (8.0, "manual_thrust_N", 12500.0),
                                                    (16.0, "auto_throttle", True)])
    tr = r.trace
    i = min(range(len(tr["t"])), key=lambda k: abs(tr["t"][k] - 15.5))
    j = min(range(len(tr["t"])), key=lambda k: abs(tr["t"][k] - 22.0))
    for k in range(len(tr["t"])):
        # manual: VDGVERT := HDOTDISP (RODCOMP p.811), whose last writer before the ROD-job pass (t0 + 1.4 s)
        # was the previous RODCOMP (before the SERVICER pass it is MUNRVG: two writers)
        if 9.0 < tr["t"][k] < 16.0 and tr["t"][k] % 2.0 > 1.0:
            assert tr["vdgvert"][k] == tr["hdotdisp"][k - 1]
    assert tr["vdgvert"][j] == pytest.approx(tr["vdgvert"][i], abs=0.2)
    assert r.touchdown is not None and r.touchdown["vz_mps"] > -1.5


def test_luminary131_rod_only_descends_at_the_commanded_rate():
    r = run_p66(INIT, revision="LUMINARY131")
    assert r.touchdown is not None
    assert r.touchdown["vz_mps"] == pytest.approx(-1.3, abs=0.15)
    assert r.touchdown["vh_mps"] > 0.8          # no horizontal channel: the 1 m/s stays
