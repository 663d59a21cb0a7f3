"""Plots: each writes a real PNG and SVG, draws the trace's numbers, and refuses a format it cannot write."""

from __future__ import annotations

import statistics
import xml.etree.ElementTree as ET
from collections import Counter
from collections.abc import Callable
from pathlib import Path

import matplotlib.image
import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_hex, to_rgba
from matplotlib.figure import Figure

from skinnerlab import plots
from skinnerlab.errors import SkinnerlabError, TraceError
from skinnerlab.records import ComponentRecord, MeasuresRecord, Record, RunRecord, StageRecord, StepRecord
from skinnerlab.run import run_protocol
from skinnerlab.trace import Trace, TraceWriter, read_trace

DMTS = Path(__file__).resolve().parents[1] / "protocols" / "dmts.yaml"
SHORT = [
    "stages.magazine.trials=3",
    "stages.switch-press.trials=4",
    "stages.light-poke.trials=4",
    "stages.delayed-match.trials=25",
]
PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def traces(tmp_path_factory: pytest.TempPathFactory) -> list[Trace]:
    """Three short DMTS runs of the skinnerbot (the third cut short by max_steps)."""
    folder = tmp_path_factory.mktemp("runs")
    found = []
    for seed, max_steps in [(0, None), (1, None), (2, 600)]:
        result = run_protocol(DMTS, seed=seed, overrides=SHORT, out=folder / f"s{seed}.mcap", max_steps=max_steps)
        assert result.trace is not None
        found.append(read_trace(result.trace))
    return found


def every_plot(traces: list[Trace]) -> dict[str, Callable[[Path], Figure]]:
    """Each plot, as a function of the file to write."""
    return {
        "learning_curve": lambda path: plots.learning_curve(traces, path, block=5),
        "cumulative_record": lambda path: plots.cumulative_record(traces[0], path),
        "live_predictors": lambda path: plots.live_predictors(traces[0], path),
        "irt_histogram": lambda path: plots.irt_histogram(traces[0], path),
        "merit_demerit": lambda path: plots.merit_demerit(path),
    }


NAMES = ["learning_curve", "cumulative_record", "live_predictors", "irt_histogram", "merit_demerit"]


def line(figure: Figure, label: str):
    """The line of the figure's axes with this legend label."""
    (found,) = [item for item in figure.axes[0].get_lines() if item.get_label() == label]
    return found


@pytest.mark.parametrize("name", NAMES)
def test_writes_a_png_and_an_svg(traces: list[Trace], tmp_path: Path, name: str) -> None:
    """The files hold the figure: a PNG of its size at 150 dpi in which every opaque line of the legend (and
    every bar) shows in its own colour, and an SVG of its size in points that strokes every legend line."""
    draw = every_plot(traces)[name]
    png, svg = tmp_path / "out" / f"{name}.png", tmp_path / f"{name}.SVG"
    figure = draw(png)  # the missing directory is made
    draw(svg)
    assert png.read_bytes().startswith(PNG)
    width, height = figure.get_size_inches()
    pixels = np.round(matplotlib.image.imread(png) * 255).astype(np.uint8)
    assert pixels.shape == (round(height * 150), round(width * 150), 4)
    colours = {tuple(int(v) for v in c) for c in np.unique(pixels.reshape(-1, 4), axis=0)}
    legend = [item for item in figure.axes[0].get_lines() if not str(item.get_label()).startswith("_")]
    opaque = [to_rgba(item.get_color()) for item in legend if item.get_alpha() in (None, 1.0)]
    opaque += [patch.get_facecolor() for patch in figure.axes[0].patches]
    assert legend and opaque
    for colour in opaque:
        assert tuple(round(v * 255) for v in colour) in colours, colour
    text = svg.read_text(encoding="utf-8")
    root = ET.fromstring(text)
    assert root.tag == "{http://www.w3.org/2000/svg}svg"
    assert (root.get("width"), root.get("height")) == (f"{width * 72:g}pt", f"{height * 72:g}pt")
    for item in legend:
        assert f"stroke: {to_hex(item.get_color())}" in text, item.get_label()


@pytest.mark.parametrize("name", NAMES)
def test_a_wrong_suffix_is_refused(traces: list[Trace], tmp_path: Path, name: str) -> None:
    path = tmp_path / f"{name}.pdf"
    with pytest.raises(SkinnerlabError, match=r"\.png or \.svg"):
        every_plot(traces)[name](path)
    assert not path.exists()


def test_the_same_plot_gives_the_same_svg(traces: list[Trace], tmp_path: Path) -> None:
    plots.learning_curve(traces, tmp_path / "a.svg")
    plots.learning_curve(traces, tmp_path / "b.svg")
    assert (tmp_path / "a.svg").read_bytes() == (tmp_path / "b.svg").read_bytes()


