"""Flags and numeric comparisons of trial variables fold to constants when a trial's phases compile."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from skinnerlab.box.compile import ALWAYS, NEVER, Situation, compile_condition, compile_effect
from skinnerlab.engine.variables import FLAG_VALUES
from skinnerlab.language.expression_grammar import parse_condition, parse_effect

NO_DOMAINS: dict[str, frozenset[str]] = {}


def compiled(
    text: str,
    bindings: dict[str, str],
    flags: dict[str, bool] | None = None,
    domains: dict[str, frozenset[str]] | None = None,
) -> object:
    return compile_condition(parse_condition(text), bindings, flags or {}, domains or NO_DOMAINS)


@pytest.mark.parametrize(
    ("text", "ratio", "holds"),
    [
        ("$ratio >= 5", "5", True),
        ("$ratio >= 5", "4", False),
        ("$ratio > 5", "5", False),
        ("$ratio > 5", "6", True),
        ("$ratio < 5", "4", True),
        ("$ratio < 5", "5", False),
        ("$ratio <= 5", "5", True),
        ("$ratio <= 5", "6", False),
        ("$ratio = 5", "5", True),
        ("$ratio = 5", "05", True),  # compared as numbers, not as text
        ("$ratio = 5.0", "5", True),
        ("$ratio != 5", "5", False),
        ("$ratio != 5", "7", True),
        ("$ratio > 4.5", "5", True),
        ("$ratio > -1", "0", True),
        ("7 > $ratio", "6", True),
        ("7 > $ratio", "7", False),
        ("$ratio < 9223372036854775807", "9223372036854775806", True),
        ("$ratio < 9223372036854775807", "9223372036854775807", False),  # exact, no float rounding
    ],
)
def test_a_comparison_with_a_number_folds(text: str, ratio: str, holds: bool) -> None:
    assert compiled(text, {"ratio": ratio}) is (ALWAYS if holds else NEVER)


@pytest.mark.parametrize(("ratio", "floor", "holds"), [("3", "5", False), ("5", "5", True), ("10", "9", True)])
def test_a_comparison_of_two_variables_folds(ratio: str, floor: str, holds: bool) -> None:
    assert compiled("$ratio >= $floor", {"ratio": ratio, "floor": floor}) is (ALWAYS if holds else NEVER)


def test_a_comparison_of_a_name_valued_variable_is_a_value_error() -> None:
    # The checker refuses this in a protocol; a protocol built around it fails loudly, not silently.
    with pytest.raises(ValueError, match=r"in '\$side >= 5': \$side is 'left', which is not a number"):
        compiled("$side >= 5", {"side": "left"})


def test_a_drawn_flag_folds_by_its_value() -> None:
    assert compiled("$probe", {"probe": "true"}) is ALWAYS
    assert compiled("$probe", {"probe": "false"}) is NEVER
    assert compiled("not $probe", {"probe": "false"}) is ALWAYS
    # Compared with a value, as the engine compiles it: with the drawer's domains.
    flag_domain = {"probe": FLAG_VALUES}
    assert compiled("$probe = true", {"probe": "true"}, domains=flag_domain) is ALWAYS
    assert compiled("$probe = true", {"probe": "false"}, domains=flag_domain) is NEVER
    assert compiled("$probe != true", {"probe": "true"}, domains=flag_domain) is NEVER


def test_the_built_in_correction_flag_folds_bare_and_compared() -> None:
    assert compiled("$correction", {}, {"correction": True}) is ALWAYS
    assert compiled("$correction", {}, {"correction": False}) is NEVER
    assert compiled("$correction = true", {}, {"correction": True}) is ALWAYS
    assert compiled("$correction = false", {}, {"correction": True}) is NEVER
    assert compiled("$correction != true", {}, {"correction": False}) is ALWAYS


def test_folded_parts_leave_only_the_per_step_test() -> None:
    test = compiled("$ratio >= 5 & lever = extended | $probe", {"ratio": "6", "probe": "false"})
    assert test is not ALWAYS and test is not NEVER
    assert callable(test)
    assert test(Situation({"lever": "extended"}, "home")) is True
    assert test(Situation({"lever": "retracted"}, "home")) is False
    assert compiled("$ratio >= 5 & lever = extended", {"ratio": "4"}) is NEVER


def test_a_guarded_effect_with_a_false_comparison_is_dropped() -> None:
    effect = parse_effect("pump := running if $ratio > 3")
    assert compile_effect(effect, {"ratio": "2"}, {}, NO_DOMAINS) is None
    kept = compile_effect(effect, {"ratio": "4"}, {}, NO_DOMAINS)
    assert kept is not None and (kept.device, kept.state, kept.guard) == ("pump", "running", None)


@given(values=st.lists(st.booleans(), min_size=1, max_size=6), any_of=st.booleans())
def test_and_and_or_of_several_parts_hold_as_all_and_any_do(values: list[bool], any_of: bool) -> None:
    """``d0 = on & d1 = on & ...`` over devices set to random states: the compiled test holds
    exactly when ``all`` (or ``any``) of its parts do, and judges them left to right, stopping as
    they stop."""
    names = [f"d{i}" for i in range(len(values))]
    text = (" | " if any_of else " & ").join(f"{name} = on" for name in names)
    read: list[str] = []

    class Devices(dict[str, str]):
        def __getitem__(self, name: str) -> str:
            read.append(name)
            return super().__getitem__(name)

    devices = Devices({name: "on" if value else "off" for name, value in zip(names, values, strict=True)})
    test = compiled(text, {})
    assert test(Situation(devices, "home")) == (any(values) if any_of else all(values))
    stop = next((i for i, value in enumerate(values) if value is any_of), len(values) - 1)
    assert read == names[: stop + 1]
