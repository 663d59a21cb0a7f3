"""Which existing files a command may write over, and how it writes them so that nothing is lost.

The rules every writing command follows (traces, plots, the schema):

- the output is never one of the command's own inputs (compared as files, so another spelling
  of the same path or a hard link is caught too);
- an existing trace or schema is replaced only when it is a file skinnerlab wrote (each kind
  recognises its own from the first bytes), and only when asked (``--force``); anything else is
  refused whatever the flags. A plot is looser, as the issue that set these rules asks: a plot
  skinnerlab drew is redrawn freely, any other existing image needs ``--force``;
- a symbolic link, a directory or a device is refused whatever the flags;
- the new file is written beside the target as ``NAME.partial`` and renamed over it only when it
  is whole, so a failed or killed command leaves the old file as it was.
"""

from __future__ import annotations

import contextlib
import os
import stat
from collections.abc import Callable, Iterable
from pathlib import Path

from skinnerlab.errors import SkinnerlabError

__all__ = ["PARTIAL_SUFFIX", "check_not_input", "check_output", "clear_partial", "partial_path", "write_replacing"]

PARTIAL_SUFFIX = ".partial"
"""A file being written goes to ``NAME.partial`` beside its target and is renamed to ``NAME`` when whole."""


def partial_path(path: Path) -> Path:
    """Where ``path`` is written until it is whole: ``NAME.partial`` in the same directory."""
    return path.with_name(path.name + PARTIAL_SUFFIX)


def check_not_input(
    path: Path, inputs: Iterable[tuple[Path, str]], error: type[SkinnerlabError] = SkinnerlabError
) -> None:
    """Refuse an output that is one of the command's inputs, e.g. ``(protocol, "the protocol file")``."""
    where = _reached(path)
    for source, role in inputs:
        same = os.path.realpath(where) == os.path.realpath(source)
        with contextlib.suppress(OSError):
            same = same or os.path.samefile(where, source)  # hard links too
        if same:
            raise error(f"{path} is {role} of this command; write the output to another file (--out)")


def _reached(path: Path) -> Path:
    """The file that writing ``path`` reaches: itself, or when its directory is still to be made
    (``new/../notes.txt``), the same name in the directory it will resolve to."""
    if path.parent.exists():
        return path
    return Path(os.path.realpath(path.parent)) / path.name


def check_output(
    path: Path,
    *,
    force: bool,
    what: str,
    ours: Callable[[Path], bool],
    inputs: Iterable[tuple[Path, str]] = (),
    error: type[SkinnerlabError] = SkinnerlabError,
    lenient: bool = False,
) -> None:
    """Raise ``error`` unless ``path`` may be written: nothing is there, or ``what`` skinnerlab wrote and ``force``.

    ``ours(path)`` tells a regular file skinnerlab wrote from any other by reading only its first
    bytes. ``lenient`` (plots): ours is replaced without ``force``, and any other regular file with
    it. The checks run before any work starts, so a refused command costs nothing.
    """
    check_not_input(path, inputs, error)
    reached = _reached(path)
    try:
        found = reached.lstat()
    except FileNotFoundError:
        return
    except OSError as problem:
        raise error(f"cannot write {path}: {problem.strerror or problem}") from None
    if stat.S_ISLNK(found.st_mode):
        raise error(
            f"{path} is a symbolic link (to {os.readlink(reached)}); skinnerlab writes only regular files and never "
            "replaces a link: choose another --out"
        )
    if stat.S_ISDIR(found.st_mode):
        raise error(f"{path} is a directory; choose another --out")
    if not stat.S_ISREG(found.st_mode):
        raise error(f"{path} is not a regular file; choose another --out")
    if lenient:
        if not force and not ours(reached):
            raise error(
                f"{path} exists and is not {what} drawn by skinnerlab; "
                "pass --force to replace it, or choose another --out"
            )
        return
    if not ours(reached):
        raise error(
            f"{path} exists and is not {what} written by skinnerlab; it is never replaced, whatever the flags: "
            "choose another --out or move the file away"
        )
    if not force:
        raise error(f"{path} already exists; pass --force to overwrite it or choose another --out")


def clear_partial(partial: Path, ours: Callable[[Path], bool], error: type[SkinnerlabError]) -> None:
    """Remove a ``NAME.partial`` left by a killed command (empty, or ours); refuse anything else in its way."""
    try:
        found = partial.lstat()
    except FileNotFoundError:
        return
    if stat.S_ISDIR(found.st_mode):
        raise error(f"{partial} is a directory, in the way of the file being written; move it away")
    if not stat.S_ISREG(found.st_mode) or (found.st_size and not ours(partial)):
        raise error(f"{partial} is in the way of the file being written and was not left by skinnerlab; move it away")
    partial.unlink()


def write_replacing(
    path: Path,
    write: Callable[[Path], object],
    *,
    ours: Callable[[Path], bool],
    error: type[SkinnerlabError] = SkinnerlabError,
) -> None:
    """Call ``write(partial)`` and rename the partial file over ``path`` when it returns; if it raises, remove it.

    Call :func:`check_output` first: this only does the writing, so that ``path`` is either the
    old file or the new one, never half of either.
    """
    partial = partial_path(path)
    try:
        clear_partial(partial, ours, error)
    except OSError as problem:
        raise error(f"cannot write {partial}: {problem.strerror or problem}") from None
    try:
        write(partial)
        os.replace(partial, path)
    except BaseException as problem:
        with contextlib.suppress(OSError):
            if not partial.is_dir():
                partial.unlink(missing_ok=True)
        if isinstance(problem, OSError):
            raise error(f"cannot write {path}: {problem.strerror or problem}") from None
        raise
