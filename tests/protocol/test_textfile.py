"""Reading protocol files: bounded in size, only regular files, UTF-8 with every other encoding
named and every bad byte located at its line and column."""

from __future__ import annotations

import codecs
import os
import threading
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from skinnerlab.errors import Problem, ProtocolError
from skinnerlab.protocol import load_protocol, textfile
from skinnerlab.protocol.textfile import MAX_FILE_BYTES, decode_text, read_text_file, text_position

ROOT = Path(__file__).resolve().parents[2]
MAGAZINE = (ROOT / "protocols" / "magazine.yaml").read_text(encoding="utf-8")


def problem_of(data: bytes) -> Problem:
    with pytest.raises(ProtocolError) as caught:
        decode_text(data, "p.yaml")
    (problem,) = caught.value.problems
    return problem


def read_problem(path: Path | str, **limit: int) -> Problem:
    with pytest.raises(ProtocolError) as caught:
        read_text_file(path, **limit)
    (problem,) = caught.value.problems
    assert problem.file == str(path)
    return problem


# --------------------------------------------------------------------------------------------------
# Encodings
# --------------------------------------------------------------------------------------------------


def test_a_latin_1_byte_is_located_at_its_line_and_column() -> None:
    lines = [line.encode() for line in MAGAZINE.splitlines(keepends=True)]
    assert lines[2].startswith(b"title: ")
    lines[2] = "title: Magazine training, for a café rat\n".encode("latin-1")  # the é at 3:36
    data = b"".join(lines)
    problem = problem_of(data)
    assert (problem.line, problem.column) == (3, 36)
    assert problem.message == (
        "the byte 0xE9 is not UTF-8 text (in Latin-1 or Windows-1252 it would be 'é'); save the file as UTF-8"
    )


def test_the_column_counts_characters_not_bytes() -> None:
    problem = problem_of("a: ☺☺ é\n".encode() + b"b: caf\xe9\n")
    assert (problem.line, problem.column) == (2, 7)
    problem = problem_of("a: ☺☺".encode() + b"\x81\n")
    assert (problem.line, problem.column) == (1, 6)
    assert "0x81 is not UTF-8 text; save" in problem.message  # 0x81 is not a character in Windows-1252


@pytest.mark.parametrize("encoding", ["utf-16", "utf-16-le", "utf-16-be"])
def test_utf_16_with_or_without_a_byte_order_mark_is_named(encoding: str) -> None:
    problem = problem_of(MAGAZINE.encode(encoding))
    assert (problem.line, problem.message) == (0, "is UTF-16 text; save it as UTF-8")


@pytest.mark.parametrize("encoding", ["utf-32", "utf-32-le", "utf-32-be"])
def test_utf_32_is_named(encoding: str) -> None:
    assert problem_of(MAGAZINE.encode(encoding)).message == "is UTF-32 text; save it as UTF-8"


def test_a_utf_8_byte_order_mark_is_accepted_and_dropped() -> None:
    assert decode_text(codecs.BOM_UTF8 + MAGAZINE.encode(), "p.yaml") == MAGAZINE


def test_a_nul_byte_means_binary_content_and_is_located() -> None:
    problem = problem_of(b"name: x\nbox: ab\x00cd\n")
    assert (problem.line, problem.column) == (2, 8)
    assert problem.message.startswith("a NUL byte (0x00): this is not a text file")


def test_the_first_fault_is_reported_whether_nul_or_bad_utf_8() -> None:
    problem = problem_of(b"a: \xe9\nb: \x00\n")
    assert (problem.line, problem.column) == (1, 4)
    assert problem.message == "the byte 0xE9 is not UTF-8, and the file holds NUL bytes: this is not a text file"
    assert problem_of(b"a: \x00\nb: \xe9\n").message.startswith("a NUL byte")


