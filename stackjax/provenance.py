"""What produced a figure: package versions, device and date, recorded with results."""

from __future__ import annotations

import datetime
import importlib.metadata
import json
import pathlib
import sys

import jax

PACKAGES = ("jax", "jaxlib", "mujoco", "mujoco-mjx", "warp-lang", "flax", "optax")


def versions() -> dict[str, str]:
    """Installed versions of the packages that shape the numbers."""
    found = {}
    for name in PACKAGES:
        try:
            found[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            pass
    return found


def device_name() -> str:
    return str(jax.devices()[0].device_kind)


def utc_now() -> str:
    return datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")


def stamp() -> dict:
    """Device, date, versions and the command line of this process, for a result file."""
    return {
        "device": device_name(),
        "date": utc_now(),
        "versions": versions(),
        "command": " ".join(["python", *sys.argv]),
    }


def write_rows(rows: list[dict], out: pathlib.Path | None) -> None:
    """Rewrite the JSON list of result rows (after every row, so a run cut short keeps
    what it measured)."""
    if out is not None:
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(json.dumps(rows, indent=1) + "\n")
