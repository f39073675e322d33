"""One self-contained HTML file: no network, no CDN; inline CSS, JS and SVG.

A zoomable Gantt of the interval (mouse wheel zooms around the pointer, drag pans, buttons zoom
and reset) with rows for the CPU, the stolen time (counter cycles, TLOSS: one slice per burst of the
discrete model, else one per stretch of the smooth model, its height the stolen fraction),
interrupts, tasks and jobs (one lane per job instance alive at the same time: two SERVICERs
overlapping get "SERVICER" and "SERVICER (2)") and marker rows for events, P66 passes and PRIOCHNG;
below it, static tables of the P66 pass outcomes, the job priority changes and the alarms.  Every
colour of the legend is a different colour.  The data are embedded as JSON in
``<script type="application/json" id="tl-data">``.  A Content-Security-Policy forbids every
network fetch.  When the script has drawn the Gantt it sets ``data-rendered`` on ``<body>`` to the
number of slices drawn.
"""
from __future__ import annotations

import html
import json

from executive.clock import TICKS_PER_SECOND

from ..results import finite
from .model import Timeline, cpu_class, first_seen_order


def _instance_lanes(segs) -> list[list]:
    """The segments of one job name split into lanes so that instances alive at the same time never
    share one: each instance (job id) takes the lowest lane free from its first segment on."""
    by: dict = {}
    for seg in segs:
        by.setdefault(seg[3], []).append(seg)
    lanes: list[list] = []
    ends: list[int] = []
    for jid in sorted(by, key=lambda j: (min(x[0] for x in by[j]), str(j))):
        ss = sorted(by[jid])
        start, end = ss[0][0], max(x[1] for x in ss)
        i = next((i for i, e in enumerate(ends) if e <= start), None)
        if i is None:
            lanes.append([])
            ends.append(0)
            i = len(lanes) - 1
        lanes[i].extend(ss)
        ends[i] = end
    return [sorted(lane) for lane in lanes]


def data(tl: Timeline, meta: dict | None = None) -> dict:
    S = TICKS_PER_SECOND
    rows = []
    rows.append({"label": "CPU", "slices": [[s / S, e / S, cpu_class(n, lv), f"{n} (level {lv})"]
                                            for s, e, n, lv, _ in tl.cpu]})
    if tl.tloss_model is not None:
        burst = tl.stolen_kind == "bursts"
        rows.append({"label": "STOLEN", "slices": [
            [s / S, e / S, "stolen",
             "stolen (burst)" if burst and f == 1.0 else f"stolen {100 * f:.4g} % of the time", f]
            for s, e, f in tl.stolen]})
    for v in sorted(tl.rupts):
        rows.append({"label": f"RUPT {v}", "slices": [[s / S, e / S, "rupt", v] for s, e in tl.rupts[v]]})
    for n in first_seen_order(tl.tasks):
        rows.append({"label": f"TASK {n}", "slices": [[s / S, e / S, "task", n] for s, e in tl.tasks[n]]})
    for n in first_seen_order(tl.jobs):
        for k, lane in enumerate(_instance_lanes(tl.jobs[n])):
            rows.append({"label": n if k == 0 else f"{n} ({k + 1})",
                         "slices": [[s / S, e / S, st, f"{n} #{jid} {st}"] for s, e, st, jid in lane]})
    marks = []
    for t, kind, name, f in tl.instants:
        if kind in ("alarm", "restart", "touchdown", "omission", "piptime"):
            marks.append([t / S, kind, f"{kind} {name}".strip()])
    passes = [{"t_s": p["tick"] / S, "job_id": p["job_id"], "elapsed_cs": p["elapsed_cs"],
               "outcome": ("omitted, 01466" if p["alarm"] else "omitted") if p["omitted"]
               else ("ok" if p["ok"] else "late"), "old_cntthrot": p["old_cntthrot"]} for p in tl.passes]
    prio = [{"t_s": p["tick"] / S, "job_id": p["job_id"], "name": p["name"],
             "old": None if p["old"] is None else f"{p['old']:o}" if isinstance(p["old"], int) else str(p["old"]),
             "new": f"{p['new']:o}" if isinstance(p["new"], int) else str(p["new"])} for p in tl.prio_changes]
    alarms = [{"t_s": t / S, "code": name, "how": f.get("how")} for t, k, name, f in tl.instants if k == "alarm"]
    return {"meta": meta or {}, "t0": tl.t0 / S, "t1": tl.t1 / S, "rows": rows, "marks": marks,
            "passes": passes, "prio": prio, "alarms": alarms}


