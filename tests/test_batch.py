"""``skinnerlab.batch``: seeds specs, parallel runs identical to single runs, resuming, failures, Ctrl-C."""

from __future__ import annotations

import os
import signal
from pathlib import Path

import pytest

import skinnerlab.batch as batch_module
import skinnerlab.run as run_module
from skinnerlab.batch import (
    BatchError,
    BatchInterruptedError,
    parse_seeds,
    run_batch,
    seed_figures,
)
from skinnerlab.errors import ProtocolError, SkinnerlabError
from skinnerlab.run import run_protocol
from skinnerlab.subjects import UnavailableSubjectError
from skinnerlab.trace import read_trace

PROTOCOLS = Path(__file__).resolve().parents[1] / "protocols"
DMTS = str(PROTOCOLS / "dmts.yaml")
MAGAZINE = str(PROTOCOLS / "magazine.yaml")
OLD = 1_000_000_000  # a file time long past: a trace that still has it was not written again


def _traces(directory: Path) -> list[str]:
    return sorted(path.name for path in directory.iterdir())


# --- parse_seeds -------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "seeds"),
    [
        ("1..20", list(range(1, 21))),
        ("0..9", list(range(10))),
        ("3", [3]),
        ("0", [0]),
        ("1,4,7", [1, 4, 7]),
        ("1..5,9", [1, 2, 3, 4, 5, 9]),
        (" 1 .. 3 , 9 ", [1, 2, 3, 9]),
        ("4..4", [4]),
        ("9,1..3,2", [9, 1, 2, 3]),  # the order given, each seed once
    ],
)
def test_parse_seeds_accepts_ranges_and_lists(text: str, seeds: list[int]) -> None:
    assert parse_seeds(text) == seeds


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("5..1", "the range '5..1' is empty"),
        ("a..b", "bad seeds 'a..b'"),
        ("", "no seeds in ''"),
        ("   ", "no seeds"),
        ("1,,2", "no seeds"),
        ("1,", "no seeds"),
        ("-3", "bad seeds '-3'"),
        ("1-5", "bad seeds '1-5'"),
        ("1..", "bad seeds '1..'"),
        ("..4", "bad seeds '..4'"),
        ("1...5", "bad seeds '1...5'"),
        ("1.5", "bad seeds '1.5'"),
    ],
)
def test_parse_seeds_rejects_bad_text_with_the_expected_form(text: str, message: str) -> None:
    with pytest.raises(BatchError) as caught:
        parse_seeds(text)
    assert isinstance(caught.value, SkinnerlabError)
    assert message in str(caught.value)
    assert "1..20" in str(caught.value) and "1,4,7" in str(caught.value)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("1.." + "9" * 5000, "the seed 9999999999...999999 (5,000 digits) is too large"),
        ("9" * 5000, "(5,000 digits) is too large"),
        (f"{2**63}", "is too large; at most 9,223,372,036,854,775,807"),
        ("1..10000000000", "names more than 100,000 seeds"),
        ("1..60000,70000..130000", "names more than 100,000 seeds"),
        ("²", "bad seeds '²'"),  # a digit to str.isdigit, not to int()
    ],
)
def test_parse_seeds_bounds_the_seeds_and_their_count(text: str, message: str) -> None:
    with pytest.raises(BatchError) as caught:
        parse_seeds(text)
    assert message in str(caught.value)
    assert len(str(caught.value)) < 300  # a huge text is quoted shortened


def test_parse_seeds_takes_the_largest_seed_and_the_most_seeds() -> None:
    assert parse_seeds(f"{2**63 - 1}") == [2**63 - 1]
    assert len(parse_seeds("1..100000")) == 100_000


# --- a batch is the same as single runs --------------------------------------------------------


