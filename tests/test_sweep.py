"""``skinnerlab.sweep`` on real backends: local processes, a Dask LocalCluster of 2 worker processes, a cluster
started by command line, a worker killed mid-sweep; identical results everywhere; resume; failures; Ctrl-C."""

from __future__ import annotations

import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from skinnerlab.cli import app
from skinnerlab.errors import ProtocolError, SweepError, SweepInterruptedError
from skinnerlab.sweep import RunOutcome, dask_client, run_sweep
from skinnerlab.sweep_grid import SweepSpec, parse_grid
from skinnerlab.sweep_results import RESULTS_CSV, RESULTS_PARQUET, read_results
from skinnerlab.trace import read_trace

distributed = pytest.importorskip("distributed")

PROTOCOLS = Path(__file__).resolve().parents[1] / "protocols"
MAGAZINE = PROTOCOLS / "magazine.yaml"
DMTS = PROTOCOLS / "dmts.yaml"

#: Two keys of two values, two seeds: eight short magazine runs.
SPEC = SweepSpec(
    (parse_grid("subject.exploration=0.05,0.2"), parse_grid("stages.magazine.trials=3,5")),
    (1, 2),
    overrides=("max_steps=400",),
)


def _files(directory: Path) -> dict[str, bytes]:
    return {path.name: path.read_bytes() for path in sorted((directory / "runs").iterdir())}


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The sweep run in this process (--jobs 1): what every other backend must give, byte for byte."""
    directory = tmp_path_factory.mktemp("sweep") / "jobs1"
    result = run_sweep(MAGAZINE, SPEC, directory, jobs=1)
    assert len(result.done) == 8 and not result.failed
    return directory


def test_the_table_has_a_row_per_run_and_stage_with_the_swept_keys(reference: Path) -> None:
    rows, keys, protocol = read_results(reference)
    assert protocol == "magazine" and keys == ("subject.exploration", "stages.magazine.trials")
    assert len(rows) == 8  # magazine has one stage
    assert {(row["subject.exploration"], row["stages.magazine.trials"], row["seed"]) for row in rows} == {
        (e, t, s) for e in (0.05, 0.2) for t in (3, 5) for s in (1, 2)
    }
    for row in rows:
        trace = read_trace(reference / "runs" / f"{row['run_id']}.mcap")
        stage = trace.stages[0]
        assert trace.run_metadata["seed"] == str(row["seed"])
        assert f"--set subject.exploration={row['subject.exploration']}" in trace.run_metadata["overrides"]
        assert row["trials"] == stage.trials == row["stages.magazine.trials"]
        assert (row["steps"], row["reinforcers"], row["correct"]) == (stage.steps, stage.reinforcers, stage.correct)
        assert row["predictors_created"] == sum(1 for p in trace.predictors if p.event == "created")
        assert row["run_reason"] == "completed" and row["subject"] == "skinnerbot"
    csv = (reference / RESULTS_CSV).read_text().splitlines()
    assert csv[0].startswith("run_id,seed,subject,subject.exploration,stages.magazine.trials,stage_index,stage,")
    assert len(csv) == 9


@pytest.mark.parametrize(
    "backend",
    [{"jobs": 2}, {"cluster": "local:2"}, {"cluster": "local:2", "ship_traces": True}],
    ids=["jobs2", "local-cluster", "local-cluster-shipped"],
)
def test_every_backend_gives_the_same_table_and_byte_identical_traces(
    reference: Path, tmp_path: Path, backend: dict[str, Any]
) -> None:
    result = run_sweep(MAGAZINE, SPEC, tmp_path / "out", **backend)
    assert len(result.done) == 8 and not result.failed
    assert _files(tmp_path / "out") == _files(reference)
    assert (tmp_path / "out" / RESULTS_PARQUET).read_bytes() == (reference / RESULTS_PARQUET).read_bytes()
    assert (tmp_path / "out" / RESULTS_CSV).read_bytes() == (reference / RESULTS_CSV).read_bytes()


def test_a_rerun_resumes_after_traces_are_deleted(reference: Path, tmp_path: Path) -> None:
    directory = tmp_path / "copy"
    shutil.copytree(reference, directory)
    traces = sorted((directory / "runs").iterdir())
    for path in traces[:3]:
        path.unlink()
    traces[3].write_bytes(traces[3].read_bytes()[:2000])  # a run killed half way: run again
    seen: list[RunOutcome] = []
    result = run_sweep(MAGAZINE, SPEC, directory, jobs=1, progress=seen.append)
    assert len(result.done) == 4 and len(result.skipped) == 4
    assert {o.run_id for o in seen if o.status == "done"} == {p.stem for p in traces[:4]}
    assert _files(directory) == _files(reference)
    assert (directory / RESULTS_PARQUET).read_bytes() == (reference / RESULTS_PARQUET).read_bytes()


def test_a_failed_run_is_reported_and_the_others_go_on(reference: Path, tmp_path: Path) -> None:
    directory = tmp_path / "blocked"
    first = sorted(p.stem for p in (reference / "runs").iterdir())[0]
    (directory / "runs" / f"{first}.mcap").mkdir(parents=True)  # not a trace: never replaced
    result = run_sweep(MAGAZINE, SPEC, directory, jobs=2)
    assert result.failed == [first] and len(result.done) == 7
    assert "is a directory" in (result.outcomes[first].error or "")
    rows, _, _ = read_results(directory)
    assert len(rows) == 7 and first not in {row["run_id"] for row in rows}


def test_ctrl_c_keeps_the_finished_runs_and_a_rerun_resumes(tmp_path: Path) -> None:
    settled: list[RunOutcome] = []

    def interrupt_after_three(outcome: RunOutcome) -> None:
        settled.append(outcome)
        if len(settled) == 3:
            raise KeyboardInterrupt

    with pytest.raises(SweepInterruptedError, match="interrupted after 3 of 8 runs") as caught:
        run_sweep(MAGAZINE, SPEC, tmp_path, jobs=1, progress=interrupt_after_three)
    assert caught.value.exit_code == 130
    rows, _, _ = read_results(tmp_path)
    assert {row["run_id"] for row in rows} == {o.run_id for o in settled}
    assert not list((tmp_path / "runs").glob("*.partial"))
    result = run_sweep(MAGAZINE, SPEC, tmp_path, jobs=1)
    assert len(result.skipped) == 3 and len(result.done) == 5


def test_bad_input_fails_before_anything_runs(tmp_path: Path) -> None:
    with pytest.raises(ProtocolError, match=r"subject\.exploration=3"):
        run_sweep(MAGAZINE, SweepSpec((parse_grid("exploration=0.1,3"),), (1,)), tmp_path / "a")
    with pytest.raises(SweepError, match="choose one backend"):
        run_sweep(MAGAZINE, SPEC, tmp_path / "b", jobs=2, cluster="local:2")
    with pytest.raises(SweepError, match="--cluster takes local:N"):
        run_sweep(MAGAZINE, SPEC, tmp_path / "c", cluster="slurm:4")
    (tmp_path / "file").write_text("")
    with pytest.raises(SweepError, match="is a file, not a directory"):
        run_sweep(MAGAZINE, SPEC, tmp_path / "file")
    (tmp_path / "d").mkdir()
    (tmp_path / "d" / RESULTS_CSV).write_text("my notes\n")
    with pytest.raises(SweepError, match="is not a results table written by skinnerlab"):
        run_sweep(MAGAZINE, SPEC, tmp_path / "d")
    assert not list(tmp_path.glob("*/runs/*"))  # nothing ran
    with pytest.raises(SweepError, match="cannot reach the Dask scheduler"):
        run_sweep(MAGAZINE, SPEC, tmp_path / "e", scheduler=f"tcp://127.0.0.1:{_free_port()}")


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port: int = probe.getsockname()[1]
        return port


def _dask(*arguments: str) -> subprocess.Popen[bytes]:
    """A ``dask`` command-line process (scheduler or worker), its output to a log."""
    dask = Path(sys.executable).with_name("dask")  # the command line the docs give, from this environment
    command = [str(dask), *arguments] if dask.exists() else [sys.executable, "-m", "dask", *arguments]
    return subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)


@pytest.fixture
def command_line_cluster() -> Iterator[str]:
    """``dask scheduler`` and two ``dask worker`` processes on 127.0.0.1, stopped whatever happens."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    processes = [_dask("scheduler", "--host", "127.0.0.1", "--port", str(port), "--dashboard-address", ":0")]
    try:
        for _ in range(2):
            processes.append(
                _dask("worker", address, "--nworkers", "1", "--nthreads", "1", "--host", "127.0.0.1", "--no-dashboard")
            )
        with distributed.Client(address, timeout="60s") as client:
            client.wait_for_workers(2, timeout=60)
        yield address
    finally:
        for process in processes:
            with _gone(process):
                os.killpg(process.pid, signal.SIGTERM)
        for process in processes:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                with _gone(process):
                    os.killpg(process.pid, signal.SIGKILL)
                process.wait(timeout=10)


