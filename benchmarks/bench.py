"""Speed benchmark (issue 6): the emulator against a bare SimPy loop, in the same process and machine.

Run: ``.venv/bin/python benchmarks/bench.py [--json] [--reps N] [--quick]``.

Rows (wall times are the best of ``--reps`` repetitions, in this process):

- bare SimPy baseline: cost per event of (a) 10 processes each yielding ``env.timeout`` and (b) a bare
  ``Timeout`` + callback chain (the style the emulator itself uses: no SimPy processes);
- the benchmark descent: scenario attitude-hold-rod at 10 % constant TLOSS, the after-touchdown time
  stretched so it simulates ~120 s; wall time with tracing off (``Trace(detail=False)``) and on;
- emulator cost per event: that wall time (tracing off) / SimPy events processed (counted in a separate
  run: the machine's ``events_run``, or by wrapping ``env.step`` before it had one), as a ratio to the bare events;  events per simulated second;
- bare-equivalent events per simulated second (issue 14): the descent's CPU time per simulated second
  (tracing off) / the bare ``Timeout`` + callback event's CPU time, measured in the same run
  (``bare_equiv_events_per_sim_s``; target <= 380);
- where the time goes (``share_dap``, ``share_plant``, ``share_rest``): one more descent with
  benchmark-only wrappers that accumulate ``time.perf_counter`` spent inside ``guidance.dap.dap_pass``
  (the DAP's pass: the law the T5 jask computes) and inside ``guidance.plant.lm.LM.advance`` (the plant
  brought up to the machine's instant, outermost calls only), as fractions of that run's wall time;
  the rest is the Executive, the interrupt and job code and SimPy.  Each share times the bare-equivalent
  figure gives that part's bare-equivalent events per simulated second (``bare_equiv_by_part``).  The
  wrappers cost about a microsecond per call, so the shares are estimates (within ~2 %), not a profile;
- the real DAP as a whole (``share_real_dap``): 1 - CPU(the same descent with ``options.attitude =
  "approximation"``, the fixed-cost DAP and the former attitude plant) / CPU(the descent), best of
  ``--reps``; ``bare_equiv_approx`` is that descent's bare-equivalent figure (what the real DAP adds:
  its pass, the rigid body it flies, T6RUPT);
- the interrupt skeleton (``skeleton_bare_equiv_per_sim_s``): the Executive alone, no plant and no
  flight code: one job that always has work, T5RUPT every 100 ms (a 300-tick front end and a 2,000-tick
  jask), T4RUPT every 120 ms and DOWNRUPT every 20 ms as the cost-only handlers of the cost table, at
  10 % constant TLOSS, 120 s in 1-s runs like the descent; its CPU per simulated second in bare callback
  events (best of ``--reps``): the dispatcher's own floor under the descent's interrupt load;
- with ``--trains``: the cost of the cost-only periodic interrupt trains (DOWNRUPT, T4RUPT), measured as
  the CPU time the descent saves when those two counters are not started (best of ``--reps``, alternated
  with the full run; ``share_trains``): an upper bound on what folding them into the availability
  function could save, since folding keeps their processor time and their collisions;
- sweep throughput: runs per second of ``runner.run`` over 12 short (35-s) configs with a
  ``ProcessPoolExecutor`` of 1 and of 2 workers (pools warmed up first), and the 2-worker scaling
  efficiency (throughput ratio / 2; 1.0 is linear).

Targets: descent (tracing off) <= 0.1 s; emulator event <= 3x the bare event; efficiency >= 0.9.
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import simpy  # noqa: E402

from executive.trace import Trace  # noqa: E402
from tloss import runner  # noqa: E402

SIM_S = 120.0


CPU = {}          # label -> best process CPU time of the last best() call with that label


def best(fn, reps, label=None):
    """(best wall time, result) over ``reps`` calls; the best CPU time goes to CPU[label]."""
    out = None
    cpu = None
    for _ in range(reps):
        c = time.process_time()
        t = time.perf_counter()
        r = fn()
        dt = time.perf_counter() - t
        dc = time.process_time() - c
        if out is None or dt < out[0]:
            out = (dt, r)
        if cpu is None or dc < cpu:
            cpu = dc
    if label:
        CPU[label] = cpu
    return out


def bare_processes(n_events=200_000, n_proc=10):
    env = simpy.Environment()
    per = n_events // n_proc

    def p(env, k):
        for _ in range(per):
            yield env.timeout(k)

    for k in range(n_proc):
        env.process(p(env, k + 1))
    env.run()
    return per * n_proc


def bare_callbacks(n_events=200_000, n_chains=10):
    env = simpy.Environment()
    left = [n_events]

    def fire(ev, k):
        if left[0] > 0:
            left[0] -= 1
            env.timeout(k).callbacks.append(lambda e, k=k: fire(e, k))

    for k in range(n_chains):
        env.timeout(k + 1).callbacks.append(lambda e, k=k: fire(e, k + 1))
    env.run()
    return n_events + n_chains


def descent_config():
    cfg = runner.build_config("attitude-hold-rod", tloss=10)
    probe = runner.run(dict(cfg, duration_s=SIM_S))
    td = probe["touchdown"]
    if td is not None and td["t_s"] < SIM_S:
        cfg["after_touchdown_s"] = SIM_S - td["t_s"]
    cfg["duration_s"] = max(cfg["duration_s"], SIM_S)
    return cfg


def count_events(cfg):
    r = runner.Run(cfg)
    if hasattr(r.m, "events_run"):                          # the machine counts the events it runs
        s = r.execute()
        CPU["requests_inline"] = getattr(r.m, "requests_inline", 0)
        return r.m.events_run, s["sim_end_s"]
    env = r.m.env
    n = [0]
    step = env.step

    def counted():
        n[0] += 1
        step()
    env.step = counted
    s = r.execute()
    return n[0], s["sim_end_s"]


def timed_parts(cfg, clock=time.perf_counter):
    """One descent with ``clock``-timed wrappers around the DAP's pass (``guidance.dap.dap_pass``) and the
    plant (``guidance.plant.lm.LM.advance``, outermost calls only): (dap, plant, total) seconds of
    ``clock``.  The wrappers are removed afterwards."""
    from guidance import dap as gdap
    from guidance.plant import lm as plant_lm
    acc = {"dap": 0.0, "plant": 0.0}
    depth = [0]
    dap_pass = gdap.dap_pass
    advance = plant_lm.LM.advance

    def timed_dap(*args, **kw):
        t = clock()
        try:
            return dap_pass(*args, **kw)
        finally:
            acc["dap"] += clock() - t

    def timed_advance(self, *args, **kw):
        if depth[0]:
            return advance(self, *args, **kw)
        depth[0] = 1
        t = clock()
        try:
            return advance(self, *args, **kw)
        finally:
            depth[0] = 0
            acc["plant"] += clock() - t

    gdap.dap_pass = timed_dap
    plant_lm.LM.advance = timed_advance
    try:
        t = clock()
        runner.run(cfg)
        total = clock() - t
    finally:
        gdap.dap_pass = dap_pass
        plant_lm.LM.advance = advance
    return acc["dap"], acc["plant"], total


def shares(cfg):
    """Fractions of one descent's wall time spent in the DAP's pass and in the plant (see the module doc)."""
    dap_s, plant_s, total = timed_parts(cfg, time.perf_counter)
    dap, plant = dap_s / total, plant_s / total
    return {"dap": dap, "plant": plant, "rest": 1.0 - dap - plant}


def skeleton():
    """The interrupt skeleton (see the module doc); returns the machine's CPU totals."""
    from executive import ops
    from executive.machine import Machine
    from executive.stealing import Constant

    def busy(m, j):
        while True:
            yield ops.work(40_000)

    def t5(m):
        yield ops.work(300)
        yield ops.JASK_OP
        yield ops.work(2000)

    m = Machine(Constant("0.1"), Trace(detail=False))
    m.vectors["DOWN"] = m.costs.ticks("interrupts", "DOWNRUPT")
    m.vectors["T4"] = m.costs.ticks("interrupts", "T4RUPT")
    m.vectors["T5"] = t5
    m.entries["BUSY"] = busy
    m.start()
    m.spawn(20, "BUSY", findvac=False)
    m.start_periodic("T5", 102_400, 1000)
    m.start_periodic("T4", 122_880, 3000)
    m.start_periodic("DOWN", 20_480, 7000)
    for s in range(1, 121):
        m.run(s * 1_024_000)
    return m.finish()


