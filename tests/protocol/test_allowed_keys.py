"""Tests of skinnerlab.protocol.allowed_keys: the keys a model allows, for unknown-key problems."""

from __future__ import annotations

from yaml_support import Stimuli, problems_of


def test_allowed_keys_through_a_callable_discriminator_and_aliases() -> None:
    problems = problems_of("stimuli:\n  a: {freq: 1, levl: 2}\n  b: {id: x, nam: 2}\n", Stimuli)
    assert [(p.line, p.column, p.message) for p in problems] == [
        (2, 16, "stimuli.a.levl: unknown key 'levl'; did you mean 'level'?; allowed keys: freq, level"),
        (3, 14, "stimuli.b.nam: unknown key 'nam'; allowed keys: id"),
    ]
