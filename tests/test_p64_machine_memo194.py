"""Memo 194 on the machine (jobs/p64.py, summary p64.yaw from the p64_yaw trace records): the qualitative
results of the standalone study (docs/memo194/results.md) hold when the yaw is computed by the SERVICER
job on the Executive with the real FINDCDUW, the DAP and the plant.  docs/memo194/machine_study.py makes
the runs and the table (machine_results.md).

Tolerances:
- B bias "about 2 deg" (M194): 1.5..3.0 deg.  Over seeds 1-5 at TLOSS 0 the machine gives 2.11..2.48 deg
  and TLOSS 10/20 % gives 2.43/2.37 (machine_results.md): the plant's seeded noise moves the final-pass
  yaw by about +-0.2 deg, the bounds leave twice that on each side.
- Machine vs standalone without redesignation: within 0.3 deg (observed 0.02..0.05 for seed 1; the
  seed spread above is +-0.2).
- With the truncation off (quant_mode 'none') the yaw is below 0.5 deg (observed 0.08..0.27): the bias
  is the truncation, as M194 says; the rest is the GAINAPPR mistake's final pass and the DAP.
- C: no erection on the final pass, so the final-pass frame rotation is exactly 0 (not a tolerance).
- A worst: the final-pass frame rotation |dpsi| of A exceeds B's in every redesignation case
  (observed ratio 1.5..9.6), and A, B share the trajectory up to the final pass (identical yaw before it).

These runs (machine_study.scenario_text, and the sweep below) select options.attitude = "approximation",
the attitude model and fixed-cost DAP stand-in the study was made with.  With the LM131R1 DAP on the rigid
body (the default since issue 11) the yaw at P64 terminus moves (seed 1, TLOSS 0, no redesignation): final
yaw A -2.06, B +0.19, C +1.66 deg (approximation +2.53, +2.32, +1.64), final-pass frame rotation A +64.9,
B +23.5, C 0 mrad (approximation -11.2, -7.4, 0), CDUXD before the final pass +1.18 deg (approximation
+2.07): the B bias of "about 2 deg" is not reproduced, |dpsi| A > B > C = 0 still holds.  apollo14-p64
with the default DAP at 20 % TLOSS runs out of VAC areas (31201, 14 restarts) and does not land.
"""
from __future__ import annotations

import csv
import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("machine_study", ROOT / "docs/memo194/machine_study.py")
ms = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ms)


@pytest.fixture(scope="module")
def nominal():
    return {c: ms.machine_run(c) for c in ms.CONFIGS}


def test_b_bias_of_order_two_degrees_from_the_truncation(nominal):
    y = nominal["B"]["summary"]["p64"]["yaw"]
    assert 1.5 < y["final_deg"] < 3.0
    alone = ms.standalone_run("B")
    assert abs(y["final_deg"] - alone.yaw_terminus_deg) < 0.3
    # the final pass: the DAP's CDUXD is the previous pass's command (reached within the 2 s)
    assert y["cduxd_final_deg"] == pytest.approx(y["before_final_deg"], abs=1e-6)
    # without the 1/8-m truncation the bias goes away
    off = ms.machine_run("B", p64={"quant_mode": "none"})["summary"]["p64"]["yaw"]
    assert abs(off["final_deg"]) < 0.5
    # the literal coordinate truncation (2.25-m steps, error to the right) reverses it
    coord = ms.machine_run("B", p64={"quant_mode": "coordinate"})["summary"]["p64"]["yaw"]
    assert -3.0 < coord["final_deg"] < -1.5


def test_a_worst_b_between_c_no_final_pass_rotation(nominal):
    ya, yb, yc = (nominal[c]["summary"]["p64"]["yaw"] for c in "ABC")
    ra, rb, rc = (nominal[c]["rows"] for c in "ABC")
    assert ra[-1]["gain"] == pytest.approx(1.0, abs=1e-6)
    assert rb[-1]["gain"] == pytest.approx(0.246155, abs=1e-6)
    assert rc[-1]["gain"] is None and rc[-2]["gain"] is None
    assert yc["final_dpsi_mrad"] == 0.0 and rc[-2]["dpsi_mrad"] == 0.0
    assert ya["before_final_deg"] == pytest.approx(yb["before_final_deg"], abs=1e-9)
    assert abs(ya["final_dpsi_mrad"]) > abs(yb["final_dpsi_mrad"]) > 1.0
    assert ya["final_deg"] > yb["final_deg"] > yc["final_deg"]
    for c in "ABC":
        assert abs(nominal[c]["summary"]["p64"]["yaw"]["final_deg"]
                   - ms.standalone_run(c).yaw_terminus_deg) < 0.3


