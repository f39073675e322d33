import io
import json
import os
import shutil
import subprocess
from html.parser import HTMLParser

import pytest

import fake_runner
from tloss import timeline
from tloss.timeline import csvfmt, model, perfetto, text, vcd

T = 1_024_000
META = {"scenario": "fake-p66", "program": "LM131R1", "tloss_percent": 30.0, "seed": 1}


@pytest.fixture(scope="module")
def recs():
    return fake_runner.synth_trace(30.0, 1)


def test_model_cpu_track_is_disjoint_and_covers_the_run(recs):
    tl = model.build(recs)
    assert tl.cpu[0][0] == 0 and tl.cpu[-1][1] == tl.end_tick == 6 * T
    for a, b in zip(tl.cpu, tl.cpu[1:]):
        assert a[1] <= b[0]
    assert sum(e - s for s, e, *_ in tl.cpu) == 6 * T  # holder changes are contiguous
    # SERVICER job 1 runs from its dispatch to its end
    segs = [s for s in tl.jobs["SERVICER"] if s[3] == 1]
    assert segs[0][2] == "ready" and any(s[2] == "run" for s in segs)
    assert {s[2] for s in tl.jobs["DISPLAY"]} == {"ready", "run", "sleep"}
    assert len(tl.passes) == 3 and sum(p["omitted"] for p in tl.passes) >= 1


def test_model_window_clips(recs):
    tl = model.build(recs, 2 * T, 3 * T)
    assert tl.t0 == 2 * T and tl.t1 == 3 * T
    assert all(2 * T <= s < e <= 3 * T for s, e, *_ in tl.cpu)
    assert tl.counters["coresets"][0][0] == 2 * T  # value carried into the window
    assert all(2 * T <= i[0] <= 3 * T for i in tl.instants)


def test_text_strips(recs):
    out = timeline.render("text", recs, meta=META)
    lines = out.splitlines()
    assert max(len(l) for l in lines) <= 100
    labels = [l[:16].strip() for l in lines]
    for want in ("events", "P66 passes", "CPU", "CPU busy", "RUPT T5", "TASK READACCS", "SERVICER", "DISPLAY"):
        assert want in labels
    strip = {l[:16].strip(): l[18:98] for l in lines if len(l) > 18 and l[16:18] == " |"}
    assert "R" in strip["events"] and "O" in strip["events"]
    assert "z" in strip["DISPLAY"] and "#" in strip["SERVICER"]
    assert strip["PIPTIME"].count("|") == 3
    # omission marker lands in the column of the omission's time
    om_t = next(r[0] for r in recs if r[1] == "omission")
    assert strip["events"][int(om_t / (6 * T) * 80)] == "O"
    assert "omission" in out and "restart" in out


def test_perfetto_parses_and_slices_never_overlap(recs):
    doc = json.loads(timeline.render("perfetto", recs, meta=META))
    ev = doc["traceEvents"]
    assert perfetto.overlaps(ev) == []
    names = {e["args"]["name"] for e in ev if e["ph"] == "M" and e["name"] == "thread_name"}
    assert {"CPU", "P66", "JOB SERVICER", "JOB DISPLAY", "TASK READACCS", "RUPT T5"} <= names
    assert any(n.startswith("core set") for n in names) and any(n.startswith("VAC") for n in names)
    X = [e for e in ev if e["ph"] == "X"]
    cpu = [e for e in X if e["tid"] == perfetto.TID_CPU]
    assert abs(sum(e["dur"] for e in cpu) - 6e6) < 1e-6  # 6 s of holders, in µs
    inst = [e["name"] for e in ev if e["ph"] == "i"]
    assert "RESTART" in inst and "PIPTIME" in inst and any(n.startswith("OMISSION") for n in inst)
    counters = {e["name"] for e in ev if e["ph"] == "C"}
    assert counters == {"pools", "TLOSS %", "throttle %", "stolen %"}
    pools = [e for e in ev if e["ph"] == "C" and e["name"] == "pools"]
    assert max(e["args"]["coresets"] for e in pools) == 2
    tl_c = next(e for e in ev if e["ph"] == "C" and e["name"] == "TLOSS %")
    assert tl_c["args"]["tloss"] == pytest.approx(30.0)
    b = [e for e in ev if e["ph"] == "b" and e["name"] != "sleep"]
    e_ = [e for e in ev if e["ph"] == "e" and e["name"] != "sleep"]
    assert len(b) == len(e_) == 6  # 3 SERVICER + 3 DISPLAY lifetimes
    assert doc["otherData"]["scenario"] == "fake-p66"


