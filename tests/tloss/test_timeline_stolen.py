"""Stolen time (TLOSS) drawn in every timeline format, for a discrete-bursts run and a constant run;
and the HTML fixes of issue 12 (distinct colours, one lane per overlapping job instance, the
'elapsed (cs)' note).

The runs: apollo13-p66 for 4 s with the detail trace, bursts of 128 MCT (1,536 ticks) every 10 ms
(10,240 ticks) from 3 ms (3,072 ticks): 15 % stolen; and constant 25 %.
"""
from __future__ import annotations

import json
import re
import shutil
import subprocess
from html.parser import HTMLParser

import pytest

from executive.trace import Trace
from tloss import runner, timeline
from tloss.recording import trace_header
from tloss.timeline import html, model, perfetto

T = 1_024_000
BURSTS = {"bursts": {"mct": 128, "period_ms": 10.0, "phase_ms": 3.0}}
B, PERIOD, PHASE = 128 * 12, 10_240, 3_072
W0, W1 = 3 * T, 3 * T + T // 10          # a 0.1-s window: 10 bursts, from 3,075,072 every 10,240


def _run(tloss_model):
    cfg = runner.build_config("apollo13-p66", duration_s=4.0, tloss_model=tloss_model)
    tr = Trace(detail=True)
    summary = runner.run(cfg, trace=tr)
    return tr.records, trace_header(cfg, summary)


@pytest.fixture(scope="module")
def bursts():
    return _run(BURSTS)


@pytest.fixture(scope="module")
def constant():
    return _run({"percent": 25.0})


