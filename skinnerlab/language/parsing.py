"""The one parsing machinery of skinnerlab's notations: predictors, expressions and (next) schedules.

A :class:`Grammar` is a Lark grammar from the package's data (``grammars/*.lark``, found by
:mod:`skinnerlab.resources`) with what is particular to it: its start symbols, the transformer that
builds its values, its words for lark's terminals and its error class. Everything else is here,
once: the LALR parser, built on first use and kept; the refusal of a non-text (``TypeError``, a
programmer's misuse); the limits of :mod:`.limits`, checked before Lark sees the text; and the
wording of every parse error in people's words ("expected a term after '&', found the end of the
text"), never lark's terminal names, located at its 1-based line and column, with a caret.

Lines end at ``\\n`` (as lark counts them), a column counts characters from the line's start, and
"the end of the text" is where a next character would go.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import cached_property
from typing import Any, NamedTuple

from lark import Lark, Token, Transformer
from lark.exceptions import UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from skinnerlab.errors import NotationError
from skinnerlab.language.limits import check_text, position
from skinnerlab.resources import grammar_path

__all__ = ["Grammar", "TextFaultError", "Unexpected"]


class TextFaultError(Exception):
    """Raised by a transformer at a fault the grammar does not express (a rate above 1, a repeated term).

    ``offset`` is the character offset of the fault in the text; with ``back_to``, the fault is at
    the last ``back_to`` before ``offset`` (a temporal tag's ':', which whitespace may separate from it).
    """

    def __init__(self, message: str, offset: int, back_to: str | None = None) -> None:
        super().__init__(message)
        self.message, self.offset, self.back_to = message, offset, back_to

    @classmethod
    def at(cls, token: Token, message: str) -> TextFaultError:
        """A fault at ``token``."""
        return cls(message, token.start_pos or 0)


class Unexpected(NamedTuple):
    """What the parser met where it stopped, in the terms a grammar's wording needs."""

    start: str
    """The start symbol being parsed (``predictor``, ``condition``, ...)."""
    found: str
    """What was met, in words: ``'&'``, ``the character '$'``, ``the end of the text``."""
    expected: frozenset[str]
    """The names of the terminals the parser would have accepted there."""
    tokens: list[Token]
    """The tokens before the fault, in order (never empty: a fault at the first token is worded here)."""


class Grammar:
    """A notation's grammar: parses its start symbols to values, raising its error class worded and located.

    ``starts`` maps each start symbol to what it is, with an example ("a term such as 'HEAR(pump)'"),
    for a text that goes wrong at its first token. ``words`` maps terminal names to words, in the
    order an "expected ..." list gives them; ``hidden`` terminals are never listed. ``message``
    words a fault after the first token (by default, the list of what was expected); it may call
    :meth:`listed`. ``nesting_keywords`` are the words the nesting limit counts (``not``).
    """

    def __init__(
        self,
        file: str,
        *,
        starts: Mapping[str, str],
        transformer: Callable[[], Transformer[Token, Any]],
        words: Mapping[str, str],
        error: type[NotationError],
        lexer: str = "basic",
        hidden: frozenset[str] = frozenset(),
        nesting_keywords: frozenset[str] = frozenset(),
        message: Callable[[Grammar, Unexpected], str] | None = None,
    ) -> None:
        self.file, self.starts, self.words, self.error = file, dict(starts), dict(words), error
        self.hidden, self.nesting_keywords = hidden, nesting_keywords
        self._transformer, self._lexer = transformer, lexer
        self._message = message or Grammar.listing

    @cached_property
    def parser(self) -> Lark:
        """The LALR parser, built on first use and kept; it transforms straight to values, without a tree."""
        return Lark(
            grammar_path(self.file).read_text(encoding="utf-8"),
            parser="lalr",
            lexer=self._lexer,
            start=list(self.starts),
            transformer=self._transformer(),
            maybe_placeholders=True,
        )

    def parse(self, text: str, start: str) -> Any:
        """The value of ``text`` read as ``start``; raises the grammar's error (TypeError for a non-text)."""
        if not isinstance(text, str):
            article = "an" if start[:1] in "aeiou" else "a"
            raise TypeError(f"expected the text of {article} {start}, not {type(text).__name__}")
        check_text(text, f"the {start}", keywords=self.nesting_keywords, error=self.error)
        try:
            return self.parser.parse(text, start=start)
        except TextFaultError as fault:
            offset = fault.offset if fault.back_to is None else text.rfind(fault.back_to, 0, fault.offset)
            raise self.error(fault.message, text, *position(text, offset)) from None
        except UnexpectedInput as error:
            raise self._reworded(error, text, start) from None

    # --- wording lark's errors -------------------------------------------------------------------

    def listed(self, expected: frozenset[str]) -> str:
        """``expected`` in words, in the order of :attr:`words`: "'&', ':' or the end of the text"."""
        order = list(self.words)
        ranked = sorted(expected, key=lambda name: order.index(name) if name in order else len(order))
        phrases = [self.words.get(name, name) for name in ranked if name not in self.hidden]
        if not phrases:
            return "nothing more"
        return phrases[0] if len(phrases) == 1 else ", ".join(phrases[:-1]) + " or " + phrases[-1]

    def listing(self, unexpected: Unexpected) -> str:
        """The plain wording: "expected X, Y or Z, found W"."""
        return f"expected {self.listed(unexpected.expected)}, found {unexpected.found}"

    def _reworded(self, error: UnexpectedInput, text: str, start: str) -> NotationError:
        at_end = isinstance(error, UnexpectedToken) and error.token.type == "$END"
        if isinstance(error, UnexpectedToken):
            offset = len(text) if at_end else error.token.start_pos
            # lark leaves both sets empty when the fault is found after a reduction; ask again
            expected = set(error.accepts or error.expected)
            found = "the end of the text" if at_end else f"'{error.token.value}'"
        elif isinstance(error, UnexpectedCharacters):
            offset, expected, found = error.pos_in_stream, set(), f"the character '{error.char}'"
        else:  # UnexpectedEOF, which an LALR parser does not raise
            offset, expected, found = len(text), set(), "the end of the text"
        offset = len(text) if offset is None else offset
        expected = expected or self._accepted_after(text[:offset], start)
        tokens = self._tokens_before(text[:offset])
        if not tokens:
            message = f"expected {self.starts[start]}, found {found}"
        else:
            message = self._message(self, Unexpected(start, found, frozenset(expected), tokens))
        return self.error(message, text, *position(text, offset))

    def _accepted_after(self, prefix: str, start: str) -> set[str]:
        """What the parser would accept after ``prefix`` (for a character the lexer rejects)."""
        try:
            interactive = self.parser.parse_interactive(prefix, start=start)
            interactive.exhaust_lexer()
            return set(interactive.accepts())
        except (UnexpectedInput, TextFaultError):
            return set()

    def _tokens_before(self, prefix: str) -> list[Token]:
        """The tokens of ``prefix`` (lexing stops at a character the lexer rejects)."""
        tokens: list[Token] = []
        try:
            for token in self.parser.lex(prefix):
                tokens.append(token)
        except UnexpectedCharacters:
            pass
        return tokens