def test_a_parallel_batch_gives_the_same_traces_and_figures_as_single_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    settings = {"overrides": ["subject.exploration=0.2"], "max_steps": 700}
    singles = {
        seed: run_protocol(DMTS, seed=seed, out=tmp_path / "single" / f"{seed}.mcap", **settings) for seed in (1, 2, 3)
    }

    def not_here(*arguments: object) -> None:
        raise AssertionError("with jobs=2 the seeds run in worker processes, not in this one")

    monkeypatch.setattr(batch_module, "run_seed", not_here)  # the spawned workers import the real one
    statuses: list[tuple[int, str]] = []
    result = run_batch(
        DMTS, [1, 2, 3], jobs=2, out=tmp_path / "batch", progress=lambda s, st: statuses.append((s, st)), **settings
    )
    assert result.done == [1, 2, 3] and result.skipped == [] and result.failed == [] and result.ok
    assert sorted(statuses) == [(1, "done"), (2, "done"), (3, "done")]
    assert _traces(tmp_path / "batch") == ["seed1.mcap", "seed2.mcap", "seed3.mcap"]
    assert (result.protocol, result.subject) == ("dmts", "skinnerbot")
    for seed, single in singles.items():
        assert result.traces[seed] == tmp_path / "batch" / f"seed{seed}.mcap"
        assert result.traces[seed].read_bytes() == single.trace.read_bytes()
        figures = result.outcomes[seed].figures
        assert figures is not None
        assert (figures.seed, figures.reason, figures.steps) == (seed, single.reason, single.steps)
        assert figures.stages == tuple(single.stages)
        assert any(stage.predictors_created for stage in figures.stages)  # the learner's counts came along

    again = run_batch(DMTS, [1, 2, 3], jobs=2, out=tmp_path / "batch", **settings)
    assert again.skipped == [1, 2, 3] and again.done == []
    for seed, single in singles.items():  # figures read back from the trace match the run's own
        assert again.outcomes[seed].figures == result.outcomes[seed].figures
        assert seed_figures(read_trace(single.trace)).stages == tuple(single.stages)


