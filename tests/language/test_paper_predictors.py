"""Every predictor printed in the paper parses, prints canonically and re-parses to an equal value."""

from __future__ import annotations

from typing import NamedTuple

import pytest

from skinnerlab.language import (
    ASCII_ARROW,
    Predicate,
    Predictor,
    TemporalTag,
    Term,
    parse_conjunction,
    parse_predictor,
)


class Printed(NamedTuple):
    """A predictor as printed in the paper and the canonical text it must print back as."""

    where: str
    text: str
    canonical: str


# Copied from the paper (Touretzky & Saksida 1997, Adaptive Behavior 5(3/4):219-247). The figures
# print the arrow as "  $\leftarrow$  " (two spaces each side), kept here as "  ←  "; §2.4 and
# §4.2 print the predictors as LaTeX, transcribed with ← and "\ \&\ " as "  &  ".
FIGURE_4 = [
    Printed(
        "Figure 4",
        "RECEIVE(water)  ←  HEAR(pump) & GOTO(dispenser)",
        "RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)",
    ),
    Printed(
        "Figure 4",
        "HEAR(pump)  ←  PRESS(switch1):past & PRESS(switch1)",
        "HEAR(pump) ← PRESS(switch1):past & PRESS(switch1)",
    ),
    Printed(
        "Figure 4",
        "HEAR(pump)  ←  PRESS(switch2):past & PRESS(switch2)",
        "HEAR(pump) ← PRESS(switch2):past & PRESS(switch2)",
    ),
    Printed(
        "Figure 4",
        "SEE(light)  ←  NOT(reinforced):past & PRESS(switch1)",
        "SEE(light) ← NOT(reinforced):past & PRESS(switch1)",
    ),
    Printed(
        "Figure 4",
        "SEE(light)  ←  NOT(reinforced):past & PRESS(switch2)",
        "SEE(light) ← NOT(reinforced):past & PRESS(switch2)",
    ),
    Printed(
        "Figure 4",
        "SEE(switch1)  ←  SEE(light) & POKE(poke-port)",
        "SEE(switch1) ← SEE(light) & POKE(poke-port)",
    ),
    Printed(
        "Figure 4",
        "SEE(switch2)  ←  SEE(light) & POKE(poke-port)",
        "SEE(switch2) ← SEE(light) & POKE(poke-port)",
    ),
    Printed(
        "Figure 4",
        "CAN(PRESS(switch1))  ←  SEE(switch1) & GOTO(sw1-loc)",
        "CAN(PRESS(switch1)) ← SEE(switch1) & GOTO(sw1-loc)",
    ),
    Printed(
        "Figure 4",
        "CAN(PRESS(switch2))  ←  SEE(switch2) & GOTO(sw2-loc)",
        "CAN(PRESS(switch2)) ← SEE(switch2) & GOTO(sw2-loc)",
    ),
    Printed(
        "Figure 4",
        "CAN(POKE(poke-port))  ←  AT(port-loc):fut",
        "CAN(POKE(poke-port)) ← AT(port-loc):fut",
    ),
]

FIGURE_6 = [
    Printed(
        "Figure 6",
        "293: SEE(switch1)  ←  AT(port-loc):past & NOT(reinforced):prev & GOTO(sw1-loc):prev",
        "293: SEE(switch1) ← AT(port-loc):past & NOT(reinforced):prev & GOTO(sw1-loc):prev",
    ),
    Printed(
        "Figure 6",
        "148: SEE(light)  ←  NOT(reinforced):past & SEE(switch2):prev & GOTO(sw2-loc):prev",
        "148: SEE(light) ← NOT(reinforced):past & SEE(switch2):prev & GOTO(sw2-loc):prev",
    ),
    Printed(
        "Figure 6",
        "107: SEE(light)  ←  NOT(reinforced):past & PRESS(switch2)",
        "107: SEE(light) ← NOT(reinforced):past & PRESS(switch2)",
    ),
    Printed(
        "Figure 6",
        "230: SEE(switch1)  ←  AT(sw1-loc):past & SEE(light):prev & GOTO(port-loc):prev",
        "230: SEE(switch1) ← AT(sw1-loc):past & SEE(light):prev & GOTO(port-loc):prev",
    ),
    Printed(
        "Figure 6",
        "299: SEE(switch2)  ←  SEE(light):prev & POKE(poke-port)",
        "299: SEE(switch2) ← SEE(light):prev & POKE(poke-port)",
    ),
    Printed(
        "Figure 6",
        "44: CAN(PRESS(switch2))  ←  SEE(switch2) & GOTO(sw2-loc)",
        "44: CAN(PRESS(switch2)) ← SEE(switch2) & GOTO(sw2-loc)",
    ),
    Printed(
        "Figure 6",
        "211: HEAR(pump)  ←  PRESS(switch2):past & SEE(switch1) & PRESS(switch2)",
        "211: HEAR(pump) ← PRESS(switch2):past & SEE(switch1) & PRESS(switch2)",
    ),
    Printed(
        "Figure 6",
        "25: RECEIVE(water)  ←  HEAR(PUMP) & AT(A2):fut",
        "25: RECEIVE(water) ← HEAR(PUMP) & AT(A2):fut",
    ),
]