CSS = """
body{font:13px/1.35 system-ui,sans-serif;margin:12px;color:#222}
h1{font-size:17px;margin:0 0 4px} h2{font-size:15px;margin:18px 0 6px}
#bar button{margin-right:4px} #gantt{border:1px solid #bbb;width:100%;user-select:none;cursor:grab}
table{border-collapse:collapse} td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}
th{background:#f1f1f1} td.l{text-align:left} .omitted{background:#fde2c8} .alarm{background:#f9c0c0}
.legend span{display:inline-block;margin-right:10px} .legend i{display:inline-block;width:12px;height:10px;margin-right:3px}
.scroll{max-height:320px;overflow:auto;display:inline-block} .note{max-width:60em;color:#444;margin:2px 0 6px}
"""

COLORS = {"run": "#2b7bd6", "ready": "#c9daf0", "sleep": "#e8e0a8", "job": "#1b3f8b", "exec": "#8e44ad",
          "rupt": "#d35400", "task": "#f0a030", "dap": "#16a085", "idle": "#e4e4e4", "stolen": "#5d4037"}
"""Slice colours: job states (run, ready, sleep) and CPU holders (job, exec, rupt, task, dap, idle),
and the stolen time."""
MARK_COLORS = {"alarm": "#c0392b", "restart": "#000000", "touchdown": "#27ae60", "omission": "#d81b60",
               "piptime": "#7f8c8d"}
"""Marker colours; a P66 pass is drawn green (ok), in the omission colour (omitted) or the alarm's."""
LEGEND = {"run": "job running", "ready": "job ready", "sleep": "job sleeping", "job": "CPU: a job",
          "exec": "CPU: Executive", "rupt": "CPU: interrupt", "task": "CPU: waitlist task", "dap": "CPU: DAP jask",
          "idle": "CPU: idle (DUMMYJOB)", "stolen": "stolen (TLOSS; height = fraction)",
          "alarm": "alarm", "restart": "restart", "touchdown": "touchdown", "omission": "P66 pass omitted",
          "piptime": "PIPTIME"}
"""The legend's words for each colour."""
ELAPSED_NOTE = ("elapsed (cs): TIME1 - PIPTIME at the pass's lateness test, in centiseconds (1 cs = 10 ms): "
                "how long after its PIPA read (READACCS) the P66 pass reached the 2LATE466 test.  A revision "
                "with the test omits the pass when this exceeds its pad-loaded limit; one without it "
                "(LM131R1) never omits.")
"""What the P66 table's 'elapsed (cs)' column is."""