def test_the_default_directory_is_named_after_the_protocol_and_subject(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    result = run_batch(MAGAZINE, [0, 1], jobs=1, subject="random", max_steps=100)
    assert result.directory == Path("runs") / "magazine-random"
    assert _traces(tmp_path / "runs" / "magazine-random") == ["seed0.mcap", "seed1.mcap"]
    plain = run_batch(MAGAZINE, [5], jobs=1, max_steps=50)
    assert plain.directory == Path("runs") / "magazine" and (tmp_path / "runs" / "magazine" / "seed5.mcap").is_file()
    assert read_trace(tmp_path / "runs" / "magazine" / "seed5.mcap").run_metadata["seed"] == "5"


# --- resuming -----------------------------------------------------------------------------------


def test_a_batch_resumes_running_only_missing_and_damaged_traces(tmp_path: Path) -> None:
    settings = {"subject": "random", "max_steps": 400, "out": tmp_path}
    first = run_batch(MAGAZINE, [0, 1, 2, 3], jobs=1, **settings)
    assert first.done == [0, 1, 2, 3]
    original = {seed: path.read_bytes() for seed, path in first.traces.items()}
    for path in first.traces.values():
        os.utime(path, ns=(OLD, OLD))
    (tmp_path / "seed1.mcap").unlink()
    damaged = tmp_path / "seed2.mcap"
    damaged.write_bytes(original[2][: len(original[2]) // 2])  # as a killed run leaves it
    os.utime(damaged, ns=(OLD, OLD))
    assert not read_trace(damaged).complete

    statuses: dict[int, str] = {}
    again = run_batch(MAGAZINE, [0, 1, 2, 3], jobs=2, progress=statuses.__setitem__, **settings)
    assert again.done == [1, 2] and again.skipped == [0, 3] and again.failed == []
    assert statuses == {0: "skipped", 1: "done", 2: "done", 3: "skipped"}
    assert _traces(tmp_path) == ["seed0.mcap", "seed1.mcap", "seed2.mcap", "seed3.mcap"]  # no .partial left
    for seed in (0, 3):
        assert (tmp_path / f"seed{seed}.mcap").stat().st_mtime_ns == OLD
    for seed in (1, 2):
        assert (tmp_path / f"seed{seed}.mcap").stat().st_mtime_ns != OLD
    for seed, data in original.items():
        assert (tmp_path / f"seed{seed}.mcap").read_bytes() == data
        assert again.outcomes[seed].figures == first.outcomes[seed].figures


def test_force_runs_every_seed_again(tmp_path: Path) -> None:
    settings = {"subject": "random", "max_steps": 150, "out": tmp_path, "jobs": 1}
    run_batch(MAGAZINE, [0, 1, 2], **settings)
    for path in tmp_path.iterdir():
        os.utime(path, ns=(OLD, OLD))
    forced = run_batch(MAGAZINE, [0, 1, 2], force=True, **settings)
    assert forced.done == [0, 1, 2] and forced.skipped == []
    assert all(path.stat().st_mtime_ns != OLD for path in tmp_path.iterdir())


def test_a_trace_made_with_other_settings_is_not_taken_for_this_batch(tmp_path: Path) -> None:
    run_batch(MAGAZINE, [0, 1], subject="random", max_steps=150, out=tmp_path, jobs=1)
    other = run_batch(MAGAZINE, [0, 1, 2], subject="random", max_steps=200, out=tmp_path, jobs=1)
    assert other.failed == [0, 1] and other.done == [2]
    error = other.outcomes[0].error or ""
    assert "seed0.mcap is from a run with other settings (its max_steps differs)" in error and "--force" in error
    assert read_trace(tmp_path / "seed0.mcap").run_metadata["max_steps"] == "150"  # left as it was
    assert run_batch(MAGAZINE, [0, 1], subject="random", max_steps=200, out=tmp_path, jobs=1, force=True).ok


# --- interruption -------------------------------------------------------------------------------


@pytest.mark.parametrize("jobs", [1, 2])
def test_an_interrupted_batch_keeps_finished_traces_and_resumes(tmp_path: Path, jobs: int) -> None:
    settings = {"max_steps": 2500, "out": tmp_path, "jobs": jobs}

    def interrupt(seed: int, status: str) -> None:
        raise KeyboardInterrupt  # Ctrl-C as the first seed ends

    with pytest.raises(BatchInterruptedError) as caught:
        run_batch(DMTS, [0, 1, 2, 3], progress=interrupt, **settings)
    error = caught.value
    finished = sorted(error.result.traces)
    assert error.exit_code == 130
    assert f"interrupted after {len(finished)} of 4 seeds; run the same command again to resume" in str(error)
    assert len(finished) == 1 if jobs == 1 else 1 <= len(finished) <= 2
    assert _traces(tmp_path) == [f"seed{seed}.mcap" for seed in finished]  # nothing half-written, no .partial
    assert all(read_trace(path).complete for path in error.result.traces.values())

    resumed = run_batch(DMTS, [0, 1, 2, 3], **settings)
    assert resumed.skipped == finished
    assert sorted(resumed.done + resumed.skipped) == [0, 1, 2, 3] and resumed.ok


@pytest.mark.parametrize("at", [5, 100, 101, 250])  # records into seed 2's run: between and inside steps
def test_ctrl_c_in_the_middle_of_a_run_stops_the_batch_and_leaves_no_trace_of_that_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, at: int
) -> None:
    real = batch_module.run_protocol

    def ctrl_c_in_seed_2(loaded, *, seed, **options):  # type: ignore[no-untyped-def]
        count = 0

        def press_ctrl_c(record: object) -> None:
            nonlocal count
            count += 1
            if seed == 2 and count == at:
                os.kill(os.getpid(), signal.SIGINT)  # a real Ctrl-C, wherever it lands

        return real(loaded, seed=seed, progress=press_ctrl_c, **options)

    monkeypatch.setattr(batch_module, "run_protocol", ctrl_c_in_seed_2)
    with pytest.raises(BatchInterruptedError, match="interrupted after 1 of 3 seeds") as caught:
        run_batch(MAGAZINE, [1, 2, 3], subject="random", max_steps=300, out=tmp_path, jobs=1)
    assert caught.value.result.done == [1] and caught.value.result.failed == []
    assert _traces(tmp_path) == ["seed1.mcap"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # put back as it was


def test_a_run_the_engine_ended_on_ctrl_c_stops_the_batch(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = run_module.simulate

    def interrupted_at_seed_2(protocol, sink, *, seed, **options):  # type: ignore[no-untyped-def]
        ending = real(protocol, sink, seed=seed, **options)
        if seed == 2:  # as the engine ends a run on Ctrl-C: a complete trace that says "interrupted"
            ending.reason = "interrupted"
        return ending

    monkeypatch.setattr(run_module, "simulate", interrupted_at_seed_2)
    with pytest.raises(BatchInterruptedError, match="interrupted after 1 of 3 seeds"):
        run_batch(MAGAZINE, [1, 2, 3], subject="random", max_steps=100, out=tmp_path, jobs=1)
    assert _traces(tmp_path) == ["seed1.mcap"]


# --- failures -----------------------------------------------------------------------------------


def test_a_failing_seed_is_reported_and_the_others_finish(tmp_path: Path) -> None:
    (tmp_path / "seed1.mcap.partial").mkdir()  # seed 1 cannot write its trace, in its worker process
    result = run_batch(MAGAZINE, [0, 1, 2], subject="random", max_steps=200, out=tmp_path, jobs=2)
    assert result.done == [0, 2] and result.failed == [1] and not result.ok
    assert "seed1.mcap.partial is a directory" in (result.outcomes[1].error or "")
    assert sorted(result.traces) == [0, 2]
    assert (tmp_path / "seed0.mcap").is_file() and not (tmp_path / "seed1.mcap").exists()


def test_a_bug_in_one_seed_is_named_and_the_others_finish(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = batch_module.run_seed

    def buggy(text: str, filename: str, seed: int, *rest: object):  # type: ignore[no-untyped-def]
        if seed == 1:
            return 1 // 0
        return real(text, filename, seed, *rest)  # type: ignore[arg-type]

    monkeypatch.setattr(batch_module, "run_seed", buggy)
    statuses: dict[int, str] = {}
    result = run_batch(
        MAGAZINE, [0, 1, 2], subject="random", max_steps=100, out=tmp_path, jobs=1, progress=statuses.__setitem__
    )
    assert statuses == {0: "done", 1: "failed", 2: "done"}
    error = result.outcomes[1].error or ""
    assert error.startswith("unexpected ZeroDivisionError: integer division or modulo by zero (at test_batch.py:")
    assert _traces(tmp_path) == ["seed0.mcap", "seed2.mcap"]


def test_errors_of_the_subject_cross_from_the_workers(tmp_path: Path) -> None:
    result = run_batch(
        DMTS, [0, 1], subject="script", overrides=["subject.actions=[PRESS(switch1)]"], out=tmp_path, jobs=2
    )
    assert result.failed == [0, 1] and result.traces == {}
    for seed in (0, 1):
        assert "step 0: scripted action 1, PRESS(switch1), is not available" in (result.outcomes[seed].error or "")
    assert _traces(tmp_path) == []


def test_an_invalid_protocol_fails_before_any_seed_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def never(*arguments: object) -> None:
        raise AssertionError("no seed may run")

    monkeypatch.setattr(batch_module, "run_seed", never)
    bad = tmp_path / "bad.yaml"
    bad.write_text(Path(DMTS).read_text().replace("start: port-loc", "start: port-lc"))
    out = tmp_path / "out"
    with pytest.raises(ProtocolError, match="unknown location 'port-lc'; did you mean 'port-loc'"):
        run_batch(bad, [0, 1], out=out, jobs=2, progress=never)
    with pytest.raises(ProtocolError, match="explortion"):
        run_batch(MAGAZINE, [0, 1], overrides=["subject.explortion=0.2"], out=out, jobs=2)
    with pytest.raises(UnavailableSubjectError, match="did you mean 'random'"):
        run_batch(MAGAZINE, [0, 1], subject="rnadom", out=out, jobs=2)
    with pytest.raises(ProtocolError, match="no such file"):
        run_batch(tmp_path / "nowhere.yaml", [0], out=out)
    with pytest.raises(BatchError, match="--jobs must be at least 1"):
        run_batch(MAGAZINE, [0], jobs=0, out=out)
    assert not out.exists()


def test_an_output_path_that_is_a_file_is_an_error(tmp_path: Path) -> None:
    (tmp_path / "file").write_text("")
    with pytest.raises(BatchError, match="is a file, not a directory"):
        run_batch(MAGAZINE, [0], out=tmp_path / "file", subject="random", max_steps=10)


# --- what is in a seed's place (issue 10, items 1 and 3) ------------------------------------------


@pytest.mark.parametrize("force", [False, True])
def test_a_file_in_a_seeds_place_that_is_not_a_trace_is_never_replaced(tmp_path: Path, force: bool) -> None:
    notes = tmp_path / "seed1.mcap"
    notes.write_bytes(b"not a trace: someone's notes\n")
    (tmp_path / "seed3.mcap").mkdir()  # a directory where seed 3's trace goes
    elsewhere = tmp_path.parent / f"{tmp_path.name}-elsewhere.txt"
    elsewhere.write_text("kept\n")
    (tmp_path / "seed2.mcap").symlink_to(elsewhere)
    os.mkfifo(tmp_path / "seed4.mcap")  # opening it would block
    result = run_batch(MAGAZINE, [0, 1, 2, 3, 4], subject="random", max_steps=100, out=tmp_path, jobs=2, force=force)
    assert result.done == [0] and result.failed == [1, 2, 3, 4]
    assert "seed4.mcap is not a regular file" in (result.outcomes[4].error or "")
    assert "seed1.mcap exists and is not a trace written by skinnerlab; it is never replaced" in (
        result.outcomes[1].error or ""
    )
    assert "seed2.mcap is a symbolic link" in (result.outcomes[2].error or "")
    assert "seed3.mcap is a directory" in (result.outcomes[3].error or "")
    assert notes.read_bytes() == b"not a trace: someone's notes\n" and elsewhere.read_text() == "kept\n"
    assert _traces(tmp_path) == ["seed0.mcap", "seed1.mcap", "seed2.mcap", "seed3.mcap", "seed4.mcap"]  # no .partial
    assert (tmp_path / "seed3.mcap").is_dir() and not any((tmp_path / "seed3.mcap").iterdir())


def test_the_protocol_file_is_never_a_seeds_trace(tmp_path: Path) -> None:
    protocol = tmp_path / "seed0.mcap"
    protocol.write_text(Path(MAGAZINE).read_text())
    result = run_batch(protocol, [0, 1], subject="random", max_steps=50, out=tmp_path, jobs=1, force=True)
    assert result.failed == [0] and "is the protocol file of this command" in (result.outcomes[0].error or "")
    assert protocol.read_text() == Path(MAGAZINE).read_text()


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write in a read-only directory")
def test_a_read_only_directory_fails_before_any_seed_runs(tmp_path: Path) -> None:
    out = tmp_path / "runs"
    out.mkdir()
    out.chmod(0o555)
    try:
        with pytest.raises(BatchError, match="permission denied"):
            run_batch(MAGAZINE, [0], subject="random", max_steps=10, out=out)
    finally:
        out.chmod(0o755)


def test_a_directory_without_write_permission_fails_before_any_seed_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The same check as above, for a user the directory refuses (root writes anywhere, so it is faked here)."""
    monkeypatch.setattr(batch_module.os, "access", lambda path, mode: Path(path) != tmp_path)
    with pytest.raises(BatchError, match=f"cannot write the traces in {tmp_path}: permission denied"):
        run_batch(MAGAZINE, [0], subject="random", max_steps=10, out=tmp_path)
    assert _traces(tmp_path) == []


def test_max_steps_above_the_protocols_applies_and_resumes(tmp_path: Path) -> None:
    settings = {"subject": "random", "overrides": ["max_steps=60"], "max_steps": 150, "out": tmp_path, "jobs": 1}
    first = run_batch(MAGAZINE, [0], **settings)  # type: ignore[arg-type]
    trace = read_trace(tmp_path / "seed0.mcap")
    assert trace.run is not None and trace.run.steps == 150 and trace.run_metadata["max_steps"] == "150"
    assert run_batch(MAGAZINE, [0], **settings).skipped == [0] and first.done == [0]  # type: ignore[arg-type]


def test_a_batch_resumes_when_the_protocol_is_given_from_elsewhere(tmp_path: Path) -> None:
    """The traces name the protocol by file name and content hash, so a copy elsewhere resumes the batch."""
    copy = tmp_path / "copy" / "magazine.yaml"
    copy.parent.mkdir()
    copy.write_text(Path(MAGAZINE).read_text())
    out = tmp_path / "runs"
    run_batch(MAGAZINE, [0, 1], subject="random", max_steps=80, out=out, jobs=1)
    again = run_batch(copy, [0, 1, 2], subject="random", max_steps=80, out=out, jobs=1)
    assert again.skipped == [0, 1] and again.done == [2]
    single = tmp_path / "single.mcap"
    run_protocol(copy, seed=2, subject="random", max_steps=80, out=single)
    assert single.read_bytes() == (out / "seed2.mcap").read_bytes()
