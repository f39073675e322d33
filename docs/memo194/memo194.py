"""Luminary Memo 194 studies with the P64 guidance code: Fig. 4 sawtooth (before/after the fix),
configurations A/B/C, the yaw at P64 terminus, seven redesignation situations, and the plots and
results table in docs/memo194/ (a report: it reads the guidance, the guidance never reads it).
Run:  .venv/bin/python docs/memo194/memo194.py [outdir]     (default docs/memo194)
Users: docs/memo194/machine_study.py (REDES_CASES), tests/test_p64_truncation.py (truncation_error), both
loading this file by its path.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

import matplotlib                                                         # noqa: E402
from guidance.p64 import core                                             # noqa: E402
from guidance.p64.driver import Redesignation, predicted_dpsi, run_p64    # noqa: E402
from guidance.p64.erasable import P64Erasable, P64Options                 # noqa: E402
from guidance.p64.program import MEMO194_PROGRAM, load_program           # noqa: E402

__all__ = ["R_LS", "LAT", "REDES_CASES", "truncation_error", "fig4", "run_matrix", "main"]

R_LS = 1738090.0          # M194 Fig. 4 "LANDING SITE RADIUS = 1738.090"
LAT = -3.67               # Fra Mauro [spec 6.1]

REDES_CASES = {
    "1 none": [],
    "2 -4 AZ at TTF -30": [Redesignation(30.0, az=-4)],
    "3 -4 AZ at TTF -20": [Redesignation(20.0, az=-4)],
    "4 +4 AZ at TTF -30": [Redesignation(30.0, az=+4)],
    "5 +4 AZ at TTF -20": [Redesignation(20.0, az=+4)],
    "6 -4 AZ at TTF -60": [Redesignation(60.0, az=-4)],
    "7 +4 EL at TTF -30": [Redesignation(30.0, el=+4)],
}


def truncation_error(az_deg: float, fix: bool = False, quant_mode: str = "m194", radius: float = R_LS,
                     lat: float = LAT, dt_cs: float = 200.0, land_y: float = 0.0) -> tuple[float, float]:
    """One TTFINCR (the guidance code itself) on a site on the grid at (radius, land_y, 0):
    returns (applied Y step, error = applied - exact), in m."""
    st = P64Erasable(prog=load_program(MEMO194_PROGRAM), opts=P64Options(fix=fix, quant_mode=quant_mode))
    st.wm = core.lunar_rate_sm(lat, az_deg)
    st.land = np.array([radius, land_y, 0.0])
    st.land_true = st.land.copy()
    st.land_abs = radius
    st.tpipold, st.tpip = 0.0, dt_cs
    core.TTFINCR(st, -100.0)
    return float(st.site_step[1]), float(st.trunc_err[1])


def fig4(n: int = 6001, fix: bool = False):
    cosaz = np.linspace(0.0, 1.0, n)        # uniform in cos(Az), Az north of west (270..360)
    az = 360.0 - np.degrees(np.arccos(cosaz))
    err = np.array([truncation_error(a, fix=fix)[1] for a in az])
    return az, cosaz, err


def run_matrix():
    out = {}
    for cfg in ("A", "B", "C"):
        for name, rd in REDES_CASES.items():
            out[(cfg, name)] = run_p64(config=cfg, redes=[Redesignation(x.at_tgo, x.az, x.el) for x in rd])
    for name, rd in REDES_CASES.items():
        out[("fixed", name)] = run_p64(config="B", fixed_index=True,
                                       redes=[Redesignation(x.at_tgo, x.az, x.el) for x in rd])
    return out


def main(outdir: str = "docs/memo194") -> None:
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt     # after choosing the backend
    od = Path(outdir)
    od.mkdir(parents=True, exist_ok=True)
    lines = []
    # Fig. 4 before and after the fix
    az, ca, e0 = fig4()
    _, _, e1 = fig4(fix=True)
    fig, axs = plt.subplots(2, 1, figsize=(9, 7))
    for ax, lim in ((axs[0], (0.0, 1.0)), (axs[1], (0.20, 0.28))):
        ax.plot(ca, e0, "-", lw=0.7, label="Luminary178 (VSL1 after VXSC /LAND/): 1/8-m grid")
        ax.plot(ca, e1, "-", lw=0.7, label="M194 fix (2|LAND| before the multiply): 1/16-m grid")
        ax.axvline(math.cos(math.radians(283.7)), color="k", lw=0.8, ls="--")
        ax.set_xlim(*lim)
        ax.set_xlabel("cos(approach azimuth)")
        ax.set_ylabel("Y truncation error per pass (m)")
    axs[0].text(math.cos(math.radians(283.7)) + 0.01, -0.135, "Apollo 14, Az 283.7 deg")
    axs[0].set_title("M194 Fig. 4: landing-site truncation error, radius 1738.090 km, lat -3.67 deg")
    axs[1].set_title("zoom: Apollo 14 (-0.062 m; same with the fix since 0.062 < 1/16)")
    axs[0].legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(od / "fig4_sawtooth_before_after_fix.png", dpi=120)
    plt.close(fig)
    # runs
    runs = run_matrix()
    nofix = run_p64(config="B", fixed_index=True, quant_mode="none")
    fixrun = run_p64(config="B", fixed_index=True, fix=True)
    fixB = run_p64(config="B", fix=True)
    coord = run_p64(config="B", quant_mode="coordinate")
    # yaw plot A/B/C no redesignation
    fig, axs = plt.subplots(2, 1, figsize=(9, 8))
    for key, lab in ((("A", "1 none"), "A (GAINAPPR ~ 1)"), (("B", "1 none"), "B (Apollo 14)"),
                     (("C", "1 none"), "C (no final erections)"), (("fixed", "1 none"), "mistake fixed")):
        rr = runs[key]
        t = [r["t"] for r in rr.rows]
        axs[0].plot(t, [r["cduxd_deg"] for r in rr.rows], ".-", label=lab)
    axs[0].plot([r["t"] for r in nofix.rows], [r["cduxd_deg"] for r in nofix.rows], "k:",
                label="no truncation, mistake fixed")
    axs[0].set_xlabel("time from high gate (s)")
    axs[0].set_ylabel("CDUXD (deg, + = nose left)")
    axs[0].set_title("Yaw command every 2 s through P64 (held into P66)")
    axs[0].legend(fontsize=8)
    rb = runs[("B", "1 none")]
    rf = runs[("fixed", "1 none")]
    for rr, mk, lab in ((rb, "x", "rotation increment, B"), (rf, "+", "rotation increment, fixed")):
        t = [r["t"] for r in rr.rows if r["dpsi"] is not None]
        axs[1].plot(t, [1e3 * r["dpsi"] for r in rr.rows if r["dpsi"] is not None], mk, label=lab)
    t = [r["t"] for r in rb.rows if r["dpsi"] is not None]
    axs[1].plot(t, [1e3 * predicted_dpsi(r) for r in rb.rows if r["dpsi"] is not None], "s", mfc="none",
                label="prediction: (trunc err - mean vy*2s)/range")
    axs[1].plot(t, [1e3 * r["err_y"] / r["rho_h"] for r in rb.rows if r["dpsi"] is not None], "o",
                mfc="none", ms=4, label="truncation part only")
    axs[1].set_ylim(-10, 2)
    axs[1].set_xlabel("time from high gate (s)")
    axs[1].set_ylabel("guidance-frame rotation per pass (mrad)")
    axs[1].set_title("M194 Fig. 5 (lower): frame rotation increment vs prediction")
    axs[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(od / "yaw_and_frame_rotation.png", dpi=120)
    plt.close(fig)
    # redesignation grid
    fig, axs = plt.subplots(2, 4, figsize=(15, 7), sharex=True)
    for i, name in enumerate(REDES_CASES):
        a = axs.flat[i]
        for cfg in ("A", "B", "C", "fixed"):
            rr = runs[(cfg, name)]
            a.plot([r["t"] for r in rr.rows], [r["cduxd_deg"] for r in rr.rows], ".-", ms=3, label=cfg)
        a.set_title(name, fontsize=9)
        a.set_xlim(90, 140)
    axs.flat[0].legend(fontsize=8)
    axs.flat[7].axis("off")
    fig.supxlabel("time from high gate (s)")
    fig.supylabel("CDUXD (deg)")
    fig.tight_layout()
    fig.savefig(od / "yaw_redesignation_cases.png", dpi=110)
    plt.close(fig)
    # tables
    lines.append("| Az (deg) | cos Az | step (m) | error (m) | error with fix (m) |")
    lines.append("|---|---|---|---|---|")
    for a in (270.0, 275.0, 280.0, 283.7, 290.0, 300.0, 0.0, 260.0):
        s0, er0 = truncation_error(a)
        s1, er1 = truncation_error(a, fix=True)
        lines.append(f"| {a:g} | {math.cos(math.radians(a)):.4f} | {s0:.4f} | {er0:+.4f} | {er1:+.4f} |")
    lines.append("")
    lines.append(f"max |error| over the sweep: {np.max(np.abs(e0)):.4f} m before, {np.max(np.abs(e1)):.4f} m after fix")
    s_c, e_c = truncation_error(283.7, quant_mode="coordinate", land_y=-50.0)
    lines.append(f"literal coordinate truncation, LAND_y = -50 m: step {s_c:.4f} m, error {e_c:+.4f} m")
    lines.append("")
    lines.append("| config | redesignation | yaw at P64 terminus (deg) | yaw before final pass (deg) | "
                 "final-pass gain | final-pass erection | yaw minus fixed-index run (deg) | yaw minus C (deg) |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for (cfg, name), rr in runs.items():
        ref = runs[("fixed", name)].yaw_terminus_deg
        refc = runs[("C", name)].yaw_terminus_deg
        g = "-" if rr.final_gain is None else f"{rr.final_gain:.6f}"
        lines.append(f"| {cfg} | {name} | {rr.yaw_terminus_deg:+.2f} | {rr.yaw_before_final_deg:+.2f} | {g} | "
                     f"{rr.final_erected} | {rr.yaw_terminus_deg - ref:+.2f} | {rr.yaw_terminus_deg - refc:+.2f} |")
    lines.append("")
    lines.append(f"no truncation, mistake fixed: yaw at terminus {nofix.yaw_terminus_deg:+.2f} deg")
    lines.append(f"fix (1/16 m), mistake fixed: {fixrun.yaw_terminus_deg:+.2f} deg; fix with B: {fixB.yaw_terminus_deg:+.2f} deg")
    lines.append(f"coordinate truncation (literal, LAND_y<0), B: {coord.yaw_terminus_deg:+.2f} deg, step {coord.rows[5]['step_y']:.3f} m")
    lines.append("")
    lines.append("| pass t (s) | tgo (s) | range (m) | vyG (m/s) | err (m) | dpsi B (mrad) | pred (mrad) | dpsi fixed (mrad) |")
    lines.append("|---|---|---|---|---|---|---|---|")
    for rb_, rf_ in list(zip(rb.rows, rf.rows))[-8:]:
        p = predicted_dpsi(rb_)
        lines.append(f"| {rb_['t']:.0f} | {rb_['tgo']:.1f} | {rb_['rho_h']:.1f} | {rb_['vy_g']:+.3f} | "
                     f"{rb_['err_y']:+.3f} | {1e3*rb_['dpsi']:+.2f} | {1e3*p:+.2f} | {1e3*rf_['dpsi']:+.2f} |")
    (od / "tables.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main(*sys.argv[1:])
