"""A real run that reaches a 1202 (issue 13): the holders of the core sets and VACs at the alarm, in the
summary, the human text and every timeline, cross-checked against the detail trace.

hover-lr-bypassed on LUMINARY099 at a constant 30 % TLOSS runs out of core sets (BAILOUT 1202, the
4-digit code of that revision's alarm table): measured at 37.0 s with the LM131R1 DAP in the loop (the
default since issue 11; 73.2 s with options.attitude = "approximation"); the run is cut at 80 s.  The
tests take the first alarm wherever it falls.
"""
import json

import pytest

from executive.clock import TICKS_PER_SECOND
from tloss import cli, timeline

CFG = dict(scenario="hover-lr-bypassed", program="LUMINARY099", tloss=30, duration_s=80.0)


@pytest.fixture(scope="module")
def run_1202():
    from executive.trace import Trace
    from tloss import runner

    cfg = runner.build_config(CFG["scenario"], program=CFG["program"], tloss=CFG["tloss"],
                              duration_s=CFG["duration_s"])
    tr = Trace(detail=True)
    on = runner.run(cfg, tr)
    off = runner.run(cfg)
    return on, off, tr.records


def _occupancy_at(records, tick):
    """Who is in a core set just before ``tick`` (the alarm's), rebuilt from job_new/job_end/flush/sleep/
    wake/prio/vacrleas only: {job_id: [name, prio, asleep, vac]}."""
    jobs = {}
    for t, k, n, d in records:
        if t > tick or (k == "alarm" and t == tick):
            break
        if k == "job_new":
            jobs[d[0]] = [n, d[3], False, d[2]]
        elif k in ("job_end", "flush"):
            jobs.pop(d[0], None)
        elif k == "restart":
            jobs = {}
        elif k == "sleep" and d[0] in jobs:
            jobs[d[0]][2] = True
        elif k == "wake" and d[0] in jobs:
            jobs[d[0]][2] = False
        elif k == "prio" and d[0] in jobs:
            jobs[d[0]][1] = d[2]
        elif k == "vacrleas" and d[0] in jobs:
            jobs[d[0]][3] = 0
    return jobs


def test_the_first_1202_carries_program_and_holders_that_match_the_trace(run_1202):
    on, off, recs = run_1202
    assert on["alarms"] == off["alarms"]            # the holders record is kept with tracing off too
    a = on["alarms"][0]
    assert a["code"] == "01202" and 20.0 < a["t_s"] < 80.0 and a["program"] == "P66"
    h = a["holders"]
    assert len(h["coresets"]) == 8                  # a 1202: every core set held
    tick = round(a["t_s"] * TICKS_PER_SECOND)
    tick = next(r[0] for r in recs if r[1] == "alarm" and abs(r[0] - tick) <= 1)
    want = _occupancy_at(recs, tick)
    got = {c["job_id"]: [c["job"], c["prio"], c["asleep"], c["vac"]] for c in h["coresets"]}
    assert got == want
    for c in h["coresets"]:
        assert c["word"] >> 9 == c["prio"]          # PRIO above the low 9 bits
    assert sorted((v["vac"], v["job_id"]) for v in h["vacs"]) == sorted((c["vac"], c["job_id"])
                                                                       for c in h["coresets"] if c["vac"])
    assert len({c["coreset"] for c in h["coresets"]}) == 8


def test_human_summary_lists_the_holders(run_1202):
    on, _, _ = run_1202
    text = cli.human_summary(on)
    t = on["alarms"][0]["t_s"]
    line = next(l for l in text.splitlines() if l.startswith(f"  01202 at {t:.1f} s (P66): core sets held by "))
    for c in {c["job"] for c in on["alarms"][0]["holders"]["coresets"]}:
        assert c in line
    assert "; VACs by " in line


def _window(a):
    """From 1 s before the alarm to 1 s after it, in ticks, and the alarms inside."""
    return int((a["t_s"] - 1) * TICKS_PER_SECOND), int((a["t_s"] + 1) * TICKS_PER_SECOND)


