"""Who holds the core sets and VAC areas at a pool-exhaustion alarm (issue 13): the ``holders`` record.

Hand-worked workloads on a bare machine, detail tracing off (the record is a summary kind).  PRIORITY
words from executive/data/machine.toml [priority_word]: PRIO nn sits above the low 9 bits (nn << 9),
a FINDVAC job's low 9 bits are its VAC's address (VAC1 0366, VAC2 0442, VAC3 0516, VAC4 0572, VAC5
0646), a NOVAC job's FAKEPRET 0120.  Core sets are taken lowest first, VACs lowest first; job ids count
from 1 in creation order.
"""
from __future__ import annotations

from executive import ops
from executive.data_tables import machine_constants
from executive.trace import KINDS, SUMMARY_KINDS
from tloss.cli import _holders_lines
from tloss.metrics import holders_words, summarize

from conftest import make


def _sleeper(m, job):
    yield ops.sleep("NEVER")


def _work(m, job):
    yield ops.work(100)


def _records_from(tr, kind):
    return [r for r in tr.records if r[1] == kind]


def test_holders_is_a_declared_summary_kind():
    assert "holders" in SUMMARY_KINDS and KINDS["holders"].fields == ("coresets", "vacs")
    assert "program" in SUMMARY_KINDS and KINDS["program"].fields == ("job_id", "modreg")


def _full_core_sets():
    """SLEEPER (PRIO30, FINDVAC, asleep), 5 DISP (PRIO20, NOVAC), 2 WORK (PRIO10, FINDVAC): 8 core sets
    full, VACs 1..3 in use; then a ninth job (FINDVAC) finds VAC4 free but no core set: 31202."""
    m, tr = make(detail=False, SLEEPER=_sleeper, DISP=_work, WORK=_work)
    m.spawn(0o30, "SLEEPER")                 # set 0 (idle: NUDIRECT), VAC1, id 1
    m.run(10_000)                            # ADVAN 252 ticks, then JOBSLEEP: asleep, keeps set 0 and VAC1
    # the first DISP goes to set 1 (id 2) and, the machine being idle, NEWJOB = 1 and ADVAN's CHANJOB
    # swaps it into set 0 at once: SLEEPER is in set 1 from then on; the other DISPs take sets 2..5
    for _ in range(5):
        m.spawn(0o20, "DISP", findvac=False)     # ids 2..6
    for _ in range(2):
        m.spawn(0o10, "WORK")                    # sets 6, 7; VAC2, VAC3; ids 7, 8
    assert m.spawn(0o10, "WORK") is None         # no core set: BAILOUT 31202, restart
    return m, tr


def test_core_sets_exhausted_gives_one_holders_record_just_before_the_31202():
    m, tr = _full_core_sets()
    hold = _records_from(tr, "holders")
    assert len(hold) == 1
    assert hold[0] == (10_000, "holders", "31202", ((
        (0, 2, "DISP", 0o20120, 0o20, False, 0),
        (1, 1, "SLEEPER", 0o30366, 0o30, True, 1),
        (2, 3, "DISP", 0o20120, 0o20, False, 0),
        (3, 4, "DISP", 0o20120, 0o20, False, 0),
        (4, 5, "DISP", 0o20120, 0o20, False, 0),
        (5, 6, "DISP", 0o20120, 0o20, False, 0),
        (6, 7, "WORK", 0o10442, 0o10, False, 2),
        (7, 8, "WORK", 0o10516, 0o10, False, 3)),
        ((1, 1), (2, 7), (3, 8))))
    i = tr.records.index(hold[0])
    alarm = tr.records[i + 1]
    assert alarm[:3] == (10_000, "alarm", "31202") and alarm[3][0] == "BAILOUT"


def test_summary_and_human_line_carry_the_holders():
    m, tr = _full_core_sets()
    s = summarize(tr.records)
    (a,) = s["alarms"]
    assert a["code"] == "31202" and a["t_s"] == round(10_000 / 1_024_000, 6)
    assert a["program"] is None                   # a bare machine: no program record
    h = a["holders"]
    assert [c["job"] for c in h["coresets"]] == ["DISP", "SLEEPER"] + ["DISP"] * 4 + ["WORK"] * 2
    assert h["coresets"][1] == {"coreset": 1, "job": "SLEEPER", "job_id": 1, "word": 0o30366, "prio": 0o30,
                                "asleep": True, "vac": 1}
    assert h["vacs"] == [{"vac": 1, "job": "SLEEPER", "job_id": 1}, {"vac": 2, "job": "WORK", "job_id": 7},
                         {"vac": 3, "job": "WORK", "job_id": 8}]
    # jobs in order of their first core set, each with its count, PRIO (octal) and how many sleep
    assert holders_words(h) == ("core sets held by DISP x5 (PRIO20), SLEEPER (PRIO30, asleep 1), WORK x2 (PRIO10); "
                                "VACs by SLEEPER, WORK x2")
    assert _holders_lines(s["alarms"]) == ["  31202 at 0.0 s: core sets held by DISP x5 (PRIO20), SLEEPER (PRIO30, "
                                           "asleep 1), WORK x2 (PRIO10); VACs by SLEEPER, WORK x2"]


