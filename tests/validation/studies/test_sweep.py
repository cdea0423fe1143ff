"""The operability sweep: resumable, reproducible, the same on local workers and Dask."""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import time

import pandas as pd
import pytest

from validation.cli.main import main
from validation.render.operability_plot import plot_operability
from validation.studies.sweep import (
    SWEEP_COLUMNS,
    SweepTask,
    parse_axis,
    run_sweep,
    sweep_tasks,
    task_path,
)
from validation.studies.workers import one_blas_thread

REPRODUCIBLE = [c for c in SWEEP_COLUMNS if c != "wall_time_s"]


def _tiny_sweep(duration_s: float = 4.0, base_seed: int = 7) -> list[SweepTask]:
    # graham at a beam sea that tips, and the RMP with the PD hold (fast, no detector).
    return sweep_tasks(
        headings_deg=[90.0, 180.0],
        hs_m=[5.0],
        stances_deg=[0.0, 90.0],
        models=["graham"],
        duration_s=60.0,
        base_seed=base_seed,
    ) + sweep_tasks(
        headings_deg=[90.0],
        hs_m=[2.0],
        stances_deg=[0.0],
        models=["rmp"],
        controller="pd",
        duration_s=duration_s,
        base_seed=base_seed,
    )


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    tasks = _tiny_sweep()
    return out, tasks, run_sweep(tasks, out, progress=False)


def test_a_sweep_writes_one_row_per_task_with_the_documented_schema(finished):
    out, tasks, outcome = finished
    table = pd.read_parquet(out / "sweep.parquet")
    assert dict(table.dtypes.astype(str)) == SWEEP_COLUMNS
    assert len(table) == len(tasks) == len(outcome.ran) == 5 and not outcome.skipped
    graham = table[table["model"] == "graham"]
    assert (graham["mii_per_minute"] == graham["n_mii"] / 1.0).all()  # 60-s runs
    assert graham["n_mii"].sum() > 0  # a 5-m beam sea tips the block
    # Both stances of one sea share its seed.
    assert set(graham["seed"][graham["heading_deg"] == 90.0]) == {tasks[0].seed}


def test_rerunning_after_deleting_one_task_file_reruns_only_that_task(finished):
    out, tasks, _ = finished
    before = pd.read_parquet(out / "sweep.parquet")
    task_path(out, tasks[1]).unlink()
    again = run_sweep(tasks, out, progress=False)
    assert again.ran == (tasks[1].task_id,)
    assert len(again.skipped) == len(tasks) - 1
    pd.testing.assert_frame_equal(again.table[REPRODUCIBLE], before[REPRODUCIBLE])


def test_the_same_base_seed_gives_the_same_table_and_another_gives_other_seas(tmp_path):
    tasks = _tiny_sweep()[:2]
    one = run_sweep(tasks, tmp_path / "a", progress=False).table
    two = run_sweep(tasks, tmp_path / "b", progress=False).table
    pd.testing.assert_frame_equal(one[REPRODUCIBLE], two[REPRODUCIBLE])
    other = _tiny_sweep(base_seed=8)[:2]
    assert {t.seed for t in other}.isdisjoint({t.seed for t in tasks})
    # The seed depends on the sea only: every model and stance of a sea shares it.
    assert tasks[0].seed == tasks[1].seed and tasks[0].task_id != tasks[1].task_id


