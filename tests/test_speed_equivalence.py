"""Speed optimisations must not change behaviour: summaries and full detail traces stay byte-identical
to the fixtures recorded before optimising (tests/fixtures/speed).

History of regenerations (each with the reason, and what was shown to stay the same):
- issue 12 (the CPU ledger): ``cpu`` records added at the end of every accounting window; the trace
  without them (``schedule_sha256``) equals the previous fixtures' ``trace_sha256`` for every case,
  and the summaries are unchanged.
- issue 12 (the CPU budget per guidance cycle): the runner closes a ledger window at every nominal
  READACCS time (2 s); again only ``cpu`` records changed: ``schedule_sha256`` and both summaries are
  the same as before for every case.
- issue 12 (the CPU budget in the summary): the summaries gained ``cpu.by_level`` and
  ``cpu.by_activity`` (tloss.metrics, from the ``cpu`` records); with those two keys removed both
  summaries equal the previous fixtures' exactly, and ``trace_sha256``, ``schedule_sha256``, the
  record counts, kinds, head and tail are unchanged for every case (the trace did not change).
- issue 11 (the LM131R1 DAP in the loop): the default attitude model became the rigid body flown by the
  LM131R1 DAP (tasks/dap.py: pass costs by path, T6RUPT, 1/ACCS in SERVICER; new dap_pass, t6rupt, jets,
  gimbal records and the summary's ``dap`` block).  Shown first: every case run with
  options.attitude = "approximation" (the former plant and fixed-cost DAP) gives summaries, record counts,
  ``trace_sha256`` and ``schedule_sha256`` byte-identical to the fixtures before issue 11.  (One
  regeneration for the issue; redone once in the branch after merging the DAP's final costs and its
  per-segment channel writes, with the same check repeated; and once more on main after the merge with the budget,
  Luminary 099 and V16N68 work: with options.attitude = "approximation" every case equals main's fixtures
  byte for byte.)
- issue 13 (who holds the pools at a 1201/1202, and the program of every alarm): two report kinds
  were added, ``program`` (MODREG at the start and at each NEWMODEX) and ``holders`` (just before a
  pool-exhaustion BAILOUT); ``observe`` leaves them out of every trace field (``REPORT_KINDS``), and
  with them left out ``trace_records``, ``trace_kinds``, head, tail, ``trace_sha256`` and
  ``schedule_sha256`` are unchanged for every case (regenerated on main after the issue-11 merge).
  Every summary alarm entry gained ``program``; nothing else in any summary changed:
  restart_bursts' one entry (31202 at 10.015973 s) gained ``program`` "P66" and ``holders`` (its eight
  core sets and one VAC), a13_sources' two 01466 entries ``program`` "P66" (no holders: not a pool
  alarm); hold_rod_const10 and ramp_profile (no alarm) are byte-identical.
- 2026-12-22 (issue 13, the summary's ``phases``): every summary gained ``phases`` (``[{program, t_s}]``,
  the changes of MODREG read from the ``program`` records: P64 at 0 s, then P66 at the first pass
  (STARTP66, 2.41-2.82 s) in all four cases); the
  traces and every other summary field are unchanged (the old summaries equal the new ones with the key
  removed).
- issue 14 (speed of the rigid body): the rigid body's longest RK4 step MAX_STEP went from 0.01 s to 0.1 s
  (guidance/plant/data/rigidbody.toml), so each piece between jet/gimbal events and plant steps is one RK4
  step.  Shown: in every case the detail traces of the two steps are record for record identical except
  the one ``touchdown`` record's floats (vz within 1.4e-13 m/s, vh within 1.5e-10 m/s, tilt within 1.1e-9
  deg; ramp_profile, which has no touchdown, is unchanged), so only ``trace_sha256`` and
  ``schedule_sha256`` of hold_rod_const10, restart_bursts and a13_sources changed; both summaries, record
  counts, kinds, head and tail are the same for every case.  The fixtures before this change are kept in
  tests/fixtures/speed/rk4_10ms/, and ``test_old_rk4_step_reproduces_the_fixtures_before_issue_14`` shows
  that MAX_STEP = 0.01 reproduces them byte for byte.  (When a later change regenerates the fixtures for
  another reason, the rk4_10ms copies are regenerated the same way with MAX_STEP = 0.01 set in
  guidance/plant/data/rigidbody.toml, after checking that the new fixtures differ from them only where the
  MAX_STEP change moves things: ``trace_sha256`` and ``schedule_sha256`` of the cases with a touchdown.)
- 2026-12-22, merging the two changes above: both sets (tests/fixtures/speed/ at MAX_STEP 0.1 and the
  rk4_10ms copies at 0.01) regenerated on the merged tree; each equals its own branch's set with the
  summaries' ``phases`` key removed (traces unchanged), so the two changes are independent.
- issue 13 (the landing radar's whole workload, and the radar-read interlock on by default): R12 in
  SERVICER by its pieces (guidance/lr.py, costs.toml LR_*), LRHJOB/LRVJOB storing the readings of the
  plant's beam-geometry radar, the reads of the cycle in progress at t = 0, the ``r12`` detail record.
  Shown first, on main before it (4bb4839): with options.radar_interlock = true every case gives
  summaries, record counts, ``trace_sha256`` and ``schedule_sha256`` byte-identical to the fixtures (the
  interlock alone moves nothing in these cases).  With the new workload ramp_profile (tloss-ramp, LRBYPASS)
  is byte-identical (both summaries, record counts, both digests); in every case radar_interlock = false
  gives exactly what true gives; the three radar-on cases change only through the workload:
  a13_sources' two 01466 move from 25.604 / 29.614 s to 25.619 / 29.631 s (14 passes, 3 omissions, busy
  81.0 -> 81.4 %), hold_rod_const10 has 5 omissions instead of 4 (48 passes, busy 85.5 -> 85.2 %),
  restart_bursts keeps its 31202 at 10.015973 s, 1 restart, 14 passes, 2 omissions (busy 81.6 -> 81.6 %).
- 2026-12-22, merging issue 13's radar workload onto the three changes above: both sets regenerated on
  the merged tree.  The rk4_10ms copies (MAX_STEP 0.01) equal the radar branch's fixtures with the
  summaries' ``phases`` key removed; the fixtures at MAX_STEP 0.1 differ from the rk4_10ms copies only in
  ``trace_sha256`` and ``schedule_sha256`` of the cases with a touchdown (summaries equal).
- 2026-12-22, issue 13 load census (branch a11fid): three cost fixes against the listing and cost_model
  0a/7.2 -- SERVOUT no longer charges 1/ACCS twice (SERVOUT_TAIL 1,874 -> 174 MCT beside the DAP's
  by-path 1/ACCS; SERVOUT_ACCS 1,700 only with the fixed-cost DAP), the V06N64/V06N63 display jobs at
  the measured V06N60 pass (2,640 -> 5,773 MCT), and four more RADARUPTs per LR velocity read (five
  samples).  Both sets regenerated; each new case still differs from its rk4_10ms copy only in
  ``trace_sha256`` and ``schedule_sha256`` of the cases with a touchdown (summaries equal; ramp_profile
  identical).  What moved (old -> new): a13_sources busy 81.35 -> 80.57 %, its two 01466 25.619 / 29.631
  -> 25.548 / 29.566 s, 3 omissions kept; hold_rod_const10 busy 85.19 -> 86.11 %, omissions 5 -> 2;
  ramp_profile (LRBYPASS) busy 73.53 -> 73.04 %, omissions 1 -> 0; restart_bursts keeps its one 31202
  (10.015973 -> 10.014789 s) and 1 restart, omissions 2 -> 1.

- 2026-12-22 (issue 13, READACCS's phase 5.5 on every revision: LM131R1 SERVICER p.853 and Luminary210
  p.861 have PIPSDONE's GNUFAZE5 before REDO5.5, as Luminary 099): every case gains one ``phase`` record
  per READACCS (14 / 49 / 34 / 14); shown: with the ``phase`` records left out the detail traces of all
  four cases are identical to those before, and both summaries are unchanged (a restart at READACCS's own
  FINDVAC, which none of these cases has, now resumes at REDO5.5).  Both sets regenerated (rk4_10ms with
  MAX_STEP = 0.01 as above).

``python tests/test_speed_equivalence.py --regen`` regenerates ``tests/fixtures/speed/*.json`` (only do that for an
intended behaviour change; speed optimisations must leave them byte-identical).
"""
from __future__ import annotations

