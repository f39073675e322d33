import csv
import io
import math

import pyarrow.parquet as pq

import fake_runner
from tloss import results


def test_flatten_summary_fields():
    s = fake_runner.run(fake_runner.build_config(tloss=20, seed=1))
    f = results.flatten_summary(s)
    assert f["p66.omissions"] == s["p66"]["omissions"]
    assert f["p66.lateness_s.max"] == s["p66"]["lateness_s"]["max"]
    assert f["alarms"] == " ".join(a["code"] for a in s["alarms"])
    assert f["alarm_count"] == len(s["alarms"]) and f["alarm_01466_count"] == len(s["alarms"])
    assert f["touchdown.outcome"] == "soft" and f["touchdown.vz_mps"] == s["touchdown"]["vz_mps"]
    assert f["cpu.stolen"] == 0.2


def test_touchdown_outcomes():
    assert results.touchdown_outcome(None) == "none"
    assert results.touchdown_outcome({"vz_mps": -1, "vh_mps": 0.2, "tilt_deg": 2}) == "soft"
    assert results.touchdown_outcome({"vz_mps": -4, "vh_mps": 0.2, "tilt_deg": 2}) == "hard"
    assert results.touchdown_outcome({"vz_mps": -1, "vh_mps": 2, "tilt_deg": 2}) == "hard"


def test_parquet_and_csv_round_trip(tmp_path):
    runs = [{"run_id": f"r{i}", "replicate": 0, "tloss_percent": str(t), "seed": 7}
            for i, t in enumerate((0, 30, 60))]
    rows = []
    for r in runs:
        s = fake_runner.run(fake_runner.build_config(tloss=float(r["tloss_percent"]), seed=7))
        rows.append(results.make_row(r, {"status": "ok", "summary": s}))
    rows.append(results.make_row({"run_id": "rx", "replicate": 1, "tloss_percent": "5", "seed": 3},
                                 {"status": "failed", "error": "boom"}))
    results.write_parquet(tmp_path / "r.parquet", rows)
    results.write_csv(tmp_path / "r.csv", rows)
    t = pq.read_table(tmp_path / "r.parquet").to_pylist()
    assert [r["run_id"] for r in t] == ["r0", "r1", "r2", "rx"]
    assert t[2]["touchdown.t_s"] is None and t[2]["touchdown.outcome"] == "none"  # 60 %: none
    assert t[1]["p66.omissions"] == rows[1]["p66.omissions"]
    assert t[3]["status"] == "failed" and t[3]["error"] == "boom" and t[3]["p66.omissions"] is None
    c = list(csv.DictReader(io.StringIO((tmp_path / "r.csv").read_text())))
    assert list(c[0].keys()) == list(t[0].keys())
    for pr, cr in zip(t, c):
        for k, v in pr.items():
            if v is None:
                assert cr[k] == ""
            elif isinstance(v, float):
                assert math.isclose(float(cr[k]), v)
            else:
                assert cr[k] == str(v)
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]  # no temp files left
