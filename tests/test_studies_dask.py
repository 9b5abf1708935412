"""The same sweep on a real Dask cluster (LocalCluster, two worker processes) as in a loop."""

import numpy as np
import pytest

from railstab.studies.sweep import VOLATILE, sweep
from rowcompare import assert_rows_close

distributed = pytest.importorskip("distributed")

GRID = {"springs.primary_*.stiffness.x": np.array([4.0e6, 12.0e6]),
        "contact.friction": np.array([0.2, 0.35])}


def stable_rows(result):
    return [{k: v for k, v in r.items() if k not in VOLATILE} for r in result.rows()]


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=":0") as c:
        yield c


def test_dask_client_and_address_match_the_plain_loop(cluster, tmp_path):
    loop = sweep("bogie6", GRID, "quasilinear", 0.004, executor="serial")
    with distributed.Client(cluster) as client:
        on_client = sweep("bogie6", GRID, "quasilinear", 0.004, executor=client)
        workers = {w["id"] for w in client.scheduler_info()["workers"].values()}
    address = cluster.scheduler_address.replace("tcp://", "dask://")
    on_address = sweep("bogie6", GRID, "quasilinear", 0.004, executor=address,
                       output=tmp_path / "dask.csv")
    assert len(workers) == 2
    assert_rows_close(stable_rows(on_client), stable_rows(loop))
    assert_rows_close(stable_rows(on_address), stable_rows(loop))
    assert on_address.executor.startswith("dask tcp://")
    # the points really ran in the cluster's worker processes, not here
    import os

    assert os.getpid() not in {p["pid"] for p in on_client.points}
    assert all(r["status"] == "found" for r in loop.rows())
