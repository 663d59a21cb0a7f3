"""The loader's limits: documents that expand past MAX_NODES (alias and merge-key bombs), nest past
MAX_DEPTH or name themselves through an alias are refused at the place that crosses the limit,
before anything is constructed; large but reasonable protocols still load."""

from __future__ import annotations

import re
from typing import Any

import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.errors import Problem, ProtocolError
from skinnerlab.protocol import parse_protocol, yaml_loader
from skinnerlab.protocol.yaml_document import parse_yaml
from skinnerlab.protocol.yaml_loader import MAX_DEPTH, MAX_NODES


def yaml_problem(text: str) -> Problem:
    with pytest.raises(ProtocolError) as caught:
        parse_yaml(text, "p.yaml")
    (problem,) = caught.value.problems
    return problem


def expanded_size(value: Any) -> int:
    """The nodes of constructed data, aliases counted at every use (a mapping's keys count too)."""
    if isinstance(value, dict):
        return 1 + sum(expanded_size(k) + expanded_size(v) for k, v in value.items())
    if isinstance(value, list):
        return 1 + sum(expanded_size(item) for item in value)
    return 1


# --------------------------------------------------------------------------------------------------
# Bombs
# --------------------------------------------------------------------------------------------------


def laughs(levels: int, fan_out: int = 10) -> str:
    """The "billion laughs": each level a list of ``fan_out`` aliases of the one before."""
    lines = ["lol0: &l0 [lol]"]
    for level in range(1, levels + 1):
        lines.append(f"lol{level}: &l{level} [{', '.join([f'*l{level - 1}'] * fan_out)}]")
    return "\n".join(lines) + "\n"


def protocol_bomb(fan_out: int) -> str:
    """A valid-looking protocol of stages x phases x events x transitions x effects, ``fan_out`` each,
    written in about a kilobyte with aliases (fan_out**5 effects once expanded)."""
    effects = "&ef [" + ", ".join(["pump := running"] * fan_out) + "]"
    transitions = "&ts [&tr {do: " + effects + ", next: end}" + ", *tr" * (fan_out - 1) + "]"
    events = "{POKE(p0): " + transitions + "".join(f", POKE(p{i}): *ts" for i in range(1, fan_out)) + "}"
    phases = "{ph0: &ph {on: " + events + "}" + "".join(f", ph{i}: *ph" for i in range(1, fan_out)) + "}"
    stages = "[&st {name: s, trials: 1, trial: {phases: " + phases + "}}" + ", *st" * (fan_out - 1) + "]"
    actions = "".join(f"    POKE(p{i}): always\n" for i in range(fan_out))
    return (
        "name: bomb\nbox:\n  locations: [home, dispenser]\n  start: home\n"
        "  devices:\n    pump: {states: [off, running], at: dispenser}\n"
        f"  actions:\n    GOTO(*): always\n{actions}stages: {stages}\n"
    )


def merge_bomb(levels: int) -> str:
    """Each level merges the one before twice (``<<: [*a, *a]``): PyYAML before 6.0.4 doubled the
    merged pairs at every level (2**levels of them) inside flatten_mapping."""
    lines = ["l0: &l0 {k: v}"]
    for level in range(1, levels + 1):
        lines.append(f"l{level}: &l{level} {{<<: [*l{level - 1}, *l{level - 1}], k{level}: v}}")
    return "\n".join(lines) + "\n"


def test_billion_laughs_is_refused_at_the_alias_that_crosses_the_limit() -> None:
    text = laughs(9)  # 2 * 10**9 nodes once expanded, in 500 bytes
    problem = yaml_problem(text)
    assert f"more than {MAX_NODES:,}" in problem.message and "MAX_NODES" in problem.message
    # count as the limit does: the top-level mapping, then per line a key and a list of aliases
    sizes = [2]  # [lol]
    for _level in range(1, 10):
        sizes.append(1 + 10 * sizes[-1])
    total, level = 1, 0
    while total + 1 + sizes[level] <= MAX_NODES:  # the whole line fits: its key and its list
        total += 1 + sizes[level]
        level += 1
    total += 2  # the key and the list of the line that crosses the limit
    crossing = next(j for j in range(1, 11) if total + j * sizes[level - 1] > MAX_NODES)
    line = text.splitlines()[level]
    aliases = [index for index in range(len(line)) if line.startswith(f"*l{level - 1}", index)]
    assert (problem.line, problem.column) == (level + 1, aliases[crossing - 1] + 1)
    assert problem.message == (
        f"the document is too large: with the alias '*l{level - 1}' ({sizes[level - 1]:,} nodes) it has more "
        f"than {MAX_NODES:,} values, lists and mappings, aliases counted at every use (MAX_NODES)"
    )