def test_perfetto_overlap_validator_catches_overlap():
    ev = [{"ph": "X", "pid": 1, "tid": 1, "ts": 0, "dur": 10}, {"ph": "X", "pid": 1, "tid": 1, "ts": 5, "dur": 1},
          {"ph": "X", "pid": 1, "tid": 2, "ts": 5, "dur": 1}]
    assert len(perfetto.overlaps(ev)) == 1


def parse_vcd(text):
    from vcd.reader import TokenKind, tokenize

    vars_, changes, t, scope = {}, [], 0, []
    for tok in tokenize(io.BytesIO(text.encode())):
        if tok.kind is TokenKind.SCOPE:
            scope.append(tok.scope.ident)
        elif tok.kind is TokenKind.UPSCOPE:
            scope.pop()
        elif tok.kind is TokenKind.VAR:
            vars_[tok.var.id_code] = ".".join(scope + [tok.var.reference])
        elif tok.kind is TokenKind.CHANGE_TIME:
            t = tok.time_change
        elif tok.kind is TokenKind.CHANGE_SCALAR:
            changes.append((t, vars_[tok.scalar_change.id_code], tok.scalar_change.value))
        elif tok.kind is TokenKind.CHANGE_VECTOR:
            changes.append((t, vars_[tok.vector_change.id_code], tok.vector_change.value))
        elif tok.kind is TokenKind.CHANGE_REAL:
            changes.append((t, vars_[tok.real_change.id_code], tok.real_change.value))
        elif tok.kind is TokenKind.CHANGE_STRING:
            changes.append((t, vars_[tok.string_change.id_code], tok.string_change.value))
    return vars_, changes


def test_vcd_parses_back_with_the_same_signals(recs):
    vars_, ch = parse_vcd(timeline.render("vcd", recs, meta=META))
    names = set(vars_.values())
    for want in ("lgc.cpu.holder", "lgc.cpu.level", "lgc.rupt.T5", "lgc.task.READACCS", "lgc.job.SERVICER",
                 "lgc.job.DISPLAY", "lgc.job.SERVICER_prio", "lgc.pools.coresets", "lgc.pools.vacs",
                 "lgc.tloss_pct", "lgc.throttle_pct", "lgc.event.alarm", "lgc.event.omission",
                 "lgc.event.piptime", "lgc.event.p66_pass"):
        assert want in names, want
    times = [c[0] for c in ch]
    assert times == sorted(times)
    holders = [(t, v) for t, n, v in ch if n == "lgc.cpu.holder" and t > 0]
    first_servicer = next(t for t, v in holders if v == "SERVICER")
    dispatch = next(r[0] for r in recs if r[1] == "hold" and r[2] == "SERVICER")
    assert first_servicer == vcd.ns(dispatch)
    states = {v for t, n, v in ch if n == "lgc.job.DISPLAY"}
    assert {"run", "ready", "sleep"} <= states
    prios = [v for t, n, v in ch if n == "lgc.job.SERVICER_prio"]
    assert 0o21 in prios and 0o23 in prios
    assert any(n == "lgc.event.p66_pass" and v.startswith("omitted") for t, n, v in ch)
    assert vcd.ns(T) == 1_000_000_000 and vcd.ns(1) == 977


def test_csv_reads_back_exactly(recs):
    out = timeline.render("csv", recs)
    assert out.splitlines()[0].split(",")[:4] == ["tick", "t_s", "kind", "name"]
    back = csvfmt.read(out)
    assert back == [(t, k, n, tuple(tuple(x) if isinstance(x, list) else x for x in d)) for t, k, n, d in recs]


def test_csv_tricky_strings_round_trip():
    recs = [(1, "crew", "ROD", ("42",)), (2, "crew", "ROD", ("",)), (3, "crew", "x", ("true",)),
            (4, "crew", "x", ('a "q", b',)), (5, "display", "DSP", (7, "60")), (6, "restart", "R", ((2, 5),))]
    assert csvfmt.read(csvfmt.render(recs)) == recs


