"""End to end with the real runner: the CLI, the listings, every timeline format and a small sweep."""
import io
import json

import pytest

from executive.clock import TICKS_PER_SECOND
from tloss import cli, timeline
from tloss.timeline import csvfmt, model, perfetto

SUMMARY_KEYS = {"program", "scenario", "tloss_percent", "seed", "sim_end_s", "p66", "alarms", "restarts",
                "rodcomp_max_concurrency", "touchdown", "cpu", "throttle"}


@pytest.fixture(scope="module")
def real_trace():
    from executive.trace import Trace
    from tloss import runner

    tr = Trace(detail=True)
    s = runner.run(runner.build_config(tloss=20, seed=1), trace=tr)
    return s, tr.records


def test_run_json(capsys):
    assert cli.main(["run", "--json", "--tloss", "10"]) == 0
    out = capsys.readouterr().out
    s = json.loads(out)
    assert SUMMARY_KEYS <= set(s) and s["tloss_percent"] == 10
    assert cli.main(["run", "--json", "--tloss", "10"]) == 0
    assert capsys.readouterr().out == out


def test_listings(capsys):
    assert cli.main(["scenarios"]) == 0
    out = capsys.readouterr().out
    assert "apollo13-p66" in out and "hover-lr-bypassed" in out
    assert cli.main(["programs"]) == 0
    assert "LM131R1" in capsys.readouterr().out


def test_real_trace_formats(real_trace):
    s, recs = real_trace
    tl = model.build(recs)
    assert tl.cpu and tl.jobs
    doc = json.loads(timeline.render("perfetto", recs, meta=s))
    assert perfetto.overlaps(doc["traceEvents"]) == []
    back = csvfmt.read(timeline.render("csv", recs))
    assert len(back) == len(recs)
    assert back == [(t, k, n, tuple(tuple(x) if isinstance(x, list) else x for x in d)) for t, k, n, d in recs]
    txt = timeline.render("text", recs, 30 * TICKS_PER_SECOND, 34 * TICKS_PER_SECOND, meta=s)
    assert max(len(l) for l in txt.splitlines()) <= 100 and "CPU" in txt
    from test_timeline import parse_vcd
    vars_, ch = parse_vcd(timeline.render("vcd", recs, meta=s))
    assert "lgc.cpu.holder" in vars_.values() and ch
    h = timeline.render("html", recs, meta=s)
    assert 'id="tl-data"' in h


def test_small_real_sweep_process(tmp_path, capsys):
    d = str(tmp_path / "s")
    rc = cli.main(["sweep", "--tloss", "0,30", "--jobs", "2", "--out", d])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert "TLOSS %" in out
    import pyarrow.parquet as pq
    rows = pq.read_table(f"{d}/results.parquet").to_pylist()
    assert [r["tloss_percent"] for r in rows] == [0.0, 30.0] and all(r["status"] == "ok" for r in rows)


@pytest.mark.slow
def test_small_real_sweep_dask(tmp_path, capsys):
    d = str(tmp_path / "s")
    rc = cli.main(["sweep", "--tloss", "0,30", "--executor", "dask", "--jobs", "2", "--out", d])
    out, err = capsys.readouterr()
    assert rc == 0, err
    assert json.load(open(f"{d}/manifest.json"))["status"] == "complete"


@pytest.mark.slow
def test_default_sweep_with_no_arguments(tmp_path):
    import subprocess
    import sys

    r = subprocess.run([sys.executable, "-m", "tloss.cli", "sweep"], cwd=tmp_path, capture_output=True,
                       text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert "first omission:" in r.stdout and "lock-out:" in r.stdout
    assert r.stdout.count("\n") >= 61 and "\x1b" not in r.stderr  # no progress bar when not a TTY
    (d,) = [p for p in tmp_path.iterdir() if p.name.startswith("tloss-sweep-")]
    import pyarrow.parquet as pq
    rows = pq.read_table(d / "results.parquet").to_pylist()
    assert len(rows) == 61 and all(r["status"] == "ok" for r in rows)
    assert len((d / "results.csv").read_text().splitlines()) == 62


@pytest.mark.slow
@pytest.mark.parametrize("fmt", ["text", "perfetto", "vcd", "csv", "html"])
def test_timeline_byte_identical_across_processes(tmp_path, fmt):
    import hashlib
    import os
    import subprocess
    import sys

    digests = set()
    for hs in ("1", "2"):
        f = tmp_path / f"{hs}.{fmt}"
        env = dict(os.environ, PYTHONHASHSEED=hs)
        r = subprocess.run([sys.executable, "-m", "tloss.cli", "timeline", "--tloss", "25", "--format", fmt,
                            "-o", str(f)], env=env, capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        digests.add(hashlib.sha256(f.read_bytes()).hexdigest())
    assert len(digests) == 1