def test_the_protocol_bomb_of_the_issue_is_refused_at_its_alias() -> None:
    text = protocol_bomb(15)
    assert len(text) < 1500
    with pytest.raises(ProtocolError) as caught:
        parse_protocol(text, "bomb.yaml")
    (problem,) = caught.value.problems
    match = re.match(r"the document is too large: with the alias '(\*\w+)' \(([\d,]+) nodes\)", problem.message)
    assert match, problem.message
    stages_line = text.splitlines()[-1]
    assert problem.line == len(text.splitlines())
    assert stages_line[problem.column - 1 :].startswith(match[1])  # the message names the alias it points at


def test_a_merge_bomb_is_refused_before_pyyaml_flattens_a_merge(monkeypatch: pytest.MonkeyPatch) -> None:
    def flatten_mapping(self: Any, node: yaml.MappingNode) -> None:
        raise AssertionError("flatten_mapping must not run on a document past the limit")

    monkeypatch.setattr(yaml.constructor.SafeConstructor, "flatten_mapping", flatten_mapping)
    problem = yaml_problem(merge_bomb(40))
    assert "the document is too large" in problem.message
    assert problem.message.startswith("the document is too large: with the alias '*l")


def test_merge_keys_within_the_limit_still_merge() -> None:
    data = parse_yaml(merge_bomb(8), "p.yaml").data
    assert data["l8"] == {"k": "v", **{f"k{level}": "v" for level in range(1, 9)}}


def test_an_alias_inside_the_node_it_names_is_refused() -> None:
    problem = yaml_problem("a: &a [1, *a]\n")
    assert (problem.line, problem.column) == (1, 11)
    assert problem.message == "the alias '*a' is inside the very node it names"
    problem = yaml_problem("a: &a {b: {c: *a}}\n")
    assert (problem.line, problem.column) == (1, 15)


def test_the_limit_counts_nodes_exactly(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(yaml_loader, "MAX_NODES", 20)
    # root mapping, 2 keys, the list &a (1 + 3 items) and the list of 3 aliases of it (1 + 3 * 4)
    exactly = "a: &a [1, 2, 3]\nb: [*a, *a, *a]\n"
    assert expanded_size(parse_yaml(exactly, "p.yaml").data) == 20
    problem = yaml_problem(exactly.replace("3]\n", "3, 4]\n"))
    assert (problem.line, problem.column) == (2, 13)  # the third alias passes 20
    problem = yaml_problem(exactly + "c: x\n")
    assert (problem.line, problem.column) == (3, 1)


@st.composite
def aliased_documents(draw: st.DrawFn) -> str:
    """Documents of anchored lists and mappings, each using earlier ones through aliases."""
    lines = []
    for index in range(draw(st.integers(1, 6))):
        item = st.just("x") if index == 0 else st.one_of(st.just("x"), st.integers(0, index - 1).map("*a{}".format))
        items = draw(st.lists(item, max_size=5))
        if draw(st.booleans()):
            body = "[" + ", ".join(items) + "]"
        else:
            body = "{" + ", ".join(f"k{i}: {item}" for i, item in enumerate(items)) + "}"
        lines.append(f"v{index}: &a{index} {body}")
    return "\n".join(lines) + "\n"


@settings(max_examples=100, deadline=None)
@given(aliased_documents(), st.integers(1, 400))
def test_a_document_loads_exactly_when_its_expanded_size_is_within_the_limit(text: str, limit: int) -> None:
    size = expanded_size(yaml.safe_load(text))
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(yaml_loader, "MAX_NODES", limit)
        if size <= limit:
            assert parse_yaml(text, "p.yaml").data == yaml.safe_load(text)
        else:
            assert "the document is too large" in yaml_problem(text).message


# --------------------------------------------------------------------------------------------------
# Depth
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("opener", "prefix"),
    [("[", "a: "), ("{", "a: "), ("[{a: ", "a: "), ("- ", "a:\n"), ("{a: [", "")],
    ids=["flow-lists", "flow-mappings", "lists-of-mappings", "block-lists-on-one-line", "mixed"],
)
def test_nesting_ten_thousand_deep_is_refused_where_it_passes_the_limit(opener: str, prefix: str) -> None:
    text = prefix + opener * 10_000 + "x\n"
    problem = yaml_problem(text)
    assert problem.message.startswith(f"nested too deeply: more than {MAX_DEPTH} lists and mappings")
    line_number = prefix.count("\n") + 1
    line = text.splitlines()[line_number - 1]
    starts = [index for index, char in enumerate(line) if char in "[{-"]
    # the collection refused is the one past MAX_DEPTH, counting the top-level mapping 'a:' if any
    refused = starts[MAX_DEPTH - 1] if prefix else starts[MAX_DEPTH]
    assert (problem.line, problem.column) == (line_number, refused + 1)