class _gone:  # noqa: N801 - a context manager read as a clause
    """Ignore a process (group) that has already ended."""

    def __init__(self, process: subprocess.Popen[bytes]) -> None:
        self.process = process

    def __enter__(self) -> None:
        return None

    def __exit__(self, kind: type[BaseException] | None, *_: object) -> bool:
        return kind is not None and issubclass(kind, ProcessLookupError)


def test_a_cluster_started_by_command_line_runs_the_sweep_through_scheduler(
    command_line_cluster: str, reference: Path, tmp_path: Path
) -> None:
    grid = ["--grid", "subject.exploration=0.05,0.2", "--grid", "stages.magazine.trials=3,5", "--set", "max_steps=400"]
    arguments = ["sweep", str(MAGAZINE), *grid, "--seeds", "1,2", "--scheduler", command_line_cluster]
    result = CliRunner().invoke(app, [*arguments, "--out", str(tmp_path)])
    assert result.exit_code == 0, result.stderr
    assert "(8 run, 0 skipped, 0 failed of 8 runs)" in result.stdout
    assert _files(tmp_path) == _files(reference)
    assert (tmp_path / RESULTS_PARQUET).read_bytes() == (reference / RESULTS_PARQUET).read_bytes()


def test_ctrl_c_on_a_local_cluster_keeps_the_finished_runs(reference: Path, tmp_path: Path) -> None:
    settled: list[RunOutcome] = []

    def interrupt_after_two(outcome: RunOutcome) -> None:
        settled.append(outcome)
        if len(settled) == 2:
            raise KeyboardInterrupt

    with pytest.raises(SweepInterruptedError, match="interrupted after 2 of 8 runs"):
        run_sweep(MAGAZINE, SPEC, tmp_path, cluster="local:2", progress=interrupt_after_two)
    rows, _, _ = read_results(tmp_path)
    assert {row["run_id"] for row in rows} == {o.run_id for o in settled}
    kept = _files(tmp_path)
    assert {f"{o.run_id}.mcap" for o in settled} <= set(kept)
    assert all(kept[name] == _files(reference)[name] for name in kept)  # only whole traces, the right ones