import hashlib
import json
from pathlib import Path

FIXTURES = Path(__file__).parent / "fixtures" / "speed"
LEDGER_KINDS = frozenset({"cpu"})
"""Record kinds that report on the schedule without being part of it (the CPU ledger): the digest
``schedule_sha256`` leaves them out, so adding a report kind can be shown to move nothing else."""
REPORT_KINDS = frozenset({"program", "holders"})
"""Pure report record kinds added after the fixtures were recorded (nothing in the machine reads
them): ``observe`` drops them from the trace before every trace field, so their addition moves
nothing the fixtures hold except the summaries' alarm entries that report them."""

CASES = {
    "hold_rod_const10": dict(scenario="attitude-hold-rod", tloss=10),
    "ramp_profile": dict(scenario="tloss-ramp", duration_s=70.0),
    "restart_bursts": dict(scenario="restart-burst", duration_s=40.0,
                           tloss_model={"bursts": {"mct": 100, "period_ms": 10.0, "phase_ms": 3.0}}),
    "a13_sources": dict(scenario="apollo13-p66", duration_s=60.0,
                        tloss_model={"sources": [{"rate": 6400, "start_s": 0.0, "stop_s": 30.0},
                                                 {"rate": 12800, "start_s": 20.0, "stop_s": None}]}),
    # the open-loop CDU offset's counter train (a Profile of ~2,800 points in 20 s) with a constant added at
    # an onset: the atlas's hover-disturbed runs (fixture recorded on main at 683aed5, before the
    # integer-native Profile and the TLOSS-record walker; no touchdown, so both sets are the same)
    "disturbed_onset": dict(scenario="hover-disturbed", duration_s=20.0, tloss=25.25, onset_s=2.5),
}