def test_block_nesting_past_the_limit_is_located() -> None:
    text = "".join(f"{'  ' * depth}k{depth}:\n" for depth in range(MAX_DEPTH + 5))
    problem = yaml_problem(text)
    assert problem.message.startswith("nested too deeply")
    assert (problem.line, problem.column) == (MAX_DEPTH + 1, 2 * MAX_DEPTH + 1)


def test_nesting_up_to_the_limit_loads() -> None:
    data = parse_yaml("a: " + "[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1) + "\n", "p.yaml").data
    depth = 0
    value = data["a"]
    while isinstance(value, list):
        depth += 1
        value = value[0] if value else None
    assert depth == MAX_DEPTH - 1


# --------------------------------------------------------------------------------------------------
# Large protocols that are fine
# --------------------------------------------------------------------------------------------------


def large_protocol(stages: int) -> str:
    """A realistic long protocol: ``stages`` stages of a DMTS-like trial, shared through aliases."""
    head = """\
name: large
box:
  locations: [sw1-loc, dispenser, sw2-loc, port-loc]
  start: port-loc
  devices:
    switch1: {states: [retracted, extended], at: sw1-loc}
    switch2: {states: [retracted, extended], at: sw2-loc}
    light: {states: [off, on], at: port-loc}
    pump: {states: [off, running], at: dispenser, reverts: {after: 1, to: off}}
  stimuli:
    SEE(switch1): switch1 = extended
    SEE(switch2): switch2 = extended
    SEE(light): light = on
    HEAR(pump): pump = running
  actions:
    GOTO(*): always
    PRESS(switch1): AT(sw1-loc) & switch1 = extended
    PRESS(switch2): AT(sw2-loc) & switch2 = extended
    POKE(poke-port): AT(port-loc)
  reinforcers:
    RECEIVE(water): {primary: true, when: pump = running, delay: 1, at: dispenser, available_for: 3}
stages:
  - name: stage0
    trials: 20
    trial: &trial
      variables:
        sample: alternate(switch1, switch2)
        other: other($sample)
      phases:
        sample:
          enter: [$sample := extended]
          on:
            PRESS($sample): {do: [$sample := retracted, light := on], next: delay}
          timeout: {after: 60, do: [$sample := retracted], outcome: omission, next: end}
        delay:
          on:
            POKE(poke-port): {do: [light := off, $sample := extended, $other := extended], next: match}
          timeout: {after: 60, do: [light := off], outcome: omission, next: end}
        match:
          on:
            PRESS($sample):
              {do: [switch1 := retracted, switch2 := retracted, pump := running], outcome: correct, next: drink}
            PRESS($other): {do: [switch1 := retracted, switch2 := retracted], outcome: incorrect, next: end}
          timeout: {after: 60, do: [switch1 := retracted, switch2 := retracted], outcome: omission, next: end}
        drink:
          on:
            RECEIVE(water): {next: end}
          timeout: {after: 4, next: end}
      inter_trial: uniform(9, 15)
"""
    rest = "".join(f"  - {{name: stage{index}, trials: 20, trial: *trial}}\n" for index in range(1, stages))
    return head + rest


def test_a_long_protocol_with_shared_trials_loads() -> None:
    text = large_protocol(200)
    document = parse_yaml(text, "large.yaml")
    size = expanded_size(document.data)
    assert 0.2 * MAX_NODES < size < MAX_NODES  # large, but within the limit
    loaded = parse_protocol(text, "large.yaml")
    assert len(loaded.protocol.stages) == 200
