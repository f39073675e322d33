"""`tloss study memo143`: Luminary Memo 143's experiment on the machine, with the rigid-body plant and the
LM131R1 DAP (tasks/dap.py, guidance/dap/).

Automatic P66 starts at 40 m over the site with a horizontal (downrange) velocity error of 0.3 m/s while the
crew holds the vertical thrust with the throttle in manual: at hover (thrust = m g, k = 1), at the soft
throttle stop (F_STOP, 43.45 kN, k ~ 3.6 at 7.4 t) and at maximum thrust (F_NOM, 46.7 kN, k ~ 3.9: the
throttle pushed through the soft stop; the plant's manual-thrust clamp is raised to F_NOM for that case,
estimated: the memo does not say how its maximum thrust was commanded).  The LM then accelerates upward
with k = a_T / g > 1, which raises the gain of the horizontal loop (P66 assumes the vertical thrust
acceleration equals g).

The attitude oscillation is measured from the trace alone: the inner-gimbal angle CDUY (pitch in the
downrange plane at this attitude) as each DAP pass sampled it (the dap_pass records' cdu).  Zero crossings
of CDUY minus its mean over the run give half periods; the period is the sum of two successive half
periods (mean of the first four), the growth per cycle the geometric mean of the ratios of same-sign peaks
one period apart (first four), minus 1.  The same method as guidance/memo143.py (ideal timing, approximate
plant) uses on the downrange velocity.
"""
from __future__ import annotations

from executive.trace import Trace

from . import runner

__all__ = ["CASES", "run_case", "study", "oscillation_of"]

CASES = ("hover", "soft-stop", "max-thrust")
DURATION_S = 100.0
VH0_MPS = 0.3
LUNAR_G = 1.623          # m/s^2 at the site (MU_MOON / R_MOON^2, guidance/plant/data/plant.toml)
_CDU_DEG = 180.0 / 16384.0


def _thrust(case: str, lm) -> float:
    if case == "hover":
        return lm.mass_kg * LUNAR_G
    if case == "soft-stop":
        return lm.f_stop
    if case == "max-thrust":
        return lm.nominal_thrust_N
    raise ValueError(f"unknown case {case!r}; one of {', '.join(CASES)}")


def oscillation_of(times, values) -> dict:
    """Period (s) and growth per cycle (fraction) of an oscillation sampled at (times, values)."""
    if not values:
        return {"period_s": None, "growth_per_cycle": None, "half_periods": 0}
    mean = sum(values) / len(values)
    v = [x - mean for x in values]
    zc = []
    for i in range(1, len(v)):
        if (v[i - 1] > 0) != (v[i] > 0):
            zc.append(times[i - 1] + (times[i] - times[i - 1]) * v[i - 1] / (v[i - 1] - v[i]))
    halfs = [b - a for a, b in zip(zc, zc[1:])]
    peaks = []
    for a, b in zip(zc, zc[1:]):
        seg = [abs(v[i]) for i in range(len(times)) if a <= times[i] < b]
        peaks.append(max(seg) if seg else 0.0)
    periods = [halfs[i] + halfs[i + 1] for i in range(len(halfs) - 1)]
    ratios = [peaks[i + 2] / peaks[i] for i in range(len(peaks) - 2) if peaks[i] > 1e-9]
    period = sum(periods[:4]) / len(periods[:4]) if periods else None
    growth = None
    if ratios:
        gm = 1.0
        for x in ratios[:4]:
            gm *= x
        growth = gm ** (1.0 / len(ratios[:4])) - 1.0
    return {"period_s": period, "growth_per_cycle": growth, "half_periods": len(halfs)}


def run_case(case: str, duration_s: float = DURATION_S, seed: int = 1) -> dict:
    """One case on the machine: {case, thrust_n, k, period_s, growth_pct_per_cycle} plus the series
    (times_s, pitch_deg) for a plot."""
    if case not in CASES:
        raise ValueError(f"unknown case {case!r}; one of {', '.join(CASES)}")
    raw_overrides = {"duration_s": duration_s, "lrbypass": True}
    cfg = runner.build_config("apollo13-p66", seed=seed, **raw_overrides)
    cfg["initial"] = {"h_m": 40.0, "vz_mps": 0.0, "vh_mps": VH0_MPS}
    cfg["options"]["attitude"] = "rigidbody"
    cfg["crew"] = []
    cfg["after_touchdown_s"] = 0.0
    trace = Trace(detail=False)
    r = runner.Run(cfg, trace)
    lm = r.lm
    thrust = _thrust(case, lm)
    if case == "max-thrust":
        lm.f_stop = lm.nominal_thrust_N           # the TTCA pushed through the soft stop (module doc)
    crew = lm.crew
    crew["auto_throttle"] = False
    crew["manual_thrust_N"] = thrust
    k = thrust / (lm.mass_kg * LUNAR_G)
    r.execute()
    t, pitch = [], []
    for tick, kind, _name, data in trace.records:
        if kind == "dap_pass":
            c = data[5][1]
            t.append(tick / 1_024_000)
            pitch.append(((c + 16384) % 32768 - 16384) * _CDU_DEG)
    osc = oscillation_of(t, pitch)
    g = osc["growth_per_cycle"]
    return {"case": case, "thrust_n": thrust, "k": k, "period_s": osc["period_s"],
            "growth_pct_per_cycle": None if g is None else 100.0 * g,
            "times_s": t, "pitch_deg": pitch}


def study(duration_s: float = DURATION_S) -> dict:
    """The three cases: {"cases": [...]} (without the series)."""
    out = []
    for case in CASES:
        r = run_case(case, duration_s)
        out.append({k: r[k] for k in ("case", "thrust_n", "k", "period_s", "growth_pct_per_cycle")})
    return {"cases": out}


def plot(results: list, path) -> list:
    """CDUY against time for each case (matplotlib, Agg), to ``path`` (tloss.plot.targets naming)."""
    from .plot import save_figure, targets

    all_targets = targets(path)
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    with matplotlib.rc_context({"svg.hashsalt": "lgc-tloss", "font.size": 9}):
        fig, ax = plt.subplots(figsize=(8, 4.5), dpi=100)
        for r in results:
            ax.plot(r["times_s"], r["pitch_deg"], label=f"{r['case']} (k = {r['k']:.2f})", linewidth=0.9)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("CDUY, inner gimbal (deg)")
        ax.set_title("Memo 143 on the machine: automatic P66, thrust held, 0.3 m/s downrange error")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        try:
            return save_figure(fig, all_targets)
        finally:
            plt.close(fig)