def test_vacs_exhausted_on_luminary099_codes_gives_01201_with_five_vac_holders():
    m, tr = make(detail=False, V=_work, N=_work)
    m.codes = machine_constants()["alarms_4digit"]     # the LUMINARY099 alarm table
    for _ in range(5):
        m.spawn(0o20, "V")                       # sets 0..4, VAC1..5, ids 1..5
    m.spawn(0o21, "N", findvac=False)            # NOVAC: VACs full but a core set free: no alarm, id 6
    assert _records_from(tr, "holders") == [] and _records_from(tr, "alarm") == []
    assert m.spawn(0o20, "V") is None            # FINDVAC2: no VAC area: 01201
    (hold,) = _records_from(tr, "holders")
    low9 = (0o366, 0o442, 0o516, 0o572, 0o646)
    assert hold == (0, "holders", "01201",
                    (tuple((k, k + 1, "V", (0o20 << 9) | low9[k], 0o20, False, k + 1) for k in range(5))
                     + ((5, 6, "N", 0o21120, 0o21, False, 0),),
                     tuple((k, k) for k in range(1, 6))))
    (a,) = summarize(tr.records)["alarms"]
    assert a["code"] == "01201" and len(a["holders"]["coresets"]) == 6 and len(a["holders"]["vacs"]) == 5


def test_waitlist_full_31203_records_the_core_set_holders_too():
    m, tr = make(detail=False, W=_work, T=_work)
    m.spawn(0o20, "W", findvac=False)           # set 0, id 1
    for k in range(9):
        m.schedule_task(10 + k, "T")
    assert m.schedule_task(50, "T") is None     # WAITLIST FILLED: 31203
    (hold,) = _records_from(tr, "holders")
    assert hold == (0, "holders", "31203", (((0, 1, "W", 0o20120, 0o20, False, 0),), ()))
    assert holders_words(summarize(tr.records)["alarms"][0]["holders"]) == "core sets held by W (PRIO20); no VAC held"


def test_other_alarms_have_no_holders():
    def alarming(m, job):
        yield from m.alarm(0o1466)
    m, tr = make(detail=False, A=alarming)
    m.spawn(0o20, "A")
    m.run(100_000)
    assert _records_from(tr, "holders") == []
    (a,) = summarize(tr.records)["alarms"]
    assert a["code"] == "01466" and "holders" not in a and a["program"] is None


def test_a_holders_record_at_another_tick_or_code_is_not_given_to_the_alarm():
    """The reader pairs a holders record only with the alarm of the same code at the same tick."""
    held = (((0, 1, "X", 0o20120, 0o20, False, 0),), ())
    recs = [(5, "holders", "31202", held),
            (6, "alarm", "31202", ("BAILOUT", 0o31202, 0, 0o31202)),
            (7, "program", "P66", (-1, 66)),
            (7, "holders", "31201", held),
            (7, "alarm", "31202", ("BAILOUT", 0o31202, 0, 0o31202)),
            (8, "holders", "31202", held),
            (8, "alarm", "31202", ("BAILOUT", 0o31202, 0, 0o31202))]
    al = summarize(recs)["alarms"]
    assert [("holders" in a, a["program"]) for a in al] == [(False, None), (False, "P66"), (True, "P66")]


def test_novac_finding_no_core_set_with_vacs_free_gives_01202_on_luminary099():
    """NOVAC (EXECUTIVE p.1106 NOVAC -> NEXTCORE): a core set is all it needs; with every core set taken
    and four of the five VAC areas free, NEXTCORE finds none and BAILOUT 1202 follows.  Eight NOVAC jobs
    take the eight core sets (ids 1..8, sets 0..7); only the first FINDVAC job's VAC1 is in use."""
    m, tr = make(detail=False, V=_work, N=_work)
    m.codes = machine_constants()["alarms_4digit"]     # the LUMINARY099 alarm table
    m.spawn(0o20, "V")                                   # set 0, VAC1, id 1
    for _ in range(7):
        m.spawn(0o20, "N", findvac=False)                # sets 1..7, ids 2..8
    assert _records_from(tr, "alarm") == []
    assert m.spawn(0o30, "N", findvac=False) is None      # the ninth job: no core set, VAC2..VAC5 free
    (hold,) = _records_from(tr, "holders")
    assert hold[2] == "01202" and len(hold[3][0]) == 8 and hold[3][1] == ((1, 1),)
    (alarm,) = _records_from(tr, "alarm")
    assert alarm[2] == "01202" and alarm[3][0] == "BAILOUT"
    (a,) = summarize(tr.records)["alarms"]
    assert a["code"] == "01202" and [v["vac"] for v in a["holders"]["vacs"]] == [1]


def test_phases_are_the_changes_of_program():
    """The summary's ``phases``: one entry per change of MODREG (``program`` records); the same program
    recorded again (a restart re-entering it) is not a new phase."""
    S = 1_024_000
    recs = [(0, "program", "P63", (-1, 63)),
            (506 * S, "program", "P64", (4, 64)),
            (520 * S, "program", "P64", (9, 64)),
            (615 * S + S // 4, "program", "P66", (12, 66))]
    s = summarize(recs)
    assert s["phases"] == [{"program": "P63", "t_s": 0.0}, {"program": "P64", "t_s": 506.0},
                           {"program": "P66", "t_s": 615.25}]
    assert summarize([])["phases"] == []


def test_human_summary_names_the_programs_in_order():
    from tloss.cli.summary import human_summary

    text = human_summary({"scenario": "x", "program": "LUMINARY099", "tloss_percent": 0.0, "seed": 1,
                          "sim_end_s": 700.0, "phases": [{"program": "P63", "t_s": 0.0},
                                                         {"program": "P64", "t_s": 506.04}]})
    assert "programs: P63 from 0 s, P64 from 506 s\n" in text
    one = human_summary({"scenario": "x", "program": "LM131R1", "tloss_percent": 0.0, "seed": 1,
                         "sim_end_s": 30.0, "phases": [{"program": "P66", "t_s": 0.0}]})
    assert "programs:" not in one                 # a run in one program says nothing of it
