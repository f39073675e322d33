import pytest

import fake_runner
from tloss import sweep
from tloss.grid import parse_grid

pytestmark = pytest.mark.slow


def test_dask_local_cluster_two_workers(tmp_path):
    import logging

    from distributed import Client, LocalCluster

    spec = sweep.Spec(grid=parse_grid("0:60:10"), seeds=2)
    p = sweep.make_plan(spec, build_config=fake_runner.build_config)
    sweep.run_sweep(p, str(tmp_path / "serial"), executor="serial", runner="fake_runner:run")
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as cluster:
        with Client(cluster) as c:
            assert len(c.scheduler_info()["workers"]) == 2
        out = sweep.run_sweep(p, str(tmp_path / "dask"), executor="dask", jobs=2,
                              scheduler=cluster.scheduler_address, batch=2, runner="fake_runner:run")
    assert out.ran == 14 and out.failed == 0
    assert (tmp_path / "serial" / "results.csv").read_bytes() == (tmp_path / "dask" / "results.csv").read_bytes()


def test_dask_own_local_cluster(tmp_path):
    spec = sweep.Spec(grid=parse_grid("0,20,40"), seeds=1)
    p = sweep.make_plan(spec, build_config=fake_runner.build_config)
    out = sweep.run_sweep(p, str(tmp_path), executor="dask", jobs=2, runner="fake_runner:run")
    assert out.ran == 3 and out.regime["thresholds"]["lockout"]["first"] == 40.0
