"""Argument types shared by the sub-commands: numbers are checked when the command line is parsed,
so a bad value is a one-line usage error before anything is loaded.

A flag that sets a scene field takes :func:`scene_value`: it applies the scene's own check for
that field, so ``fcvr render --azimuth`` and ``fcvr lines --azimuth`` (and the window, which edits
the same field) accept exactly the same values::

    p.add_argument("--zoom", type=scene_value(SceneCamera, "zoom"), default=1.0)
    p.add_argument("--sigma", type=number(lo=0.0))

Several such flags at once come from a table (:data:`FieldFlag`, :func:`add_field_flags`).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from collections.abc import Callable
from typing import Any

from ..errors import SceneError
from ..scene import SceneCamera


def _parse(text: str, integer: bool) -> int | float:
    try:
        return int(text) if integer else float(text)
    except ValueError:
        kind = "an integer" if integer else "a number"
        raise argparse.ArgumentTypeError(f"{kind} is expected, got {text!r}") from None


def number(
    lo: float | None = None, hi: float | None = None, *, lo_open: bool = False, integer: bool = False
) -> Callable[[str], int | float]:
    """An argparse type: a finite number (an integer when ``integer``) in ``[lo, hi]``
    (``(lo, hi]`` when ``lo_open``); either bound may be None."""

    def parse(text: str) -> int | float:
        value = _parse(text, integer)
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"a finite number is expected, got {text!r}")
        if lo is not None and (value <= lo if lo_open else value < lo):
            raise argparse.ArgumentTypeError(f"must be {'>' if lo_open else '>='} {lo:g}, got {text}")
        if hi is not None and value > hi:
            raise argparse.ArgumentTypeError(f"must be <= {hi:g}, got {text}")
        return value

    return parse


def scene_value(section: type, name: str) -> Callable[[str], Any]:
    """An argparse type for a flag that sets the numeric field ``name`` of the scene section
    class ``section`` (e.g. ``SceneCamera``, ``"zoom"``): the value the scene would accept."""
    field = {f.name: f for f in dataclasses.fields(section)}[name]
    check = field.metadata["check"]
    integer = isinstance(field.default, int) and not isinstance(field.default, bool)

    def parse(text: str) -> Any:
        try:
            return check(f"{section._section}.{name}", _parse(text, integer))
        except SceneError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None

    return parse


#: a flag that sets one scene field: flag, scene section class, field name, metavar, help
FieldFlag = tuple[str, type, str, str, str]

#: the view's angles, as ``fcvr render`` and ``fcvr lines`` take them
CAMERA_ANGLE_FLAGS: tuple[FieldFlag, ...] = (
    ("--azimuth", SceneCamera, "azimuth", "A", "degrees about the superior axis"),
    ("--elevation", SceneCamera, "elevation", "E", "degrees towards the head"),
)


def add_field_flags(
    p: argparse.ArgumentParser | argparse._ArgumentGroup,
    flags: tuple[FieldFlag, ...],
    defaults: dict[str, Any] | None = None,
) -> None:
    """Add each flag of ``flags`` with :func:`scene_value`'s check; ``defaults`` maps a flag to
    its default (otherwise None: the scene's own value stands)."""
    defaults = defaults or {}
    for flag, section, name, metavar, text in flags:
        p.add_argument(
            flag,
            type=scene_value(section, name),
            default=defaults.get(flag),
            metavar=metavar,
            help=text,
        )