def test_timelines_show_the_holders(run_1202):
    on, _, recs = run_1202
    a = on["alarms"][0]
    t0, t1 = _window(a)
    inside = [x for x in on["alarms"] if t0 <= x["t_s"] * TICKS_PER_SECOND <= t1]
    assert inside == [a]
    jobs = {c["job"] for c in a["holders"]["coresets"]}
    txt = timeline.render("text", recs, t0, t1, meta=on)
    lines = txt.splitlines()
    i = next(k for k, l in enumerate(lines) if "alarm" in l and "01202 (BAILOUT, P66)" in l)
    under = " ".join(lines[i + 1:i + 4])
    assert "core sets held by" in lines[i + 1] and all(j in under for j in jobs)
    assert max(len(l) for l in lines) <= 100
    # outside the window: no alarm, no holders line
    before = timeline.render("text", recs, 10 * TICKS_PER_SECOND, 12 * TICKS_PER_SECOND, meta=on)
    assert "core sets held by" not in before
    h = timeline.render("html", recs, t0, t1, meta=on)
    data = json.loads(h.split('id="tl-data">', 1)[1].split("</script>", 1)[0].replace("<\\/", "</"))
    mark = next(m for m in data["marks"] if m[1] == "alarm")
    assert mark[2].startswith("alarm 01202 (P66: core sets held by ") and all(j in mark[2] for j in jobs)
    assert data["alarms"][0]["program"] == "P66" and data["alarms"][0]["holders"] == a["holders"]
    assert "core sets and VACs held by" in h
    doc = json.loads(timeline.render("perfetto", recs, t0, t1, meta=on))
    ev = next(e for e in doc["traceEvents"] if e.get("cat") == "alarm")
    assert ev["args"]["program"] == "P66" and ev["args"]["holders"] == a["holders"]


def test_a_recorded_trace_read_back_gives_the_same_holders(run_1202, tmp_path):
    """The trace file (JSON arrays) turns the nested tuples into lists and back: the same summary."""
    from executive.tracefile import load_trace, write_trace
    from tloss.metrics import summarize

    on, _, recs = run_1202
    p = tmp_path / "t.jsonl"
    write_trace(recs, p)
    assert summarize(load_trace(p))["alarms"] == on["alarms"]


@pytest.mark.parametrize("data", [(5, "x"), ((("a", "b", "c", "d", "e", "f", "g"),), ((1,),)),
                                  (((0, 1, None, "w", "p", 1, 2),), "zz")])
def test_a_malformed_holders_record_renders_without_holders(run_1202, tmp_path, capsys, data):
    """Bad holders data in a recorded trace: the timelines still render, the alarm shows no holders line."""
    from executive.tracefile import write_trace

    on, _, recs = run_1202
    ta = on["alarms"][0]["t_s"]
    bad = [(t, k, n, data) if k == "holders" else (t, k, n, d) for t, k, n, d in recs]
    p = tmp_path / "bad.jsonl"
    write_trace(bad, p)
    for fmt in ("text", "html", "perfetto"):
        out = tmp_path / f"o.{fmt}"
        assert cli.main(["timeline", "--input", str(p), "--from", f"{ta - 1:.3f}", "--to", f"{ta + 1:.3f}",
                         "--format", fmt,
                         "-o", str(out)]) == 0
    assert "01202 (BAILOUT, P66)" in (tmp_path / "o.text").read_text()
    assert "core sets held by" not in (tmp_path / "o.text").read_text()
    capsys.readouterr()


def test_a_holders_record_of_the_wrong_arity_is_one_line_and_exit_2(run_1202, tmp_path, capsys):
    from executive.tracefile import write_trace

    _, _, recs = run_1202
    p = tmp_path / "bad.jsonl"
    write_trace([(t, k, n, () if k == "holders" else d) for t, k, n, d in recs], p)
    assert cli.main(["timeline", "--input", str(p), "--format", "text"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "holders record has 0 data fields, want 2" in err[0]


def test_program_records_give_modreg_at_the_start_and_at_newmodex_66_only(run_1202):
    """MODREG is 64 at the start (the hover scenarios enter P66 through STARTP66 on the first guidance
    pass), 66 from SERVICER's STARTP66 on; erasable survives the restart, so no record after it."""
    _, _, recs = run_1202
    prog = [r for r in recs if r[1] == "program"]
    assert prog[0] == (0, "program", "P64", (-1, 64))
    assert [r[2] for r in prog] == ["P64", "P66"] and prog[1][3][1] == 66
    names = {r[3][0]: r[2] for r in recs if r[1] == "job_new"}
    assert names[prog[1][3][0]] == "SERVICER"
    startp66 = next(r[0] for r in recs if r[1] == "job_new" and r[2] == "DSPMMJOB")   # NEWMODEX's display job
    assert prog[1][0] <= startp66


def test_a_1201_in_p64_names_p64_and_the_five_vac_holders():
    """apollo11-p64 at a constant 25 % TLOSS runs out of VAC areas in P64 (01201, measured at 12.0 s):
    the entry names P64 (MODREG 64 from the high-gate state) and lists five VAC holders."""
    from tloss import runner

    cfg = runner.build_config("apollo11-p64", tloss=25)
    cfg.update(duration_s=15.0, crew=[])    # the crew's events (62 s on) come after the alarm: cut the run
    s = runner.run(cfg)
    a = s["alarms"][0]
    assert a["code"] == "01201" and a["program"] == "P64"
    h = a["holders"]
    assert sorted(v["vac"] for v in h["vacs"]) == [1, 2, 3, 4, 5]
    vac_of = {c["job_id"]: c["vac"] for c in h["coresets"]}
    assert all(vac_of[v["job_id"]] == v["vac"] for v in h["vacs"])
