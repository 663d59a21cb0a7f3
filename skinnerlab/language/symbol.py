"""Symbols: the interned atoms of the predictor language (predicates and terms), hashed in C.

A symbol is built once per text and reused, so equality is identity. It is an ``int`` whose value
is the CRC-32 of its text: Python then hashes it in C (an ``int``'s hash is its value), which
matters because the learner's per-step loop looks symbols up in dicts and sets hundreds of times a
step (the hot path; docs/model.md, "Speed"), and the hash, being derived from the text, is the same in
every process, so set orders and hence traces are reproducible. Little else of ``int`` is kept:
symbols order and format by their text, are always true, and refuse arithmetic and comparison
with numbers. What cannot be refused from Python: a JSON encoder, or indexing a list, would see
the number, so serialise symbols with ``str()``.
"""

from __future__ import annotations

from typing import Any, NoReturn, Self
from zlib import crc32

__all__ = ["Symbol"]


class Symbol(int):
    """An immutable, interned value named by its text; subclasses set the attributes."""

    _text: str

    def __new__(cls, text: str) -> Self:
        self = super().__new__(cls, crc32(text.encode()))
        object.__setattr__(self, "_text", text)
        return self

    def __setattr__(self, key: str, value: object) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    def __delattr__(self, key: str) -> None:
        raise AttributeError(f"{type(self).__name__} is immutable")

    __hash__ = int.__hash__  # the C slot: the value, the text's CRC-32

    def __eq__(self, other: object) -> bool:
        return self is other  # interned: one object per text (and two texts may share a CRC)

    def __ne__(self, other: object) -> bool:
        return self is not other

    def __lt__(self, other: object) -> bool:
        return self._text < _text_of(other)

    def __le__(self, other: object) -> bool:
        return self._text <= _text_of(other)

    def __gt__(self, other: object) -> bool:
        return self._text > _text_of(other)

    def __ge__(self, other: object) -> bool:
        return self._text >= _text_of(other)

    def __bool__(self) -> bool:
        return True

    def __str__(self) -> str:
        return self._text

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self._text!r})"

    def __format__(self, spec: str) -> str:
        return format(self._text, spec)

    def __copy__(self) -> Self:
        return self

    def __deepcopy__(self, memo: dict[int, Any]) -> Self:
        return self

    def _no_arithmetic(self, *_: Any) -> NoReturn:
        raise TypeError(f"a {type(self).__name__.lower()} is not a number: {self._text}")

    __add__ = __radd__ = __sub__ = __rsub__ = __mul__ = __rmul__ = _no_arithmetic
    __truediv__ = __rtruediv__ = __floordiv__ = __rfloordiv__ = __mod__ = __rmod__ = _no_arithmetic
    __pow__ = __rpow__ = __divmod__ = __rdivmod__ = __neg__ = __pos__ = __abs__ = _no_arithmetic
    __and__ = __rand__ = __or__ = __ror__ = __xor__ = __rxor__ = __invert__ = _no_arithmetic
    __lshift__ = __rlshift__ = __rshift__ = __rrshift__ = _no_arithmetic


def _text_of(other: object) -> str:
    """The text of a symbol to order against; anything else (an int above all) is refused."""
    if isinstance(other, Symbol):
        return other._text
    raise TypeError(f"a symbol orders against symbols, not {type(other).__name__}")