def test_a_dask_cluster_gives_the_same_table_as_local_worker_processes(tmp_path):
    distributed = pytest.importorskip("distributed")
    tasks = _tiny_sweep()
    local = run_sweep(tasks, tmp_path / "local", workers=2, progress=False).table
    with distributed.LocalCluster(
        n_workers=2, processes=False, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        dask = run_sweep(
            tasks, tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False
        ).table
    pd.testing.assert_frame_equal(dask[REPRODUCIBLE], local[REPRODUCIBLE])


def test_three_local_workers_this_process_among_them_give_the_one_worker_table(tmp_path):
    tasks = _tiny_sweep()
    one = run_sweep(tasks, tmp_path / "one", workers=1, progress=False).table
    three = run_sweep(tasks, tmp_path / "three", workers=3, progress=False)
    assert sorted(three.ran) == sorted(t.task_id for t in tasks)
    pd.testing.assert_frame_equal(three.table[REPRODUCIBLE], one[REPRODUCIBLE])


def test_an_interrupted_local_sweep_keeps_what_the_workers_finished(tmp_path, monkeypatch):
    import contextlib

    import validation.studies.sweep as sweep_module

    tasks = _tiny_sweep()

    @contextlib.contextmanager
    def interrupted(**_limits):
        # This process's own first task (the pool's workers never call this): long
        # enough for the worker to start and finish others, then an error that is not an
        # rmp-pin error, as Ctrl-C would be.
        time.sleep(8.0)
        raise RuntimeError("interrupted")
        yield

    monkeypatch.setattr(sweep_module, "threadpool_limits", interrupted)
    with pytest.raises(RuntimeError, match="interrupted"):
        run_sweep(tasks, tmp_path, workers=2, progress=False)
    stored = sorted(p.stem for p in (tmp_path / "tasks").glob("*.parquet"))
    assert stored  # the worker's results were stored although the sweep failed
    assert len(stored) < len(tasks)
    rerun = run_sweep(tasks, tmp_path, workers=1, progress=False)
    assert sorted(rerun.skipped) == stored
    assert len(rerun.table) == len(tasks)


def test_a_worker_process_runs_its_blas_on_one_thread():
    context = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(
        1, mp_context=context, initializer=one_blas_thread
    ) as pool:
        threads = pool.submit(_blas_threads).result()
    assert threads == [1]


@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        ("0:180:30", [0, 30, 60, 90, 120, 150, 180]),
        ("1,2,3", [1, 2, 3]),
        ("0:90:45", [0, 45, 90]),
        ("5", [5]),
    ],
)
def test_axis_specs_include_the_stop_value(spec, expected):
    assert parse_axis(spec, "--headings") == expected


@pytest.mark.parametrize("spec", ["0:180", "0:180:0", "180:0:30", "a,b", "0:nan:30", ""])
def test_a_bad_headings_spec_exits_with_status_2_naming_the_option(spec, tmp_path, capsys):
    status = main(["sweep", "--headings", spec, "--models", "graham", "--out", str(tmp_path)])
    assert status == 2
    assert "--headings" in capsys.readouterr().err


def test_the_command_line_writes_the_table_and_the_polar_plot(tmp_path, capsys):
    status = main(
        [
            "sweep",
            "--headings",
            "0:180:90",
            "--hs",
            "3,5",
            "--stance-deg",
            "90",
            "--models",
            "graham",
            "--duration",
            "30",
            "--out",
            str(tmp_path),
            "--workers",
            "1",
            "--no-progress",
        ]
    )
    assert status == 0
    table = pd.read_parquet(tmp_path / "sweep.parquet")
    assert len(table) == 6
    png = (tmp_path / "operability.png").read_bytes()
    assert png.startswith(b"\x89PNG")
    assert "6 tasks simulated, 0 already done" in capsys.readouterr().out


def test_the_polar_plot_refuses_a_table_without_the_rate_column(tmp_path):
    from rmp_pin.exceptions import InputDataError

    table = pd.DataFrame(
        {"model": ["graham"], "heading_deg": [0.0], "hs_m": [1.0], "stance_deg": [0.0]}
    )
    with pytest.raises(InputDataError, match="mii_per_minute"):
        plot_operability(table, tmp_path / "x.png")


def _blas_threads() -> list[int]:
    import numpy  # noqa: F401  (loads the BLAS)
    from threadpoolctl import threadpool_info

    return sorted(
        {info["num_threads"] for info in threadpool_info() if info["user_api"] == "blas"}
    )