def test_merit_demerit_draws_merit_and_demerit(tmp_path: Path) -> None:
    """Figure 2: the curves are §2.6's equations (written out here, not the package's merit and demerit) at
    r = round(0.7 n), n = 1..40."""
    figure = plots.merit_demerit(tmp_path / "figure2.png", rate=0.7, max_samples=40)
    ns = list(range(1, 41))
    rs = [round(0.7 * n) for n in ns]
    merits = [r / n * max(0.2, 1 - 1.175 / n) for r, n in zip(rs, ns, strict=True)]
    demerits = [min(1.0, r / n + (n - r) / (0.7 * n**2)) for r, n in zip(rs, ns, strict=True)]
    # the first three by hand (r = 1, 1, 2): M(1, 1), M(1, 2), M(2, 3) and D(1, 1), D(1, 2), D(2, 3)
    assert [round(m, 4) for m in merits[:3]] == [0.2, 0.2062, 0.4056]
    assert [round(d, 4) for d in demerits[:3]] == [1.0, 0.8571, 0.8254]
    lines = {item.get_label().split()[0]: item for item in figure.axes[0].get_lines()}
    assert list(lines["merit"].get_xdata()) == ns
    assert list(lines["merit"].get_ydata()) == pytest.approx(merits, rel=1e-12)
    assert list(lines["demerit"].get_ydata()) == pytest.approx(demerits, rel=1e-12)
    assert list(lines["true"].get_ydata()) == [0.7, 0.7]
    assert abs(merits[-1] - 0.7) < 0.05 and abs(demerits[-1] - 0.7) < 0.05  # they converge on the rate


@pytest.mark.parametrize(("rate", "samples"), [(-0.1, 10), (1.5, 10), (0.5, 0)])
def test_merit_demerit_bad_arguments(tmp_path: Path, rate: float, samples: int) -> None:
    with pytest.raises(SkinnerlabError):
        plots.merit_demerit(tmp_path / "f.png", rate=rate, max_samples=samples)


def test_learning_curve_median_is_blockwise(traces: list[Trace], tmp_path: Path) -> None:
    figure = plots.learning_curve(traces, tmp_path / "lc.png", block=5)
    seeds = [item.get_gid() for item in figure.axes[0].get_lines() if (item.get_gid() or "").startswith("seed")]
    assert seeds == ["seed 0", "seed 1", "seed 2"]
    median = line(figure, "median")
    first_match = []  # the first block of delayed-match trials in each trace
    for trace in traces:
        stage = [trial for trial in trace.trials if trial.stage == "delayed-match"]
        block = [trial.outcome for trial in stage[:5] if not trial.correction]  # correction trials are not scored
        judged = block.count("correct") + block.count("incorrect")
        first_match.append(block.count("correct") / judged if judged else None)
    ys = list(median.get_ydata())
    xs = list(median.get_xdata())
    start = next(trial.trial for trial in traces[0].trials if trial.stage == "delayed-match")
    assert ys[xs.index(start + 2)] == statistics.median(v for v in first_match if v is not None)
    labels = [text.get_text().strip() for text in figure.axes[0].texts]
    assert labels == ["magazine", "switch-press", "light-poke", "delayed-match"]


def test_learning_curve_refuses_bad_blocks_and_no_trials(traces: list[Trace], tmp_path: Path) -> None:
    with pytest.raises(SkinnerlabError, match="at least one trial"):
        plots.learning_curve(traces, tmp_path / "lc.png", block=0)
    with pytest.raises(TraceError, match="no trials"):
        plots.learning_curve([], tmp_path / "lc.png")


def test_cumulative_record_counts_the_response(traces: list[Trace], tmp_path: Path) -> None:
    trace = traces[0]
    actions = Counter(step.action for step in trace.steps if step.action and not step.action.startswith("GOTO("))
    response = actions.most_common(1)[0][0]
    assert plots.default_response(trace) == response
    figure = plots.cumulative_record(trace, tmp_path / "cr.png")
    curve = line(figure, f"cumulative {response}")
    assert curve.get_ydata()[-1] == actions[response]
    pips = line(figure, "primary reinforcer (RECEIVE(water))")
    assert len(pips.get_xdata()) == sum(1 for step in trace.steps if step.received)
    figure = plots.cumulative_record(trace, tmp_path / "cr.svg", response="PRESS(switch1)")
    assert line(figure, "cumulative PRESS(switch1)").get_ydata()[-1] == sum(
        step.action == "PRESS(switch1)" for step in trace.steps
    )
    with pytest.raises(TraceError, match=r"never an action .*; did you mean 'PRESS\(switch[12]\)'\?"):
        plots.cumulative_record(trace, tmp_path / "unwritten.png", response="PRESS(switch3)")
    assert not (tmp_path / "unwritten.png").exists()