def observe(name: str) -> dict:
    """Summary JSON (off and on) and the detail trace's digest for one case."""
    from executive.trace import Trace
    from tloss import runner
    kw = dict(CASES[name])
    cfg = runner.build_config(kw.pop("scenario"), tloss=kw.pop("tloss", None), **kw)
    off = json.dumps(runner.run(cfg), sort_keys=True)
    tr = Trace(detail=True)
    on = json.dumps(runner.run(cfg, tr), sort_keys=True)
    records = [r for r in tr.records if r[1] not in REPORT_KINDS]
    h = hashlib.sha256()
    schedule = hashlib.sha256()
    for r in records:
        h.update(repr(r).encode())
        h.update(b"\n")
        if r[1] not in LEDGER_KINDS:
            schedule.update(repr(r).encode())
            schedule.update(b"\n")
    kinds: dict[str, int] = {}
    for r in records:
        kinds[r[1]] = kinds.get(r[1], 0) + 1
    return {"summary_off": off, "summary_on": on, "trace_records": len(records),
            "trace_sha256": h.hexdigest(), "schedule_sha256": schedule.hexdigest(), "trace_kinds": dict(sorted(kinds.items())),
            "trace_head": [repr(r) for r in records[:40]],
            "trace_tail": [repr(r) for r in records[-20:]]}



import pytest  # noqa: E402


OLD_STEP_FIXTURES = FIXTURES / "rk4_10ms"
"""The fixtures as they were before issue 14 changed the rigid body's MAX_STEP from 0.01 s to 0.1 s."""


@pytest.mark.parametrize("name", sorted(CASES))
def test_byte_identical(name):
    _assert_same(observe(name), json.loads((FIXTURES / f"{name}.json").read_text()))


@pytest.mark.parametrize("name", [pytest.param(n, marks=() if n == "hold_rod_const10" else pytest.mark.slow)
                                  for n in sorted(CASES)])
def test_old_rk4_step_reproduces_the_fixtures_before_issue_14(name, monkeypatch):
    from guidance.plant import jets
    jets.load_rigidbody_data()                              # parsed once; then the table the plant copies
    monkeypatch.setitem(jets._DATA, "MAX_STEP", 0.01)
    _assert_same(observe(name), json.loads((OLD_STEP_FIXTURES / f"{name}.json").read_text()))


def _assert_same(got: dict, want: dict) -> None:
    assert got["summary_off"] == want["summary_off"]
    assert got["summary_on"] == want["summary_on"]
    assert got["trace_records"] == want["trace_records"]
    assert got["trace_kinds"] == want["trace_kinds"]
    assert got["trace_head"] == want["trace_head"]
    assert got["trace_tail"] == want["trace_tail"]
    assert got["schedule_sha256"] == want["schedule_sha256"]
    assert got["trace_sha256"] == want["trace_sha256"]


if __name__ == "__main__":
    import sys
    # run as a script, sys.path[0] is tests/, whose folders (tests/guidance, ...) would shadow the packages
    sys.path[0] = str(Path(__file__).resolve().parents[1])
    if "--regen" not in sys.argv:
        sys.exit("usage: test_speed_equivalence.py --regen   (rewrites the fixtures)")
    FIXTURES.mkdir(parents=True, exist_ok=True)
    for n in CASES:
        (FIXTURES / f"{n}.json").write_text(json.dumps(observe(n), indent=1, sort_keys=True) + "\n")
        print("wrote", n)