@pytest.mark.parametrize("case", ["2 -4 AZ at TTF -30", "7 +4 EL at TTF -30"])
def test_redesignation_a_worst_c_no_final_rotation(case):
    r = {c: ms.machine_run(c, case) for c in ms.CONFIGS}
    y = {c: r[c]["summary"]["p64"]["yaw"] for c in ms.CONFIGS}
    assert r["B"]["clicks"]
    assert y["A"]["before_final_deg"] == pytest.approx(y["B"]["before_final_deg"], abs=1e-9)
    assert abs(y["A"]["final_dpsi_mrad"]) > abs(y["B"]["final_dpsi_mrad"])
    assert y["C"]["final_dpsi_mrad"] == 0.0
    # the spurious yaw (measured from C, M194's reference) stays within "about 5 deg"
    assert abs(y["A"]["final_deg"] - y["C"]["final_deg"]) < 6.0
    assert abs(y["B"]["final_deg"] - y["C"]["final_deg"]) < 6.0


@pytest.mark.slow
def test_all_seven_redesignations_a_worst():
    for case in ms.REDES_CASES:
        y = {c: ms.machine_run(c, case)["summary"]["p64"]["yaw"] for c in ms.CONFIGS}
        assert y["A"]["before_final_deg"] == pytest.approx(y["B"]["before_final_deg"], abs=1e-9), case
        assert abs(y["A"]["final_dpsi_mrad"]) > abs(y["B"]["final_dpsi_mrad"]), case
        assert y["C"]["final_dpsi_mrad"] == 0.0, case


@pytest.mark.slow   # over 1.5 s: CI runs it; the quick run stays under a minute
def test_sweep_rows_carry_p64_timing_handover_and_p66(tmp_path):
    # apollo14-p64 with the attitude model these bounds were measured with (options.attitude =
    # "approximation"); the default LM131R1 DAP gives other yaw and load figures (module docstring)
    scen = tmp_path / "apollo14-p64-approx.toml"
    text = (ROOT / "tloss/scenarios/apollo14-p64.toml").read_text()
    scen.write_text(text.replace("[scenario]", "[options]\nattitude = \"approximation\"\n\n[scenario]", 1))
    out = tmp_path / "sw"
    cmd = [sys.executable, "-c", "import sys; from tloss.cli import main; sys.exit(main())", "sweep",
           "--scenario", str(scen), "--tloss", "0,20", "--executor", "serial", "--out", str(out), "--json"]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, text=True)
    rows = {float(r["tloss_percent"]): r for r in csv.DictReader(open(out / "results.csv"))}
    for t, r in rows.items():
        assert r["status"] == "ok"
        assert int(r["p64.passes"]) == 69
        assert abs(float(r["p64.interval_s.mean"]) - 2.0) < 0.01
        assert 130 < float(r["p64.handover_s"]) < 150
        assert 1.5 < float(r["p64.yaw.final_deg"]) < 3.0
        assert int(r["p66.servicer_passes"]) > 5
        assert r["touchdown.outcome"] == "soft"
    # TLOSS delays the pass outputs (ready after the PIPA read) and starts the P66 omissions
    assert float(rows[20.0]["p64.ready_after_piptime_s.mean"]) > float(rows[0.0]["p64.ready_after_piptime_s.mean"]) + 0.3
    assert int(rows[0.0]["p66.omissions"]) == 0 < int(rows[20.0]["p66.omissions"])


def _checked(tloss, skip=()):
    from executive import invariants
    from executive.trace import Trace
    from tloss import runner
    from tloss.check import options_from_header
    from tloss.recording import trace_header
    cfg = runner.build_config("apollo14-p64-redesig", tloss=tloss)
    tr = Trace(detail=True)
    s = runner.run(cfg, tr)
    return invariants.check(tr.records, skip=skip, **options_from_header(trace_header(cfg, s)))


# 20 %: with the LM131R1 DAP on the branch that brought it, this run restarted (31201) at the P64->P66
# hand-over and GUIDRESTART's omission reported an old CNTTHROT of -3 where rule_01466 counted -2; on main,
# with Luminary 099's P64 hand-over changes, the run keeps every invariant (the -3 case is not reached)
@pytest.mark.parametrize("tloss", [0, 15, 20])
def test_p64_detail_trace_passes_the_invariants(tloss):
    # pool_limits has its own test below
    assert _checked(tloss, skip=("pool_limits",)) == []


def test_p64_detail_trace_pool_limits():
    assert _checked(0, skip=()) == []