def trains_share(cfg, reps):
    """1 - CPU(descent without the DOWNRUPT and T4RUPT counters) / CPU(descent): see the module doc."""
    from executive.processor import Processor
    start = Processor.start_periodic

    def without(self, vector, period, first):
        if vector in ("DOWN", "T4"):
            return None
        return start(self, vector, period, first)

    full, bare = [], []
    for _ in range(reps):
        c = time.process_time()
        runner.run(cfg)
        full.append(time.process_time() - c)
        Processor.start_periodic = without
        try:
            c = time.process_time()
            runner.run(cfg)
            bare.append(time.process_time() - c)
        finally:
            Processor.start_periodic = start
    return 1.0 - min(bare) / min(full)


def sweep_configs(n=12):
    return [runner.build_config("attitude-hold-rod", tloss=2 + 2 * i, duration_s=35.0) for i in range(n)]


def _noop(_):
    return os.getpid()


def sweep_rate(workers, cfgs, reps):
    with ProcessPoolExecutor(max_workers=workers) as ex:
        list(ex.map(runner.run, cfgs[:workers]))            # warm up: imports, tables, caches
        dt, _ = best(lambda: list(ex.map(runner.run, cfgs, chunksize=1)), reps)
    return len(cfgs) / dt


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON object instead of the table")
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--quick", action="store_true", help="skip the sweep rows")
    ap.add_argument("--trains", action="store_true", help="also measure the cost of the DOWNRUPT and T4RUPT trains")
    a = ap.parse_args(argv)
    R = a.reps
    res = {"python": platform.python_version(), "simpy": simpy.__version__, "cpus": os.cpu_count()}

    dt, n = best(bare_processes, R, "proc")
    res["bare_process_event_us"] = dt / n * 1e6
    res["bare_process_event_cpu_us"] = CPU["proc"] / n * 1e6
    dt, n = best(bare_callbacks, R, "cb")
    res["bare_callback_event_us"] = dt / n * 1e6
    res["bare_callback_event_cpu_us"] = CPU["cb"] / n * 1e6

    cfg = descent_config()
    runner.run(cfg)                                           # warm caches (tables, imports)
    off, s = best(lambda: runner.run(cfg), R, "off")
    on, _ = best(lambda: runner.run(cfg, Trace(detail=True)), R, "on")
    events, sim_s = count_events(cfg)
    res.update(descent_sim_s=sim_s, descent_wall_off_s=off, descent_wall_on_s=on,
               descent_cpu_off_s=CPU["off"], descent_cpu_on_s=CPU["on"],
               realtime_factor_off=sim_s / off, events=events, events_per_sim_s=events / sim_s,
               emu_event_us=off / events * 1e6, emu_event_cpu_us=CPU["off"] / events * 1e6)
    res["emu_vs_bare_callback_cpu"] = res["emu_event_cpu_us"] / res["bare_callback_event_cpu_us"]
    res["requests_inline"] = CPU.get("requests_inline", 0)
    res["bare_equiv_events_per_sim_s"] = CPU["off"] / sim_s / (res["bare_callback_event_cpu_us"] * 1e-6)
    part = min((shares(cfg) for _ in range(R)), key=lambda d: d["rest"])
    res.update(share_dap=part["dap"], share_plant=part["plant"], share_rest=part["rest"])
    res["bare_equiv_by_part"] = {k: v * res["bare_equiv_events_per_sim_s"] for k, v in part.items()}
    skeleton()
    best(skeleton, R, "skeleton")
    res["skeleton_cpu_s"] = CPU["skeleton"]
    res["skeleton_bare_equiv_per_sim_s"] = CPU["skeleton"] / 120.0 / (res["bare_callback_event_cpu_us"] * 1e-6)
    cfg_approx = dict(cfg, options=dict(cfg["options"], attitude="approximation"))
    runner.run(cfg_approx)
    best(lambda: runner.run(cfg_approx), R, "approx")
    res["descent_cpu_approx_s"] = CPU["approx"]
    res["bare_equiv_approx"] = CPU["approx"] / sim_s / (res["bare_callback_event_cpu_us"] * 1e-6)
    res["share_real_dap"] = 1.0 - CPU["approx"] / CPU["off"]
    if a.trains:
        res["share_trains"] = trains_share(cfg, max(R, 3))
        res["bare_equiv_by_part"]["trains"] = res["share_trains"] * res["bare_equiv_events_per_sim_s"]
    res["emu_vs_bare_callback"] = res["emu_event_us"] / res["bare_callback_event_us"]
    res["emu_vs_bare_process"] = res["emu_event_us"] / res["bare_process_event_us"]

    if not a.quick:
        cfgs = sweep_configs()
        r1 = sweep_rate(1, cfgs, max(1, R // 2))
        r2 = sweep_rate(2, cfgs, max(1, R // 2))
        res.update(sweep_runs_per_s_1=r1, sweep_runs_per_s_2=r2, sweep_efficiency_2=r2 / r1 / 2)

    res["targets"] = {"descent_off_le_0.1s": res["descent_wall_off_s"] <= 0.1,
                      "emu_event_le_3x_bare": res["emu_vs_bare_callback"] <= 3.0,
                      "bare_equiv_le_380": res["bare_equiv_events_per_sim_s"] <= 380}
    if "sweep_efficiency_2" in res:
        res["targets"]["sweep_within_10pct_linear"] = res["sweep_efficiency_2"] >= 0.9

    if a.json:
        print(json.dumps(res, indent=1))
        return
    rows = [
        ("bare SimPy: 10 processes, yield timeout", f"{res['bare_process_event_us']:.2f} us/event",
         f"cpu {res['bare_process_event_cpu_us']:.2f} us"),
        ("bare SimPy: Timeout + callback", f"{res['bare_callback_event_us']:.2f} us/event",
         f"cpu {res['bare_callback_event_cpu_us']:.2f} us; 1.00x (baseline)"),
        ("emulator, tracing off", f"{res['emu_event_us']:.2f} us/event",
         f"{res['emu_vs_bare_callback']:.2f}x cb, {res['emu_vs_bare_process']:.2f}x proc; "
         f"cpu {res['emu_event_cpu_us']:.2f} us = {res['emu_vs_bare_callback_cpu']:.2f}x cb"),
        ("events per simulated second", f"{res['events_per_sim_s']:.0f}",
         f"{events} in {sim_s:.1f} s; {res['requests_inline']} periodic requests handled without an event"),
        ("bare-equivalent events per simulated second", f"{res['bare_equiv_events_per_sim_s']:.0f}",
         "cpu per simulated second / bare callback event cpu (target 380)"),
        ("where the time goes (share of wall time)", f"DAP {res['share_dap'] * 100:.0f} %",
         f"plant {res['share_plant'] * 100:.0f} %, rest {res['share_rest'] * 100:.0f} % (Executive, rupt/job code, SimPy); "
         + ", ".join(f"{k} {v:.0f}" for k, v in res["bare_equiv_by_part"].items()) + " bare-equivalent events/sim-s"),
    ]
    rows += [("interrupt skeleton (Executive alone)", f"{res['skeleton_bare_equiv_per_sim_s']:.0f}",
              f"bare-equivalent events/sim-s; cpu {res['skeleton_cpu_s'] * 1000:.1f} ms for 120 s")]
    rows += [("same descent, approximation attitude model", f"{res['bare_equiv_approx']:.0f}",
              f"bare-equivalent events/sim-s: the real DAP (pass, rigid body, T6) takes "
              f"{res['share_real_dap'] * 100:.0f} % of the descent's cpu")]
    if "share_trains" in res:
        rows += [("DOWNRUPT + T4RUPT trains (not started)", f"{res['share_trains'] * 100:.1f} %",
                  "of the descent's cpu: the most folding them could save")]
    rows += [
        (f"descent {sim_s:.0f} s @10 %, tracing off", f"{off * 1000:.1f} ms",
         f"{res['realtime_factor_off']:.0f}x real time; cpu {CPU['off'] * 1000:.1f} ms"),
        (f"descent {sim_s:.0f} s @10 %, tracing on", f"{on * 1000:.1f} ms",
         f"{on / off:.2f}x off; cpu {CPU['on'] * 1000:.1f} ms"),
    ]
    if "sweep_efficiency_2" in res:
        rows += [("sweep, 1 worker (12 x 35-s runs)", f"{res['sweep_runs_per_s_1']:.2f} runs/s", ""),
                 ("sweep, 2 workers", f"{res['sweep_runs_per_s_2']:.2f} runs/s",
                  f"{res['sweep_efficiency_2']:.2f} of linear")]
    w = max(len(r[0]) for r in rows)
    print(f"python {res['python']}, simpy {res['simpy']}, {res['cpus']} cpus, "
          f"load average {os.getloadavg()[0]:.2f} (wall times are best of {R}; cpu = process CPU time)")
    for r in rows:
        print(f"{r[0]:<{w}}  {r[1]:>18}  {r[2]}")
    print("targets: " + ", ".join(f"{k} {'OK' if v else 'FAIL'}" for k, v in res["targets"].items()))


if __name__ == "__main__":
    main()