MAGAZINE = [
    Printed(
        "§2.3",
        "# 1: RECEIVE(water) ← GOTO(dispenser) [0.154]",
        "1: RECEIVE(water) ← GOTO(dispenser) [0.154]",
    ),
    Printed(
        "§2.3",
        "# 2: RECEIVE(water) ← HEAR(pump) [0.3]",
        "2: RECEIVE(water) ← HEAR(pump) [0.3]",
    ),
    Printed(
        "§2.3",
        "# 3: RECEIVE(water) ← HEAR(pump) & GOTO(dispenser) [1.0]",
        "3: RECEIVE(water) ← HEAR(pump) & GOTO(dispenser) [1.0]",
    ),
]

SECTION_2_4 = [
    Printed("§2.4", "HEAR(pump) ← PRESS(bar) [1.0]", "HEAR(pump) ← PRESS(bar) [1.0]"),
    Printed(
        "§2.4",
        "CAN(PRESS(bar)) ← AT(ne-corner):fut [1.0]",
        "CAN(PRESS(bar)) ← AT(ne-corner):fut [1.0]",
    ),
]

SECTION_3_1 = [
    Printed("§3.1", "HEAR(pump)  ←  PRESS(switch1)", "HEAR(pump) ← PRESS(switch1)"),
    Printed(
        "§3.1",
        "CAN(PRESS(switch1))  ←  SEE(switch1) & GOTO(sw1-loc)",
        "CAN(PRESS(switch1)) ← SEE(switch1) & GOTO(sw1-loc)",
    ),
    Printed(
        "§3.1",
        "SEE(switch1)  ←  SEE(light) & POKE(poke-port)",
        "SEE(switch1) ← SEE(light) & POKE(poke-port)",
    ),
    Printed(
        "§3.1",
        "SEE(light)  ←  NOT(reinforced):past & PRESS(switch1)",
        "SEE(light) ← NOT(reinforced):past & PRESS(switch1)",
    ),
    # The paper's typo PRESSS must parse; a protocol check that knows the vocabulary flags it.
    Printed(
        "§3.1",
        "HEAR(pump)  ←  PRESSS(switch1):past & PRESS(switch1)",
        "HEAR(pump) ← PRESSS(switch1):past & PRESS(switch1)",
    ),
]

SECTION_4_1 = [
    Printed(
        "§4.1",
        "RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)",
        "RECEIVE(water) ← HEAR(pump) & GOTO(dispenser)",
    ),
    Printed(
        "§4.1",
        "RECEIVE(water) ← HEAR(pump) & AT(dispenser):fut",
        "RECEIVE(water) ← HEAR(pump) & AT(dispenser):fut",
    ),
    Printed(
        "§4.1",
        "HEAR(pump) ← PRESS(switch1):past & SEE(switch2) & PRESS(switch1)",
        "HEAR(pump) ← PRESS(switch1):past & SEE(switch2) & PRESS(switch1)",
    ),
    Printed(
        "§4.1",
        "SEE(switch1) ← AT(sw1-loc):prev & SEE(light):prev & POKE(poke-port)",
        "SEE(switch1) ← AT(sw1-loc):prev & SEE(light):prev & POKE(poke-port)",
    ),
    Printed(
        "§4.1",
        "SEE(switch2) ← NOT(reinforced):past & SEE(light):past & POKE(poke-port)",
        "SEE(switch2) ← NOT(reinforced):past & SEE(light):past & POKE(poke-port)",
    ),
]