def test_lines_are_counted_as_yaml_counts_them() -> None:
    assert text_position("a\r\nb\rc\nd\u2028e", 10) == (5, 2)
    assert text_position("abc", 2) == (1, 3)


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.text(st.characters(blacklist_categories=("Cs",), blacklist_characters="\r\n\x85\u2028\u2029\x00"))),
    st.data(),
)
def test_a_bad_byte_anywhere_is_located_exactly(lines: list[str], data: st.DataObject) -> None:
    lines = lines or [""]
    line = data.draw(st.integers(0, len(lines) - 1))
    column = data.draw(st.integers(0, len(lines[line])))
    bad = data.draw(st.sampled_from([b"\xe9", b"\xff", b"\xc3", b"\x80", b"\xed\xa0\x80"]))
    text = "\n".join(lines)
    before = "\n".join([*lines[:line], lines[line][:column]])
    after = text[len(before) :]
    problem = problem_of(before.encode() + bad + after.encode())
    assert (problem.line, problem.column) == (line + 1, column + 1)


# --------------------------------------------------------------------------------------------------
# Files that are not regular, or too large
# --------------------------------------------------------------------------------------------------


def test_a_regular_file_is_read(tmp_path: Path) -> None:
    path = tmp_path / "m.yaml"
    path.write_bytes(codecs.BOM_UTF8 + MAGAZINE.encode())
    assert read_text_file(path) == MAGAZINE


def test_a_file_over_the_limit_is_refused_after_reading_at_most_limit_plus_one(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    path = tmp_path / "big.yaml"
    path.write_bytes(b"#" * 1000)
    assert read_text_file(path, limit=1000) == "#" * 1000
    sizes: list[int] = []
    real_fdopen = os.fdopen

    def fdopen(*args, **kwargs):
        file = real_fdopen(*args, **kwargs)
        real_read = file.read

        def read(size: int = -1) -> bytes:
            sizes.append(size)
            return real_read(size)

        file.read = read
        return file

    monkeypatch.setattr(textfile.os, "fdopen", fdopen)
    problem = read_problem(path, limit=999)
    assert sizes == [1000]
    assert problem.message.startswith("is larger than 999 bytes, the limit for a protocol file (MAX_FILE_BYTES)")


def test_the_default_limit_is_five_mebibytes(tmp_path: Path) -> None:
    assert MAX_FILE_BYTES == 5 * 1024 * 1024
    path = tmp_path / "big.yaml"
    path.write_bytes(b"name: x\n" + b"#" * MAX_FILE_BYTES)
    problem = read_problem(path)
    assert problem.message.startswith("is larger than 5 MiB")
    with pytest.raises(ProtocolError, match="is larger than 5 MiB"):
        load_protocol(path)


@pytest.mark.skipif(not Path("/dev/zero").exists(), reason="no /dev/zero here")
def test_dev_zero_is_refused_before_reading() -> None:
    assert read_problem("/dev/zero").message.startswith("is a character device, not a regular file")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_is_refused_without_waiting_for_a_writer(tmp_path: Path) -> None:
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    result: list[Problem | BaseException] = []

    def attempt() -> None:
        try:
            result.append(read_problem(fifo))
        except BaseException as error:  # reported below
            result.append(error)

    thread = threading.Thread(target=attempt, daemon=True)
    thread.start()
    thread.join(timeout=30)
    if thread.is_alive():  # the old code blocks in open(); free it so the test run can go on
        with open(fifo, "wb"):
            pass
        thread.join()
        pytest.fail("reading a FIFO waited for a writer")
    (problem,) = result
    assert isinstance(problem, Problem), problem
    assert problem.message.startswith("is a named pipe (FIFO), not a regular file")


def test_a_directory_and_a_missing_file(tmp_path: Path) -> None:
    assert read_problem(tmp_path).message == "is a directory, not a protocol file"
    assert read_problem(tmp_path / "missing.yaml").message == "no such file"


def test_load_protocol_reports_the_encoding_with_the_place(tmp_path: Path) -> None:
    path = tmp_path / "latin.yaml"
    path.write_bytes(MAGAZINE.encode().replace(b"title: Magazine", b"title: Magazin\xe9"))
    with pytest.raises(ProtocolError) as caught:
        load_protocol(path)
    (problem,) = caught.value.problems
    assert (problem.file, problem.line, problem.column) == (str(path), 3, 15)
