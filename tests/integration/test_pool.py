"""Parallel rollouts inside a run (sim.workers): the tables, the run folder and the run
id are the same for any number of workers."""

import pandas as pd
import pytest

from wbopt.run.runner import run_job

from tests.conftest import compose_config
from wbopt.run.tables import TIMING_COLUMNS


@pytest.mark.parametrize("method", ["cmaes", "cca"])
def test_the_same_run_with_one_or_two_workers_gives_the_same_tables(tmp_path, method):
    tables = {}
    for workers in (1, 2):
        cfg = compose_config(["experiment=jaco_wall", f"optimizer={method}", "budget=24", "sim.duration=0.2",
                              f"sim.workers={workers}"])
        assert run_job(cfg, tmp_path / f"w{workers}", controller="uf") == "done"
        tables[workers] = pd.read_parquet(tmp_path / f"w{workers}" / "evaluations.parquet").drop(columns=TIMING_COLUMNS)
    pd.testing.assert_frame_equal(tables[1], tables[2])  # run_id included: sim.workers is not in the digest
    assert (tmp_path / "w1" / "best.json").read_text() == (tmp_path / "w2" / "best.json").read_text()