JS = r"""
(function(){
const D=JSON.parse(document.getElementById('tl-data').textContent);
const C=%COLORS%, M=%MARKS%;
const NS='http://www.w3.org/2000/svg';
const svg=document.getElementById('gantt');
const LW=150, RH=16, TOP=26;
const rows=D.rows, nmark=3;
const H=TOP+(rows.length+nmark)*RH+8;
svg.setAttribute('height',H);
let v0=D.t0, v1=Math.max(D.t1, D.t0+1e-6);
function el(n,a,p){const e=document.createElementNS(NS,n);for(const k in a)e.setAttribute(k,a[k]);(p||svg).appendChild(e);return e;}
function draw(){
  while(svg.firstChild)svg.removeChild(svg.firstChild);
  const W=Math.max(300,svg.clientWidth||svg.parentNode.clientWidth||1000), PW=W-LW-10;
  svg.setAttribute('width',W);
  const x=t=>LW+(t-v0)/(v1-v0)*PW;
  let drawn=0;
  // time axis
  const span=v1-v0, raw=span/8, p10=Math.pow(10,Math.floor(Math.log10(raw)));
  const step=[1,2,5,10].map(m=>m*p10).find(s=>s>=raw)||raw;
  for(let t=Math.ceil(v0/step)*step;t<=v1+1e-12;t+=step){
    const X=x(t); el('line',{x1:X,x2:X,y1:TOP-4,y2:H-6,stroke:'#eee'});
    const tx=el('text',{x:X,y:TOP-8,'font-size':10,'text-anchor':'middle',fill:'#555'});
    tx.textContent=(+t.toFixed(6))+' s';
  }
  const labels=['events','P66 passes','PRIOCHNG'].concat(rows.map(r=>r.label));
  labels.forEach((l,i)=>{const t=el('text',{x:4,y:TOP+i*RH+12,'font-size':11});t.textContent=l.length>22?l.slice(0,21)+'…':l;});
  // marker rows
  D.marks.forEach(m=>{ if(m[0]<v0||m[0]>v1)return;
    const row=(m[1]==='omission'||m[1]==='piptime')?1:0, X=x(m[0]);
    const r=el('rect',{x:X-1,y:TOP+row*RH+2,width:2,height:RH-4,fill:M[m[1]]||'#000'});
    el('title',{},r).textContent=m[2]+' at '+m[0].toFixed(4)+' s'; drawn++; });
  D.passes.forEach(p=>{ if(p.t_s<v0||p.t_s>v1)return;
    const c=p.outcome==='ok'?M.touchdown:(p.outcome.indexOf('01466')>=0?M.alarm:M.omission);
    const r=el('circle',{cx:x(p.t_s),cy:TOP+RH+RH/2,r:3,fill:c});
    el('title',{},r).textContent='P66 pass '+p.outcome+' at '+p.t_s.toFixed(4)+' s'; drawn++; });
  D.prio.forEach(p=>{ if(p.t_s<v0||p.t_s>v1||p.old===null)return;
    const r=el('rect',{x:x(p.t_s)-1,y:TOP+2*RH+3,width:2,height:RH-6,fill:'#8e44ad'});
    el('title',{},r).textContent=p.name+' #'+p.job_id+' PRIO '+p.old+' -> '+p.new+' at '+p.t_s.toFixed(4)+' s'; drawn++; });
  rows.forEach((row,i)=>{
    const y=TOP+(i+nmark)*RH+2; let last=null;
    for(const s of row.slices){
      if(s[1]<v0||s[0]>v1)continue;
      const a=Math.max(x(s[0]),LW), b=Math.min(x(s[1]),LW+PW);
      // a stolen slice's height is its stolen fraction; merged stolen slices (bursts closer than
      // half a pixel) are drawn at the mean fraction of the span they cover
      const stolen=s[2]==='stolen', h=(s.length>4?s[4]:1)*(RH-4);
      if(last&&last.c===s[2]&&(stolen||last.h===h)&&a-last.b<0.5){
        last.cov+=Math.max(0,b-a)*h; last.b=Math.max(last.b,b);
        last.r.setAttribute('width',Math.max(0.5,last.b-last.a));
        if(stolen){const hh=Math.max(0.5,Math.min(RH-4,last.cov/Math.max(1e-9,last.b-last.a)));
          last.r.setAttribute('height',hh); last.r.setAttribute('y',y+(RH-4)-hh);}
        continue;}
      const r=el('rect',{x:a,y:y+(RH-4)-h,width:Math.max(0.5,b-a),height:Math.max(0.5,h),fill:C[s[2]]||'#999'});
      el('title',{},r).textContent=s[3]+': '+s[0].toFixed(6)+'–'+s[1].toFixed(6)+' s';
      last={a:a,b:b,c:s[2],h:h,cov:Math.max(0,b-a)*h,r:r}; drawn++;
    }
  });
  document.getElementById('win').textContent=v0.toFixed(4)+' s – '+v1.toFixed(4)+' s';
  document.body.setAttribute('data-rendered',String(drawn));
}
function zoom(f,c){const W=svg.clientWidth||1000, PW=W-LW-10;
  const tc=c===undefined?(v0+v1)/2:v0+(c-LW)/PW*(v1-v0);
  let a=tc-(tc-v0)*f, b=tc+(v1-tc)*f; if(b-a<1e-6)return;
  v0=Math.max(D.t0,a); v1=Math.min(Math.max(D.t1,D.t0+1e-6),b); draw();}
svg.addEventListener('wheel',e=>{e.preventDefault();zoom(e.deltaY<0?0.8:1.25,e.offsetX);},{passive:false});
let drag=null;
svg.addEventListener('mousedown',e=>{drag={x:e.clientX,v0:v0,v1:v1};});
window.addEventListener('mouseup',()=>{drag=null;});
window.addEventListener('mousemove',e=>{if(!drag)return;const PW=(svg.clientWidth||1000)-LW-10;
  let dt=-(e.clientX-drag.x)/PW*(drag.v1-drag.v0), a=drag.v0+dt, b=drag.v1+dt;
  if(a<D.t0){b+=D.t0-a;a=D.t0;} if(b>D.t1){a-=b-D.t1;b=D.t1;} v0=Math.max(D.t0,a); v1=b; draw();});
document.getElementById('zin').onclick=()=>zoom(0.5);
document.getElementById('zout').onclick=()=>zoom(2);
document.getElementById('zreset').onclick=()=>{v0=D.t0;v1=Math.max(D.t1,D.t0+1e-6);draw();};
window.addEventListener('resize',draw);
draw();
})();
"""