def test_csv_window():
    recs = fake_runner.synth_trace(10.0, 2)
    back = csvfmt.read(timeline.render("csv", recs, T, 2 * T))
    assert back and all(T <= r[0] <= 2 * T for r in back)
    assert len(back) == sum(1 for r in recs if T <= r[0] <= 2 * T)


class _HP(HTMLParser):
    def __init__(self):
        super().__init__()
        self.tags, self.data_json, self._in, self.external = [], None, None, []

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        self.tags.append(tag)
        for k in ("src", "href"):
            if a.get(k):
                self.external.append(a[k])
        if tag == "link":
            self.external.append(str(a))
        if tag == "script" and a.get("id") == "tl-data":
            self._in = []

    def handle_data(self, d):
        if self._in is not None:
            self._in.append(d)

    def handle_endtag(self, tag):
        if tag == "script" and self._in is not None:
            self.data_json = json.loads("".join(self._in))
            self._in = None


def test_html_is_self_contained_and_holds_the_data(recs):
    out = timeline.render("html", recs, meta=META)
    hp = _HP()
    hp.feed(out)
    assert hp.external == []
    assert "Content-Security-Policy" in out and "default-src 'none'" in out
    d = hp.data_json
    tl = model.build(recs)
    labels = [r["label"] for r in d["rows"]]
    assert labels[0] == "CPU" and "SERVICER" in labels and "TASK READACCS" in labels
    assert len(d["rows"][0]["slices"]) == len(tl.cpu)
    assert len(d["passes"]) == len(tl.passes) and any("omitted" in p["outcome"] for p in d["passes"])
    assert {(p["old"], p["new"]) for p in d["prio"]} >= {("20", "21"), ("21", "23")}
    assert "P66 pass outcomes" in out and "Job priority changes" in out
    assert out.count("<tr") == 3 + len(d["passes"]) + len(d["prio"]) + len(d["alarms"])


def _chromium():
    for n in ("chromium", "chromium-browser", "google-chrome"):
        p = shutil.which(n)
        if p:
            return p
    return None


@pytest.mark.skipif(_chromium() is None, reason="no chromium on this machine "
                    "(CI installs it: apt-get install -y chromium)")
def test_html_renders_in_headless_chromium(recs, tmp_path):
    f = tmp_path / "t.html"
    f.write_text(timeline.render("html", recs, meta=META))
    flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync",
             f"--user-data-dir={tmp_path / 'profile'}", "--window-size=1200,900"]
    r = subprocess.run([_chromium(), *flags, "--dump-dom", f.as_uri()], capture_output=True, text=True,
                       timeout=120)
    dom = r.stdout
    assert 'data-rendered="' in dom, r.stderr[-2000:]
    n = int(dom.split('data-rendered="', 1)[1].split('"', 1)[0] or 0)
    assert n > 50  # the script ran and drew the Gantt
    assert dom.count("<rect") + dom.count("<circle") == n  # what it counted is in the DOM
    passes = len(model.build(recs).passes)
    assert dom.count("<circle") == passes
    shot = tmp_path / "shot.png"
    r = subprocess.run([_chromium(), *flags, f"--screenshot={shot}", f.as_uri()], capture_output=True,
                       timeout=120, cwd=tmp_path)
    assert shot.exists() and shot.read_bytes()[:4] == b"\x89PNG"
    import matplotlib.image as mpimg
    img = mpimg.imread(shot)
    assert img[..., :3].std() > 0.05  # not a blank page


def test_nan_values_do_not_break_json_outputs():
    recs = fake_runner.synth_trace(20.0, 0)
    recs = [(t, k, n, (d[0], float("nan"), d[2])) if k == "throttle" else (t, k, n, d) for t, k, n, d in recs]
    doc = json.loads(timeline.render("perfetto", recs))
    thr = [e for e in doc["traceEvents"] if e["ph"] == "C" and e["name"] == "throttle %"]
    assert thr and all("throttle" not in e["args"] or e["args"]["throttle"] is None for e in thr)
    hp = _HP()
    hp.feed(timeline.render("html", recs))
    assert hp.data_json["rows"]


def test_text_window_shorter_than_the_strip(recs):
    tl = model.build(recs, 2 * T, 2 * T + 30)
    out = text.render(tl)
    row = next(l for l in out.splitlines() if l.startswith("CPU "))
    assert len(row.split("|")[1]) == 30  # one column per tick, no empty columns
    assert " " not in row.split("|")[1]
