"""Command-line parsing shared by every entry point: tyro over a frozen dataclass,
and one-line errors with exit code 2 for values that parse but are invalid."""

from __future__ import annotations

import contextlib
import dataclasses
import io
import math
import numbers
import pathlib
import re
import sys
from collections.abc import Callable
from typing import Any, TypeVar

import tyro
import tyro._strings

T = TypeVar("T")


def _join_docstring_lines() -> None:
    """tyro 1.0 joins a field docstring's lines before it dedents them, so each indented
    continuation line of a class-body docstring starts a new line in --help. Dedenting
    first gives one paragraph per blank-line-separated block, as written."""
    join = tyro._strings.remove_single_line_breaks
    if not getattr(join, "dedents_first", False):
        dedented = lambda text: join(tyro._strings.dedent(text))
        dedented.dedents_first = True
        tyro._strings.remove_single_line_breaks = dedented


_join_docstring_lines()


def parse_or_exit(
    cls: type[T], argv: list[str] | None, check: Callable[[T], None] | None = None, default: T | None = None
) -> T:
    """Parse `argv` into `cls` (starting from `default`, if given); a ValueError from
    the dataclass's own validation or from `check` prints `error: ...` on one line to
    stderr, naming the flag, and exits with code 2 (tyro itself exits 2 on malformed
    flags, whose boxed message is reduced to its first line here)."""
    fields = _field_names(cls)
    captured = io.StringIO()
    try:
        with contextlib.redirect_stderr(captured):
            args = tyro.cli(cls, args=argv, default=default)
    except SystemExit as exit:
        if exit.code:
            exit_with_error(_tyro_message(captured.getvalue()), fields)
        raise
    finally:
        sys.stderr.write("" if sys.exc_info()[0] is SystemExit else captured.getvalue())
    try:
        if check is not None:
            check(args)
    except ValueError as error:
        exit_with_error(str(error), fields)
    return args


def _tyro_message(text: str) -> str:
    """The message of tyro's error report: the part after its title, up to the next
    rule, with box characters removed (as a box on a terminal, plain otherwise) and
    without tyro's "Error parsing <Class>:" prefix."""
    flat = " ".join(line.strip().strip("│╭╮╰╯|+").strip() for line in text.splitlines())
    parts = [part.strip() for part in re.split(r"[─-]{5,}", flat) if part.strip()]
    message = parts[1] if len(parts) > 1 else (parts[0] if parts else "invalid arguments")
    return re.sub(r"^Error parsing [A-Za-z]+: ", "", message)


def flag(field: str) -> str:
    """The command-line flag of a config field: `num_envs` -> `--num-envs`, and of a
    prefixed nested one: `opening.num_envs` -> `--opening.num-envs`."""
    return "--" + field.replace("_", "-")


def exit_with_error(message: str, fields: set[str] = frozenset()) -> None:
    """Print `error: message` on one line and exit 2. A message that starts with a
    config field's name (`num_envs must ...`, or `opening.num_envs` for a prefixed nested
    one) names its flag instead (`--num-envs`, `--opening.num-envs`)."""
    first = re.match(r"[a-z_]+(?:\.[a-z_]+)*", message)
    if first and first.group(0).split(".")[0] in fields:
        message = flag(first.group(0)) + message[first.end() :]
    print(f"error: {' '.join(message.split())}", file=sys.stderr)
    raise SystemExit(2) from None


def _field_names(cls: Any) -> set[str]:
    """Field names of a dataclass and of the dataclasses nested in it."""
    names = set()
    for field in dataclasses.fields(cls) if dataclasses.is_dataclass(cls) else ():
        names.add(field.name)
        if dataclasses.is_dataclass(field.default):
            names |= _field_names(type(field.default))
    return names


def _each(name: str, value: Any) -> tuple:
    """`value` as a tuple of its elements; ValueError for an empty tuple."""
    if not isinstance(value, (tuple, list)):
        return (value,)
    if not value:
        raise ValueError(f"{name}: give at least one value")
    return tuple(value)


def require_positive(args: Any, *names: str) -> None:
    """ValueError `NAME must be positive` for the first field of `args` in `names` that
    is not > 0 (for a tuple field: any element; an empty tuple is refused too)."""
    for name in names:
        value = getattr(args, name)
        if not all(v > 0 for v in _each(name, value)):
            raise ValueError(f"{name} must be positive; got {value!r}")


def require_in_range(name: str, value: Any, low: int, high: float) -> None:
    """ValueError unless `value` (or each element of a tuple) is an integer (numpy's too)
    in low..high; `high` may be math.inf."""
    if not all(_is_integer(v) and low <= v <= high for v in _each(name, value)):
        bounds = f">= {low}" if high == math.inf else f"in {low}..{high}"
        raise ValueError(f"{name} must be an integer {bounds}; got {value!r}")


def _is_integer(value: Any) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def require_probability(name: str, value: float) -> None:
    """ValueError unless `value` is a real number (numpy's too) in [0, 1]."""
    if not (isinstance(value, numbers.Real) and not isinstance(value, bool) and 0.0 <= value <= 1.0):
        raise ValueError(f"{name} must be in [0, 1]; got {value!r}")


def require_one_of(name: str, value: Any, choices: tuple[str, ...]) -> None:
    """ValueError unless `value` (or each element of a tuple) is one of `choices`."""
    for v in _each(name, value):
        if v not in choices:
            raise ValueError(f"{name} must be one of {', '.join(choices)}; got {v!r}")


def require_not_file(name: str, path: pathlib.Path | None) -> None:
    """ValueError if `path`, where a directory is to be written, is an existing file."""
    if path is not None and pathlib.Path(path).is_file():
        raise ValueError(f"{name} is a file: {path}")
