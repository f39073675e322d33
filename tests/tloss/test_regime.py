from tloss import regime


def row(t, passes=10, om=0, n1466=0, restarts=0, outcome="soft", status="ok", other=""):
    codes = " ".join(["01466"] * n1466 + ([other] if other else []))
    return {"tloss_percent": t, "status": status, "p66.servicer_passes": passes, "p66.omissions": om,
            "alarm_01466_count": n1466, "alarms": codes, "restarts": restarts,
            "touchdown.outcome": outcome, "touchdown.vz_mps": -1.0 if outcome != "none" else None}


def test_thresholds_monotonic():
    rows = [row(0), row(5), row(10, om=1), row(15, om=3), row(20, om=5, n1466=1),
            row(25, om=8, n1466=2), row(30, om=10, n1466=3, outcome="hard"), row(35, om=10, n1466=3)]
    th = regime.regime(rows)["thresholds"]
    assert th["first_omission"] == {"first": 10.0, "sustained": 10.0}
    assert th["first_01466"] == {"first": 20.0, "sustained": 20.0}
    assert th["lockout"] == {"first": 30.0, "sustained": 30.0}


def test_intermittent_threshold_reports_both():
    rows = [row(0), row(5, om=1), row(10), row(15, om=2), row(20, om=4)]
    th = regime.thresholds(regime.levels(rows))
    assert th["first_omission"] == {"first": 5.0, "sustained": 15.0}
    assert th["first_01466"] == {"first": None, "sustained": None}
    assert th["lockout"]["first"] is None


def test_lockout_needs_every_run_fully_omitted():
    # two seeds at 30 %: one fully omitted, one not -> not lock-out; at 35 % both are
    rows = [row(30, om=10), row(30, om=9), row(35, om=10), row(35, om=10)]
    lv = regime.levels(rows)
    assert [l["lockout"] for l in lv] == [False, True]
    assert lv[0]["omission_rate"] == 19 / 20
    assert regime.thresholds(lv)["lockout"]["first"] == 35.0


def test_no_lateness_test_is_not_lockout():
    lv = regime.levels([row(50, passes=0, om=0)])
    assert lv[0]["omission_rate"] is None and not lv[0]["lockout"]


def test_not_sustained_at_top():
    rows = [row(0), row(5, n1466=1), row(10)]
    assert regime.thresholds(regime.levels(rows))["first_01466"] == {"first": 5.0, "sustained": None}


def test_failed_runs_excluded_and_counted():
    rows = [row(10, om=10, status="failed"), row(10, om=0)]
    lv = regime.levels(rows)
    assert lv[0]["failed"] == 1 and lv[0]["omissions"] == 0 and lv[0]["runs"] == 2


def test_levels_aggregate_outcomes_and_alarms():
    rows = [row(40, om=10, n1466=2, outcome="hard", other="31202"), row(40, om=10, n1466=1, outcome="none")]
    l = regime.levels(rows)[0]
    assert l["alarm_01466"] == 3 and l["other_alarms"] == {"31202": 1}
    assert l["touchdown"] == {"hard": 1, "none": 1}


def test_render_fits_100_columns_and_calls_out_thresholds():
    rows = [row(t / 2, om=min(10, max(0, int(t) - 10)), n1466=1 if t >= 30 else 0,
                other="31202 31203 31201" if t > 50 else "") for t in range(0, 61)]
    text = regime.render(regime.regime(rows), title="x")
    assert max(len(l) for l in text.splitlines()) <= 100
    assert "<- first omission" in text and "first 01466:" in text and "lock-out:" in text
    line = next(l for l in text.splitlines() if "<- first omission" in l)
    assert line.split()[0] == "5.5"


def test_levels_without_lateness_tests_are_skipped_for_sustained():
    rows = [row(0), row(10, om=2), row(20, om=10), row(30, om=9), row(40, om=10),
            row(50, passes=0), row(60, passes=0, n1466=0)]
    th = regime.thresholds(regime.levels(rows))
    assert th["first_omission"] == {"first": 10.0, "sustained": 10.0}
    assert th["lockout"] == {"first": 20.0, "sustained": 40.0}
    text = regime.render(regime.regime(rows))
    assert "no P66 pass ran at: 50-60 % TLOSS" in text
    assert "lock-out:        20 % TLOSS (intermittent; sustained from 40 %)" in text


def test_ranges():
    assert regime._ranges([1.0, 2.0, 3.0, 5.0], [0.0, 1.0, 2.0, 3.0, 4.0, 5.0]) == "1-3, 5"
