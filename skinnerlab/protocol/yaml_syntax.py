"""YAML syntax errors in plain words: PyYAML's scanner, parser and composer errors as located problems.

PyYAML says ``expected <block end>, but found '<scalar>'``; a protocol's author is told "unexpected
text after the value (if it belongs to the value, quote all of it)", at the line and column of the
fault (or of the bracket or quote left open).
"""

from __future__ import annotations

import re

import yaml

from skinnerlab.errors import Problem
from skinnerlab.protocol.scalar_positions import mark_position
from skinnerlab.protocol.yaml_loader import TAG_PREFIX, LimitError

__all__ = ["syntax_problem"]


def _token(found: str) -> str:
    """PyYAML's name for a token, in words."""
    words = {
        "<stream end>": "the end of the file",
        "<block end>": "the end of the block",
        "<block mapping start>": "a more indented mapping",
        "<block sequence start>": "a more indented list",
        "?": "a key",
        "-": "a list item '-'",
    }
    bare = found.strip("'")
    return words.get(bare, f"'{bare}'")


def syntax_problem(error: yaml.MarkedYAMLError, filename: str) -> Problem:
    """A YAML syntax (or composition, or construction) error as a located problem in plain words."""
    mark = error.problem_mark or error.context_mark
    problem = (error.problem or "").strip()
    if isinstance(error, LimitError) and mark is not None:
        return Problem(filename, *mark_position(mark), problem)
    context = (error.context or "").strip()
    where = ""
    if error.context_mark is not None:
        where = f"line {error.context_mark.line + 1}, column {error.context_mark.column + 1}"

    message = f"YAML syntax error: {problem}"
    if context and where:
        message += f" ({context} at {where})"
    if match := re.fullmatch(r"expected <block end>, but found (.*)", problem):
        in_list = "collection" in context or "sequence" in context
        if match[1] == "'<scalar>'":
            message = "unexpected text after the value (if it belongs to the value, quote all of it)"
        elif in_list and match[1] == "'?'":
            message = (
                f"a key cannot follow the items of the list that starts at {where} "
                "(a missing '- ', or wrong indentation)"
            )
        elif in_list:
            message = f"bad indentation: this line does not line up with the list that starts at {where}"
        else:
            message = f"bad indentation: this line does not line up with the keys of the mapping that starts at {where}"
    elif match := re.fullmatch(r"expected ',' or '([\]}])', but got (.*)", problem):
        opener = "[" if match[1] == "]" else "{"
        found = match[2].strip("'")
        same_line = mark is not None and error.context_mark is not None and mark.line == error.context_mark.line
        if found == ":" and same_line:  # on a later line, more likely a bracket left open
            message = f"unexpected ':' inside the '{opener}' at {where} (a value that contains ': ' must be quoted)"
        elif found in ("]", "}"):
            message = f"a '{found}' closes the '{opener}' at {where}: expected ',' or '{match[1]}'"
        else:
            message = f"the '{opener}' at {where} is not closed: expected ',' or '{match[1]}', found {_token(match[2])}"
    elif match := re.fullmatch(r"expected the node content, but found (.*)", problem):
        message = f"expected a value, found {_token(match[1])}"
    elif match := re.fullmatch(r"expected '<document start>', but found (.*)", problem):
        message = f"unexpected {_token(match[1])} after the end of the document (one bracket too many?)"
    elif problem == "sequence entries are not allowed here":
        message = "a list item '- ' cannot start on the line of its key; start the list on the next line"
    elif problem == "mapping values are not allowed here":
        message = "unexpected ':' (a value that contains ': ' must be quoted, or the line is indented too far)"
    elif match := re.fullmatch(r"found character '(.*)' that cannot start any token", problem):
        if match[1] == "\\t":
            message = "a tab character: YAML indentation must use spaces, not tabs"
        else:
            message = f"a value cannot start with '{match[1]}'; put the value in quotes"
    elif problem == "could not find expected ':'" and error.context_mark is not None:
        mark = error.context_mark
        message = "expected ':' after this key (every line of a mapping is 'key: value')"
    elif context == "while scanning a quoted scalar" and error.context_mark is not None:
        mark = error.context_mark
        ending = "before the end of the file" if "end of stream" in problem else f"({problem})"
        message = f"this quoted string is not closed {ending}"
    elif problem.startswith("cannot read "):  # from our own constructors
        message = problem
    elif context == "expected a single document in the stream":
        message = "the file holds more than one YAML document ('---'); expected exactly one"
    elif match := re.fullmatch(r"found duplicate anchor '(.*)'; first occurrence", context):
        message = f"the anchor '&{match[1]}' is defined twice (first at {where}); give each anchor its own name"
    elif match := re.fullmatch(r"found undefined alias '(.*)'", problem):
        message = f"unknown alias '*{match[1]}': no anchor '&{match[1]}' is defined before it"
    elif match := re.fullmatch(r"could not determine a constructor for the tag '(.*)'", problem):
        tag = match[1].replace(TAG_PREFIX, "!!")
        message = f"unsupported tag '{tag}' (only plain strings, numbers, booleans, null, lists and mappings)"
    elif match := re.fullmatch(r"found unhashable key", problem):
        message = "a key must be a plain value, not a list or a mapping"
    if mark is None:
        return Problem(filename, 1, 1, message)
    line, column = mark_position(mark)
    return Problem(filename, line, column, message)
