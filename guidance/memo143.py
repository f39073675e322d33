"""Memo 143 high-throttle study: the P66 horizontal channel with the thrust held high (abort-like case).

Luminary Memo 143 reports that with the throttle above ~60 % the horizontal channels oscillate divergently
(about 14 s and +20 %/cycle at the soft throttle stop, about 12 s and +30 %/cycle at maximum thrust), while
at hover throttle the response is "essentially dead beat".  ``oscillation(thrust_N, ...)`` flies P66 auto
with the ideal-timing driver, the throttle in manual at ``thrust_N`` (so the LM accelerates upward with
k = a_T/g > 1, which raises the horizontal loop gain: guidance assumes vertical thrust acceleration = g),
starting with a small downrange velocity error, and measures the downrange-velocity oscillation:
period (s) from successive zero crossings and growth per cycle from successive same-sign peaks.
``att_model`` ("rcs" default, or "gts") selects the plant's pitch/roll attitude model (guidance/plant/lm.py):
"gts" flies Q and R on the DPS trim gimbal with RCS only outside GTS_RCS_DEADBAND.
"""
from __future__ import annotations

from .ideal import run_p66


def oscillation(thrust_N: float, vh0: float = 0.3, t_max: float = 100.0, plant_params: dict | None = None,
                pad=None, att_model: str | None = None) -> dict:
    """Returns dict(periods=[...], peaks=[...], period_s=mean, growth_per_cycle=geometric mean ratio - 1,
    k_start=a_T/g at the start, max_tilt_deg).  att_model overrides plant_params' ATT_MODEL when given."""
    if att_model is not None:
        plant_params = dict(plant_params or {}, ATT_MODEL=att_model)
    r = run_p66({"h_m": 40.0, "vz_mps": 0.0, "vh_mps": vh0}, pad=pad,
                crew_events=[(0.0, "auto_throttle", False), (0.0, "manual_thrust_N", thrust_N)],
                t_max=t_max, plant_params=plant_params)
    tr = r.trace
    t, v = tr["t"], tr["vdown"]
    zc = []
    for i in range(1, len(v)):
        if (v[i - 1] > 0) != (v[i] > 0):
            zc.append(t[i - 1] + (t[i] - t[i - 1]) * v[i - 1] / (v[i - 1] - v[i]))
    halfs = [b - a for a, b in zip(zc, zc[1:])]
    peaks = []
    for a, b in zip(zc, zc[1:]):
        seg = [abs(v[i]) for i in range(len(t)) if a <= t[i] < b]
        peaks.append(max(seg) if seg else 0.0)
    periods = [halfs[i] + halfs[i + 1] for i in range(len(halfs) - 1)]
    ratios = [peaks[i + 2] / peaks[i] for i in range(len(peaks) - 2) if peaks[i] > 1e-3]
    g = 1.62
    m0 = r.lm.default_mass_kg
    out = {"periods": periods, "peaks": peaks, "max_tilt_deg": max(tr["tilt"]) if tr["tilt"] else 0.0,
           "k_start": thrust_N / m0 / g, "n_crossings": len(zc)}
    out["period_s"] = sum(periods[:4]) / len(periods[:4]) if periods else None
    if ratios:
        gm = 1.0
        for x in ratios[:4]:
            gm *= x
        out["growth_per_cycle"] = gm ** (1.0 / len(ratios[:4])) - 1.0
    else:
        out["growth_per_cycle"] = None
    return out
