"""Sweeps on Dask: the rows of `semiactive sweep --executor dask` (a LocalCluster of two worker processes)
equal the threads executor's for the same runs, --resume completes an interrupted sweep without running a
run twice, a failed task is a row with its error, and semiactive.sweep() writes the same rows."""

import csv

import pytest

import semiactive
from semiactive import sweep_executors
from conftest import write_scenarios

pytest.importorskip("distributed")

SWEEP = """
[sweep]
scenarios = ["bumps.toml", "iso.toml"]
controllers = ["passive", "sh-add", "lpv-mpc"]
[grid]
"scenario.duration" = [0.4]
"controllers.sh-add.alpha" = [5.0, 20.0]
[monte_carlo]
samples = 3
seed = 7
[monte_carlo.parameters]
"sensors.seed" = { distribution = "uniform", low = 1, high = 1000 }
"sensors.acceleration_noise" = { distribution = "normal", mean = 0.05, std = 0.01 }
"""
RUNS = 2 * (3 + 2 * 3 + 3)  # scenarios x (passive + sh-add x alpha + lpv-mpc) x samples


def rows(path):
    """The rows by run_id, without the wall time (the only column that may differ)."""
    with open(path, newline="") as f:
        table = list(csv.DictReader(f))
    out = {}
    for row in table:
        assert row["run_id"] not in out, "a run is in the results twice"
        row.pop("wall_time_s")
        out[row["run_id"]] = row
    return out


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sweep")
    write_scenarios(folder)
    (folder / "sweep.toml").write_text(SWEEP)
    return folder / "sweep.toml"


@pytest.fixture(scope="module")
def threads_rows(cli, sweep_file):
    out = sweep_file.parent / "threads"
    cli("sweep", "--config", sweep_file, "--out", out, "--jobs", 2)
    return rows(out / "results.csv")


def test_dask_rows_equal_the_threads_rows_and_resume_adds_only_the_missing(cli, sweep_file, threads_rows):
    assert len(threads_rows) == RUNS
    assert all(r["error"] == "" for r in threads_rows.values())
    out = sweep_file.parent / "dask"
    done = cli("sweep", "--config", sweep_file, "--out", out, "--executor", "dask", "--jobs", 2)
    assert "LocalCluster of 2 workers" in done.stderr
    dask_rows = rows(out / "results.csv")
    assert dask_rows == threads_rows  # every metric to the last digit written

    # An interrupted sweep: keep the header and 5 rows, cut the last line in half; --resume completes it.
    lines = (out / "results.csv").read_text().splitlines(keepends=True)
    (out / "results.csv").write_text("".join(lines[:6]) + lines[6][: len(lines[6]) // 2])
    cli("sweep", "--config", sweep_file, "--out", out, "--executor", "dask", "--jobs", 2, "--resume")
    assert rows(out / "results.csv") == threads_rows


def test_a_failed_task_is_a_row_with_its_error(sweep_file):
    execute, _ = sweep_executors.dask_executor(str(sweep_file), jobs=1, progress=False)
    results = []
    execute([0, RUNS + 5], results.append)
    by_index = {r["index"]: r for r in results}
    assert set(by_index) == {0, RUNS + 5}
    assert by_index[0]["error"] == "" and by_index[0]["metrics"] is not None
    assert "past the last run" in by_index[RUNS + 5]["error"] and by_index[RUNS + 5]["metrics"] is None


def test_sweep_from_python_on_threads_writes_the_same_rows(sweep_file, threads_rows):
    out = sweep_file.parent / "python-threads"
    summary = semiactive.sweep(str(sweep_file), str(out), executor="threads", jobs=2, progress=False)
    assert summary["runs"] == RUNS and summary["done"] == RUNS and summary["failed"] == 0
    assert rows(out / "results.csv") == threads_rows