SECTION_4_2 = [
    Printed(
        "§4.2",
        "SENSE(reward) ← HOLDING(pink-toy)  &  DROP-AT(loc1)",
        "SENSE(reward) ← HOLDING(pink-toy) & DROP-AT(loc1)",
    ),
    Printed(
        "§4.2",
        "SENSE(reward) ← HOLDING(green-toy)  &  DROP-AT(loc3)",
        "SENSE(reward) ← HOLDING(green-toy) & DROP-AT(loc3)",
    ),
]

ALL = FIGURE_4 + FIGURE_6 + MAGAZINE + SECTION_2_4 + SECTION_3_1 + SECTION_4_1 + SECTION_4_2
IDS = [f"{p.where}: {p.text}" for p in ALL]


def parsed(section: list[Printed]) -> list[Predictor]:
    return [parse_predictor(p.text) for p in section]


def test_the_corpus_is_complete() -> None:
    assert (len(FIGURE_4), len(FIGURE_6), len(MAGAZINE)) == (10, 8, 3)
    assert len(ALL) == 35


@pytest.mark.parametrize("printed", ALL, ids=IDS)
def test_prints_the_canonical_text(printed: Printed) -> None:
    assert str(parse_predictor(printed.text)) == printed.canonical


@pytest.mark.parametrize("printed", ALL, ids=IDS)
def test_canonical_text_reparses_to_an_equal_value(printed: Printed) -> None:
    value = parse_predictor(printed.text)
    again = parse_predictor(str(value))
    assert again == value
    assert hash(again) == hash(value)
    assert again.consequent is value.consequent
    assert again.antecedent.terms == value.antecedent.terms
    assert str(again) == printed.canonical


@pytest.mark.parametrize("printed", ALL, ids=IDS)
def test_ascii_printing(printed: Printed) -> None:
    value = parse_predictor(printed.text)
    ascii_text = value.text(ascii=True)
    assert ascii_text == printed.canonical.replace("←", ASCII_ARROW)
    assert ascii_text.isascii()
    assert parse_predictor(ascii_text) == value


@pytest.mark.parametrize("printed", ALL, ids=IDS)
def test_the_written_text_without_extra_spaces_also_parses(printed: Printed) -> None:
    squeezed = printed.text.replace(" ", "").replace("#", "")
    assert parse_predictor(squeezed) == parse_predictor(printed.text)


def test_figure_6_identifiers_and_no_rates() -> None:
    assert [p.identifier for p in parsed(FIGURE_6)] == [293, 148, 107, 230, 299, 44, 211, 25]
    assert all(p.reward_rate is None for p in parsed(FIGURE_6))


def test_figure_4_has_no_identifiers_or_rates() -> None:
    assert all(p.identifier is None and p.reward_rate is None for p in parsed(FIGURE_4))
    assert len(set(parsed(FIGURE_4))) == 10


def test_magazine_listing_identifiers_and_rates() -> None:
    values = parsed(MAGAZINE)
    assert [p.identifier for p in values] == [1, 2, 3]
    assert [p.reward_rate for p in values] == [0.154, 0.3, 1.0]
    assert all(isinstance(p.reward_rate, float) for p in values)
    assert {p.consequent for p in values} == {Predicate("RECEIVE", "water")}
    # Predictor 3 is the conjunction of the first two antecedents.
    first, second, third = values
    assert third.antecedent.term_set == first.antecedent.term_set | second.antecedent.term_set


def test_section_2_4_rates() -> None:
    assert [p.reward_rate for p in parsed(SECTION_2_4)] == [1.0, 1.0]


def test_nested_can_argument_is_a_predicate() -> None:
    value = parse_predictor("CAN(PRESS(bar)) ← AT(ne-corner):fut [1.0]")
    consequent = value.consequent
    assert consequent.name == "CAN"
    assert isinstance(consequent.argument, Predicate)
    assert consequent.argument is Predicate("PRESS", "bar")
    assert consequent.argument.argument == "bar"
    assert consequent.innermost == "bar"
    (term,) = value.antecedent.terms
    assert term.predicate is Predicate("AT", "ne-corner")
    assert term.tag is TemporalTag.FUT