def test_live_predictors_end_with_the_predictors_alive(traces: list[Trace], tmp_path: Path) -> None:
    trace = traces[1]
    figure = plots.live_predictors(trace, tmp_path / "lp.png")
    created = {r.id: r.consequent for r in trace.predictors if r.event == "created"}
    deleted = {r.id for r in trace.predictors if r.event == "deleted"}
    alive = Counter(consequent for id_, consequent in created.items() if id_ not in deleted)
    drawn = {str(item.get_label()): item.get_ydata()[-1] for item in figure.axes[0].get_lines()}
    drawn = {label: count for label, count in drawn.items() if not label.startswith("_")}  # not the stage lines
    assert {name: count for name, count in drawn.items() if count} == dict(alive)
    assert set(drawn) == {record.consequent for record in trace.predictors}


def test_live_predictors_of_a_subject_that_makes_none(tmp_path: Path) -> None:
    result = run_protocol(DMTS, seed=0, subject="random", out=tmp_path / "random.mcap", max_steps=200)
    assert result.trace is not None
    with pytest.raises(TraceError, match="no predictor records"):
        plots.live_predictors(read_trace(result.trace), tmp_path / "lp.png")


# --- which files a plot may replace (issue 10, item 1) --------------------------------------------


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_plots_are_marked_and_recognised_as_ours(tmp_path: Path, suffix: str) -> None:
    ours = tmp_path / f"ours{suffix}"
    plots.merit_demerit(ours)
    assert plots.is_skinnerlab_plot(ours)
    again = tmp_path / f"again{suffix}"
    plots.merit_demerit(again)
    assert again.read_bytes() == ours.read_bytes()  # the mark is deterministic
    foreign = tmp_path / f"foreign{suffix}"
    figure = Figure()
    FigureCanvasAgg(figure)
    figure.add_subplot().plot([0, 1])
    figure.savefig(foreign)  # matplotlib's own mark, not ours
    assert not plots.is_skinnerlab_plot(foreign)
    assert not plots.is_skinnerlab_plot(tmp_path)
    (tmp_path / f"text{suffix}").write_text("<?xml version='1.0'?><notes>skinnerlab 0.1</notes>")
    assert not plots.is_skinnerlab_plot(tmp_path / f"text{suffix}")