def _table(headers, rows, cls=None) -> str:
    h = "".join(f"<th>{html.escape(x)}</th>" for x in headers)
    body = []
    for i, r in enumerate(rows):
        c = f' class="{cls[i]}"' if cls and cls[i] else ""
        body.append(f"<tr{c}>" + "".join(
            f'<td{" class=l" if isinstance(v, str) else ""}>{html.escape("" if v is None else str(v))}</td>'
            for v in r) + "</tr>")
    return f'<div class="scroll"><table><tr>{h}</tr>{"".join(body)}</table></div>'


def render(tl: Timeline, meta: dict | None = None) -> str:
    d = data(tl, meta)
    meta = meta or {}
    title = " / ".join(str(meta[k]) for k in ("scenario", "program") if meta.get(k)) or "LGC timeline"
    if meta.get("tloss_words"):
        title += f", {meta['tloss_words']}"
    elif meta.get("tloss_percent") is not None:
        title += f", TLOSS {meta['tloss_percent']} %"
    payload = json.dumps(finite(d), separators=(",", ":"), sort_keys=True, allow_nan=False).replace("</", "<\\/")
    js = JS.replace("%COLORS%", json.dumps(COLORS)).replace("%MARKS%", json.dumps(MARK_COLORS))
    legend = "".join(f'<span><i style="background:{c}"></i>{html.escape(LEGEND.get(k, k))}</span>'
                     for k, c in {**COLORS, **MARK_COLORS}.items())
    passes = _table(["t (s)", "job", "elapsed (cs)", "outcome", "old CNTTHROT"],
                    [[f"{p['t_s']:.4f}", p["job_id"], p["elapsed_cs"], p["outcome"], p["old_cntthrot"]]
                     for p in d["passes"]],
                    ["alarm" if "01466" in p["outcome"] else "omitted" if "omitted" in p["outcome"] else ""
                     for p in d["passes"]])
    prio = _table(["t (s)", "job", "id", "old PRIO", "new PRIO"],
                  [[f"{p['t_s']:.4f}", p["name"], p["job_id"], p["old"] if p["old"] is not None else "(new)", p["new"]]
                   for p in d["prio"]])
    alarms = _table(["t (s)", "code", "how"], [[f"{a['t_s']:.4f}", a["code"], a["how"]] for a in d["alarms"]])
    n_om = sum(1 for p in d["passes"] if "omitted" in p["outcome"])
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:">
<title>{html.escape(title)}</title><style>{CSS}</style></head>
<body data-rendered="">
<h1>{html.escape(title)}</h1>
<div>interval <span id="win">{d['t0']:.4f} s – {d['t1']:.4f} s</span> · {len(d['passes'])} P66 lateness tests,
{n_om} omitted · {len(d['alarms'])} alarms · wheel to zoom, drag to pan</div>
<div id="bar"><button id="zin">zoom in</button><button id="zout">zoom out</button><button id="zreset">reset</button></div>
<div class="legend">{legend}</div>
<svg id="gantt" xmlns="http://www.w3.org/2000/svg" width="1000" height="100"></svg>
<noscript><p>The Gantt chart needs JavaScript; the tables below do not.</p></noscript>
<h2>P66 pass outcomes</h2><p class="note">{html.escape(ELAPSED_NOTE)}</p>{passes}
<h2>Job priority changes</h2>{prio}
<h2>Alarms</h2>{alarms}
<script type="application/json" id="tl-data">{payload}</script>
<script>{js}</script>
</body></html>
"""