def test_figure_6_tags_in_written_order() -> None:
    by_id = {p.identifier: p for p in parsed(FIGURE_6)}
    tags_293 = [t.tag for t in by_id[293].antecedent.terms]
    assert tags_293 == [TemporalTag.PAST, TemporalTag.PREV, TemporalTag.PREV]
    assert [str(t.predicate) for t in by_id[293].antecedent] == [
        "AT(port-loc)",
        "NOT(reinforced)",
        "GOTO(sw1-loc)",
    ]
    tags_211 = [t.tag for t in by_id[211].antecedent.terms]
    assert tags_211 == [TemporalTag.PAST, TemporalTag.NOW, TemporalTag.NOW]
    # The same predicate with two tags is two distinct terms.
    first, _, last = by_id[211].antecedent.terms
    assert first.predicate is last.predicate
    assert first is not last


def test_figure_6_predictor_25_keeps_its_printed_case() -> None:
    value = parse_predictor(FIGURE_6[-1].text)
    hear, at = value.antecedent.terms
    assert (hear.predicate.name, hear.predicate.argument, hear.tag) == ("HEAR", "PUMP", TemporalTag.NOW)
    assert (at.predicate.name, at.predicate.argument, at.tag) == ("AT", "A2", TemporalTag.FUT)
    assert hear.predicate is not Predicate("HEAR", "pump")


def test_typo_and_hyphenated_names_are_kept_verbatim() -> None:
    typo = parse_predictor(SECTION_3_1[-1].text)
    assert typo.antecedent.terms[0].predicate.name == "PRESSS"
    assert typo.antecedent.terms[1].predicate.name == "PRESS"
    pink = parse_predictor(SECTION_4_2[0].text)
    assert pink.consequent is Predicate("SENSE", "reward")
    assert [(t.predicate.name, t.predicate.argument) for t in pink.antecedent] == [
        ("HOLDING", "pink-toy"),
        ("DROP-AT", "loc1"),
    ]


def test_figure_6_107_is_figure_4s_rule_with_an_identifier() -> None:
    fig6_107 = parse_predictor(FIGURE_6[2].text)
    fig4 = parse_predictor(FIGURE_4[4].text)
    assert fig6_107 != fig4
    assert fig6_107.rule == fig4
    assert fig6_107.rule.identifier is None


def test_same_rule_printed_in_two_sections_is_equal() -> None:
    assert parse_predictor(FIGURE_4[0].text) == parse_predictor(SECTION_4_1[0].text)
    assert parse_predictor(FIGURE_4[3].text) == parse_predictor(SECTION_3_1[3].text)
    assert parse_predictor(FIGURE_4[7].text) == parse_predictor(SECTION_3_1[1].text)


def test_the_two_equivalent_water_predictors_of_4_1_differ() -> None:
    goto, at = parsed(SECTION_4_1[:2])
    assert goto != at
    assert goto.consequent is at.consequent
    assert goto.antecedent.terms[0] is at.antecedent.terms[0]


@pytest.mark.parametrize(
    ("text", "canonical"),
    [
        # §2.2: the DMTS match relation, with an explicit :now that prints without it.
        ("PRESS(switch1):past & PRESS(switch1):now", "PRESS(switch1):past & PRESS(switch1)"),
        # §2.5: the antecedent of a hypothetical bar-pressing predictor.
        ("SEE(light) & PRESS(bar)", "SEE(light) & PRESS(bar)"),
    ],
)
def test_paper_conjunctions(text: str, canonical: str) -> None:
    value = parse_conjunction(text)
    assert str(value) == canonical
    assert parse_conjunction(canonical) == value


def test_now_is_implied_and_dropped() -> None:
    explicit = parse_conjunction("PRESS(switch1):past & PRESS(switch1):now")
    assert explicit.terms[1] is Term(Predicate("PRESS", "switch1"))
    assert explicit.terms[1].tag is TemporalTag.NOW
    with_now = parse_predictor("HEAR(pump) ← PRESS(switch1):past & PRESS(switch1):now")
    assert with_now == parse_predictor(FIGURE_4[1].text)
    assert ":now" not in str(with_now)