def test_a_worker_killed_mid_sweep_has_its_run_retried_elsewhere(tmp_path: Path) -> None:
    """A worker process killed (SIGKILL) while the sweep runs: the scheduler gives its runs to the other, and
    every run completes. The worker's pid is taken from the cluster's nanny, not through a second Client: two
    clients in one process may share event-loop state (a flaky 'bound to a different event loop')."""
    spec = SweepSpec((parse_grid("stages.magazine.trials=40"),), tuple(range(1, 9)))  # runs of ~0.2 s each
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        pids = [nanny.process.process.pid for nanny in cluster.workers.values()]
        killed: list[int] = []

        def kill_a_worker(outcome: RunOutcome) -> None:
            if not killed:  # at the first run done, seven are left: each worker has one in hand
                os.kill(pids[0], signal.SIGKILL)
                killed.append(pids[0])

        started = time.monotonic()
        result = run_sweep(MAGAZINE, spec, tmp_path, scheduler=cluster.scheduler_address, progress=kill_a_worker)
        assert time.monotonic() - started < 120
        first = next(iter(cluster.workers.values()))
        assert killed == [pids[0]] and first.process.process.pid != pids[0]  # killed, and its nanny started another
    assert not result.failed and len(result.done) == 8
    rows, _, _ = read_results(tmp_path)
    assert sorted(row["seed"] for row in rows) == list(range(1, 9))
    for path in (tmp_path / "runs").iterdir():
        assert read_trace(path).complete


def _worker_settings(dask_worker: Any) -> tuple[bool, bool, float]:
    import dask

    profiling = dask.config.get("distributed.worker.profile.enabled")
    return profiling, "profile" in dask_worker.periodic_callbacks, dask_worker._tick_interval


def test_the_local_cluster_runs_its_workers_without_the_dashboard_profiler() -> None:
    """``--cluster local:N`` starts its workers with LOCAL_CLUSTER_CONFIG (the nannies pass it on): no
    statistical profiler sampling every run, event loops checked once a second; this process's config is
    left as it was."""
    import dask

    before = dask.config.get("distributed.worker.profile.enabled")
    with dask_client(workers=2) as client:
        settings = client.run(_worker_settings)
        scheduler_tick = client.run_on_scheduler(lambda dask_scheduler: dask_scheduler._tick_interval)
    assert list(settings.values()) == [(False, False, 1.0)] * 2 and scheduler_tick == 1.0
    assert dask.config.get("distributed.worker.profile.enabled") == before


def test_traces_of_runs_shared_by_two_sweeps_are_shared(reference: Path, tmp_path: Path) -> None:
    directory = tmp_path / "shared"
    shutil.copytree(reference, directory)
    wider = SweepSpec((parse_grid("subject.exploration=0.05,0.2,0.3"), SPEC.grid[1]), (1, 2), overrides=SPEC.overrides)
    result = run_sweep(MAGAZINE, wider, directory, jobs=1)
    assert len(result.skipped) == 8 and len(result.done) == 4


def test_a_key_of_texts_is_a_column_of_texts_and_plots_as_categories(tmp_path: Path) -> None:
    from skinnerlab.plots import is_skinnerlab_plot, sweep_plot

    spec = SweepSpec((parse_grid("subject.grow_on=every-reward,trigger"),), (1,), overrides=("max_steps=100",))
    run_sweep(MAGAZINE, spec, tmp_path, jobs=1)
    rows, keys, protocol = read_results(tmp_path)
    assert [row["subject.grow_on"] for row in rows] == ["every-reward", "trigger"]
    for row in rows:
        parameters = read_trace(tmp_path / "runs" / f"{row['run_id']}.mcap").run_metadata["parameters"]
        assert f'"grow_on":"{row["subject.grow_on"]}"' in parameters
    sweep_plot(rows, keys, tmp_path / "grow.svg", x=list(keys), y="predictors", protocol=protocol)
    assert is_skinnerlab_plot(tmp_path / "grow.svg")