def _bursts_in_window():
    k0 = -(-(W0 - PHASE) // PERIOD)
    starts = [PHASE + k * PERIOD for k in range(k0, k0 + 20) if PHASE + k * PERIOD < W1]
    return [(s, min(s + B, W1), 1.0) for s in starts]


def test_model_rebuilds_the_bursts_from_the_header(bursts):
    records, header = bursts
    tl = model.build(records, W0, W1, tloss=header["checker"]["tloss"])
    assert tl.stolen_kind == "bursts" and tl.stolen_source == "header"
    assert tl.stolen == _bursts_in_window() and len(tl.stolen) == 10
    # the rebuilt model agrees with the machine's own ledger: the 2-4 s window's STOLEN ticks
    (ledger,) = [r[3][1] for r in records if r[1] == "cpu" and r[2] == "STOLEN" and r[3][2:] == (2 * T, 4 * T)]
    whole = model.build(records, 2 * T, 4 * T, tloss=header["checker"]["tloss"])
    assert sum(e - s for s, e, _ in whole.stolen) == whole.stolen_ticks(2 * T, 4 * T) == ledger


def test_without_the_header_bursts_are_their_mean_fraction(bursts):
    records, _ = bursts
    tl = model.build(records, W0, W1)
    assert tl.stolen_kind == "smooth" and tl.stolen_source == "records"
    assert len(tl.stolen) == 1 and tl.stolen[0][:2] == (W0, W1)
    assert tl.stolen[0][2] == pytest.approx(0.15, abs=1e-4)


def test_render_takes_the_model_on_its_own(bursts):
    """``timeline.render(..., tloss=desc)``: the description without a header (what `tloss timeline`
    can pass for a run it makes itself)."""
    records, header = bursts
    d = _html_data(timeline.render("html", records, W0, W1, meta={"scenario": "x"},
                                   tloss=header["checker"]["tloss"]))
    assert len(next(r for r in d["rows"] if r["label"] == "STOLEN")["slices"]) == 10


def test_constant_is_one_stretch_of_its_fraction(constant):
    records, header = constant
    tl = model.build(records, W0, W1, tloss=header["checker"]["tloss"])
    assert tl.stolen_kind == "smooth" and tl.stolen == [(W0, W1, 0.25)]


def _strip(out, label):
    return next(l for l in out.splitlines() if l.startswith(f"{label:<16} |")).split("|")[1]


def test_text_has_a_stolen_row_showing_bursts(bursts, constant):
    out = timeline.render("text", bursts[0], W0, W1, meta=bursts[1])
    row = _strip(out, "STOLEN")
    assert len(row) == 80                                   # 1,280 ticks a column
    groups = re.findall(r"[^ ]+", row)
    assert len(groups) == 10                                # ten bursts, blank between
    assert all(c in "0123456789#" for g in groups for c in g)
    assert "S" in _strip(out, "CPU")                         # the CPU row shows the stolen columns
    assert "stolen time: bursts of 128 MCT every 10240 ticks (15 %), from the trace header" in out
    out = timeline.render("text", constant[0], W0, W1, meta=constant[1])
    assert _strip(out, "STOLEN") == "2" * 80                # 25 %: two tenths in every column
    assert "S" not in _strip(out, "CPU")


class _Data(HTMLParser):
    def __init__(self):
        super().__init__()
        self.data, self._in = None, False

    def handle_starttag(self, tag, attrs):
        self._in = tag == "script" and dict(attrs).get("id") == "tl-data"

    def handle_data(self, d):
        if self._in:
            self.data = json.loads(d)
            self._in = False


def _html_data(out):
    p = _Data()
    p.feed(out)
    return p.data


def test_html_has_a_stolen_lane_and_legend_entry(bursts, constant):
    out = timeline.render("html", bursts[0], W0, W1, meta=bursts[1])
    d = _html_data(out)
    labels = [r["label"] for r in d["rows"]]
    assert labels[:2] == ["CPU", "STOLEN"]
    sl = d["rows"][1]["slices"]
    assert [(round(s[0] * T), round(s[1] * T), s[4]) for s in sl] == _bursts_in_window()
    assert all(s[2] == "stolen" and s[3] == "stolen (burst)" for s in sl)
    assert f'background:{html.COLORS["stolen"]}"></i>stolen (TLOSS; height = fraction)' in out
    d = _html_data(timeline.render("html", constant[0], W0, W1, meta=constant[1]))
    (s,) = d["rows"][1]["slices"]
    assert s[2:] == ["stolen", "stolen 25 % of the time", 0.25]


def test_perfetto_has_a_stolen_track_and_counter(bursts, constant):
    ev = json.loads(timeline.render("perfetto", bursts[0], W0, W1, meta=bursts[1]))["traceEvents"]
    names = {e["tid"]: e["args"]["name"] for e in ev if e["ph"] == "M" and e["name"] == "thread_name"}
    assert names[perfetto.TID_STOLEN] == "STOLEN"
    xs = [e for e in ev if e["ph"] == "X" and e["tid"] == perfetto.TID_STOLEN]
    assert [(e["ts"], e["dur"]) for e in xs] == [(perfetto.us(s), perfetto.us(e) - perfetto.us(s))
                                                 for s, e, _ in _bursts_in_window()]
    assert {e["name"] for e in xs} == {"STOLEN"} and perfetto.overlaps(ev) == []
    c = [e["args"]["stolen"] for e in ev if e["ph"] == "C" and e["name"] == "stolen %"]
    assert c == [0.0] + [100.0, 0.0] * 10
    ev = json.loads(timeline.render("perfetto", constant[0], W0, W1, meta=constant[1]))["traceEvents"]
    (x,) = [e for e in ev if e["ph"] == "X" and e["tid"] == perfetto.TID_STOLEN]
    assert x["name"] == "STOLEN 25 %" and x["args"] == {"fraction": 0.25}
    c = [e["args"]["stolen"] for e in ev if e["ph"] == "C" and e["name"] == "stolen %"]
    assert c == [25.0, 0.0]


def test_vcd_has_a_stolen_signal(bursts, constant):
    out = timeline.render("vcd", bursts[0], W0, W1, meta=bursts[1])
    ident = re.search(r"\$var real 64 (\S+) stolen_pct \$end", out).group(1)
    changes = re.findall(rf"^r(\S+) {re.escape(ident)}$", out, re.M)
    assert changes[0] == "0" and changes[1:] == ["100", "0"] * 10
    out = timeline.render("vcd", constant[0], W0, W1, meta=constant[1])
    ident = re.search(r"\$var real 64 (\S+) stolen_pct \$end", out).group(1)
    assert re.findall(rf"^r(\S+) {re.escape(ident)}$", out, re.M)[1:] == ["25", "0"]


def test_run_trace_html_draws_bursts(tmp_path, capsys):
    """Through the CLI: `tloss run --trace x.html` renders with the header, so bursts are bursts."""
    from tloss import cli

    from pathlib import Path

    import tloss

    src = (Path(tloss.__file__).parent / "scenarios" / "apollo13-p66.toml").read_text()
    assert "percent = 0.0" in src and "duration_s = 120.0" in src
    f = tmp_path / "b.toml"
    f.write_text(src.replace("percent = 0.0", "bursts = { mct = 128, period_ms = 10.0, phase_ms = 3.0 }")
                 .replace("duration_s = 120.0", "duration_s = 4.0"))
    out = tmp_path / "b.html"
    assert cli.main(["run", "--scenario", str(f), "--trace", str(out)]) == 0
    d = _html_data(out.read_text())
    stolen = next(r for r in d["rows"] if r["label"] == "STOLEN")["slices"]
    assert len(stolen) == (4 * T - PHASE) // PERIOD + 1 and {s[3] for s in stolen} == {"stolen (burst)"}


# --- the HTML fixes ----------------------------------------------------------------------------------

def test_html_colours_are_all_different():
    colours = list(html.COLORS.values()) + list(html.MARK_COLORS.values())
    assert len(set(c.lower() for c in colours)) == len(colours)
    assert html.COLORS["run"] != html.COLORS["job"] and html.COLORS["task"] != html.MARK_COLORS["omission"]
    assert set(html.LEGEND) == set(html.COLORS) | set(html.MARK_COLORS)


def _two_servicers():
    """SERVICER #1 lives 0-300, #2 100-400 (overlapping #1), #3 500-600 (after both)."""
    r = []
    for jid, born, died in ((1, 0, 300), (2, 100, 400), (3, 500, 600)):
        r.append((born, "job_new", "SERVICER", (jid, jid, 1, 0o20, 0)))
        r.append((died, "job_end", "SERVICER", (jid,)))
    r += [(0, "hold", "SERVICER", (3, 1)), (100, "hold", "SERVICER", (3, 2)), (200, "hold", "SERVICER", (3, 1)),
          (300, "hold", "SERVICER", (3, 2)), (400, "hold", "DUMMYJOB", (4, -1)), (500, "hold", "SERVICER", (3, 3)),
          (600, "hold", "DUMMYJOB", (4, -1)), (700, "account", "", (500, 200, 0, 700))]
    return sorted(r, key=lambda x: x[0])


def test_html_overlapping_instances_get_their_own_lanes():
    d = html.data(model.build(_two_servicers()))
    lanes = {r["label"]: r["slices"] for r in d["rows"] if r["label"].startswith("SERVICER")}
    assert list(lanes) == ["SERVICER", "SERVICER (2)"]
    ids = {k: {s[3].split("#")[1].split()[0] for s in v} for k, v in lanes.items()}
    assert ids == {"SERVICER": {"1", "3"}, "SERVICER (2)": {"2"}}
    for v in lanes.values():                          # within a lane nothing overlaps
        assert all(a[1] <= b[0] for a, b in zip(v, v[1:]))


def test_html_explains_elapsed_cs(constant):
    out = timeline.render("html", constant[0], W0, W1, meta=constant[1])
    assert "elapsed (cs): TIME1 - PIPTIME at the pass&#x27;s lateness test, in centiseconds" in out


NODE = shutil.which("node") or shutil.which("nodejs")
SHIM = r"""
const fs=require('fs'); const page=fs.readFileSync(process.argv[1],'utf8');
const data=page.match(/<script type="application\/json" id="tl-data">([\s\S]*?)<\/script>/)[1];
const js=page.match(/<script>([\s\S]*?)<\/script>\s*<\/body>/)[1];
function El(t){this.tag=t;this.attrs={};this.children=[];this.textContent='';this.parentNode=null;}
El.prototype.setAttribute=function(k,v){this.attrs[k]=String(v);};
El.prototype.appendChild=function(c){c.parentNode=this;this.children.push(c);return c;};
El.prototype.removeChild=function(c){this.children.splice(this.children.indexOf(c),1);return c;};
Object.defineProperty(El.prototype,'firstChild',{get(){return this.children[0]||null;}});
El.prototype.addEventListener=function(){};
const svg=new El('svg'); svg.clientWidth=+process.argv[2]; const body=new El('body');
const els={'tl-data':{textContent:data},gantt:svg,win:new El('span'),zin:new El('b'),zout:new El('b'),zreset:new El('b')};
global.document={getElementById:i=>els[i],createElementNS:(n,t)=>new El(t),body:body};
global.window={addEventListener(){}};
new Function(js)();
const rects=svg.children.filter(c=>c.tag==='rect').map(c=>c.attrs);
console.log(JSON.stringify({rendered:+body.attrs['data-rendered'],rects:rects,
  circles:svg.children.filter(c=>c.tag==='circle').length}));
"""


@pytest.mark.skipif(NODE is None, reason="no node.js on this machine")
@pytest.mark.parametrize("case", ["bursts", "constant", "bursts-whole-run", "bursts-narrow"])
def test_html_script_draws_the_stolen_lane(case, bursts, constant, tmp_path):
    """The page's script, run by node on a minimal DOM: it draws every slice it counts, the stolen
    lane in the stolen colour, a burst at full lane height (12 px) and 25 % at a quarter of it.  The
    whole 4-s run on 1,000 pixels still shows its 400 bursts one by one (2.5 px apart); on 140
    pixels (0.35 px apart) bursts closer than half a pixel merge into bars at their mean height,
    15 % of 12 px (never a full-height bar that would say 100 %)."""
    records, header = constant if case == "constant" else bursts
    f = tmp_path / "t.html"
    window = (W0, W1) if case in ("bursts", "constant") else (None, None)
    f.write_text(timeline.render("html", records, *window, meta=header))
    width = "300" if case == "bursts-narrow" else "1160"      # the plot is 160 px narrower
    r = subprocess.run([NODE, "-e", SHIM, str(f), width], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr[-2000:]
    got = json.loads(r.stdout)
    assert got["rendered"] == len(got["rects"]) + got["circles"] > 20
    stolen = [a for a in got["rects"] if a["fill"] == html.COLORS["stolen"]]
    if case == "bursts":
        assert len(stolen) == 10 and {float(a["height"]) for a in stolen} == {12.0}
    elif case == "bursts-whole-run":
        assert len(stolen) == 400 and {float(a["height"]) for a in stolen} == {12.0}
    elif case == "bursts-narrow":
        assert 0 < len(stolen) < 40
        widths = [float(a["width"]) for a in stolen]
        mean = sum(float(a["height"]) * w for a, w in zip(stolen, widths)) / sum(widths)
        assert mean == pytest.approx(0.15 * 12, rel=0.1)
    else:
        assert len(stolen) == 1 and float(stolen[0]["height"]) == 3.0
