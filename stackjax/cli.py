"""Command-line parsing shared by every entry point: tyro over a frozen dataclass,
and one-line errors with exit code 2 for values that parse but are invalid."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import TypeVar

import tyro

T = TypeVar("T")


def parse_or_exit(cls: type[T], argv: list[str] | None, check: Callable[[T], None] | None = None) -> T:
    """Parse `argv` into `cls`; on a ValueError from `check` print `error: ...` on one
    line to stderr and exit with code 2 (tyro itself exits 2 on malformed flags)."""
    args = tyro.cli(cls, args=argv)
    try:
        if check is not None:
            check(args)
    except ValueError as error:
        print(f"error: {error}", file=sys.stderr)
        raise SystemExit(2) from None
    return args