def test_a_file_that_is_not_our_plot_needs_force(tmp_path: Path) -> None:
    for name, data in [("notes.png", b"my notes"), ("photo.png", PNG + b"\x00" * 64), ("figure.svg", b"<svg/>")]:
        path = tmp_path / name
        path.write_bytes(data)
        with pytest.raises(SkinnerlabError, match="is not a plot drawn by skinnerlab; pass --force to replace it"):
            plots.merit_demerit(path)
        assert path.read_bytes() == data
        plots.merit_demerit(path, force=True)  # the user's explicit request
        assert plots.is_skinnerlab_plot(path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["figure.svg", "notes.png", "photo.png"]


def test_our_plot_is_redrawn_without_force(traces: list[Trace], tmp_path: Path) -> None:
    path = tmp_path / "cr.png"
    plots.cumulative_record(traces[0], path)
    before = path.read_bytes()
    plots.cumulative_record(traces[1], path)
    assert path.read_bytes() != before and plots.is_skinnerlab_plot(path)


def test_links_and_directories_are_never_a_plot(tmp_path: Path) -> None:
    target = tmp_path / "elsewhere.png"
    target.write_bytes(b"my notes")
    link = tmp_path / "link.png"
    link.symlink_to(target)
    folder = tmp_path / "folder.svg"
    folder.mkdir()
    for path, message in [(link, "is a symbolic link"), (folder, "is a directory")]:
        with pytest.raises(SkinnerlabError, match=message):
            plots.merit_demerit(path, force=True)
    assert target.read_bytes() == b"my notes" and folder.is_dir()


def test_a_plot_never_goes_over_its_input_trace(traces: list[Trace], tmp_path: Path) -> None:
    disguised = tmp_path / "run.png"  # a trace with an image's name
    disguised.write_bytes(traces[0].path.read_bytes())
    trace = read_trace(disguised)
    for draw in (plots.cumulative_record, plots.live_predictors):
        with pytest.raises(SkinnerlabError, match="is an input trace of this command"):
            draw(trace, disguised, force=True)
    with pytest.raises(SkinnerlabError, match="is an input trace of this command"):
        plots.learning_curve([traces[0], trace], disguised, force=True)
    assert disguised.read_bytes() == traces[0].path.read_bytes()


def test_a_failed_plot_leaves_the_old_one(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "merit.svg"
    plots.merit_demerit(path)
    before = path.read_bytes()

    def broken_savefig(self: Figure, target: Path, **options: object) -> None:
        Path(target).write_bytes(b"half an image")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(Figure, "savefig", broken_savefig)
    with pytest.raises(SkinnerlabError, match="No space left on device"):
        plots.merit_demerit(path, rate=0.3, force=True)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["merit.svg"]


# A free-operant stage "chain": PRESS(lever) at these steps, water received at 6 and 14, GOTO(food) at 3
# (a move, never a response); components FR3 from 0, FI5s from 5, a blackout from 12, FR3 again from 14.
PRESSES = [1, 2, 4, 8, 9, 15]
COMPONENTS = [(0, 0, "FR3"), (5, 1, "FI5s"), (12, -1, "BO"), (14, 0, "FR3")]


def schedule_trace(path: Path) -> Trace:
    records: list[Record] = []
    components = dict((t, (component, schedule)) for t, component, schedule in COMPONENTS)
    for t in range(20):
        if t in components:
            component, schedule = components[t]
            records.append(ComponentRecord(t=t, stage="chain", component=component, schedule=schedule))
        action = "PRESS(lever)" if t in PRESSES else "GOTO(food)" if t == 3 else None
        received = ["RECEIVE(water)"] if t in (6, 14) else []
        records.append(
            StepRecord(
                t=t,
                stage="chain",
                trial=1,
                phase=None,
                percepts=[],
                available=["PRESS(lever)", "GOTO(food)"],
                action=action,
                devices={},
                received=received,
            )
        )
    records.append(
        MeasuresRecord(
            t=19,
            stage="chain",
            index=0,
            start=0,
            steps=20,
            responses={"PRESS(lever)": 6},
            reinforcers=2,
            reinforced={"PRESS(lever)": 2},
            response_rate=30.0,
            post_reinforcement_pause=1.5,
            irt=None,
            run_rate=None,
        )
    )
    records.append(
        StageRecord(
            t=19,
            stage="chain",
            index=0,
            start=0,
            reason="steps",
            trials=0,
            steps=20,
            reinforcers=2,
            correct=0,
            incorrect=0,
            omissions=0,
        )
    )
    records.append(RunRecord(t=19, reason="completed", steps=20, stages_completed=1))
    with TraceWriter(path, metadata={"run": {"protocol": "chain", "seed": "4"}}) as writer:
        for record in records:
            writer.write(record)
    return read_trace(path)


def test_irt_histogram_draws_the_inter_response_times(tmp_path: Path) -> None:
    trace = schedule_trace(tmp_path / "chain.mcap")
    assert plots.irts(trace) == [1, 2, 4, 1, 6]  # GOTO(food) at 3 is not a response
    figure = plots.irt_histogram(trace, tmp_path / "irt.png")
    heights = [patch.get_height() for patch in figure.axes[0].patches]
    assert heights == [2, 1, 0, 1, 0, 1]  # one bar per step: IRT 1 twice, 2, 4, 6
    assert line(figure, "median 2 steps (n 5)").get_xdata()[0] == 2
    figure = plots.irt_histogram(trace, tmp_path / "irt3.svg", bins=3)
    assert [patch.get_height() for patch in figure.axes[0].patches] == [3, 1, 1]
    with pytest.raises(TraceError, match="did you mean 'chain'"):
        plots.irt_histogram(trace, tmp_path / "none.png", stage="chian")


def test_cumulative_record_shades_components_and_marks_reinforcers(tmp_path: Path) -> None:
    trace = schedule_trace(tmp_path / "chain.mcap")
    figure = plots.cumulative_record(trace, tmp_path / "cr.png")
    spans = [patch for patch in figure.axes[0].patches]
    extents = [(round(patch.get_x()), round(patch.get_x() + patch.get_width())) for patch in spans]
    assert extents == [(0, 5), (5, 12), (12, 14), (14, 20)]
    labels = [patch.get_label() for patch in spans]
    assert labels[:3] == ["component 0: FR3", "component 1: FI5s", "blackout"]
    assert labels[3] == "_component 0: FR3"  # FR3 again: one legend entry
    legend = [text.get_text() for text in figure.axes[0].get_legend().get_texts()]
    assert legend[-3:] == ["component 0: FR3", "component 1: FI5s", "blackout"]
    pips = line(figure, "primary reinforcer (RECEIVE(water))")
    assert list(pips.get_xdata()) == [6, 14] and list(pips.get_ydata()) == [3, 5]
