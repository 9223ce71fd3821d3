"""JSON from elsewhere (scene files from colleagues or the internet), read without trusting it.

Only a regular file is read (a FIFO would block, ``/dev/zero`` never ends), at most ``limit``
bytes; the text must be UTF-8 (a byte-order mark is skipped); integers have at most
:data:`MAX_INT_DIGITS` digits (Python refuses 4300 and takes quadratic time below); nesting
deeper than :data:`MAX_DEPTH` is refused. Each problem is one
:class:`~fcvr_vtk.errors.FcvrError` line naming the file.
"""

from __future__ import annotations

import codecs
import json
import os
import stat
from pathlib import Path
from typing import Any

from .errors import FcvrError

__all__ = ["read_json_file", "parse_json"]

#: longest integer accepted (a 64-bit integer has 20 digits)
MAX_INT_DIGITS = 20

#: deepest nesting of arrays and objects accepted (a scene nests 4 deep); deeper values would
#: exhaust the recursion of whatever walks them next (``repr``, validation)
MAX_DEPTH = 64

_UTF16_32 = {
    codecs.BOM_UTF32_LE: "UTF-32", codecs.BOM_UTF32_BE: "UTF-32",
    codecs.BOM_UTF16_LE: "UTF-16", codecs.BOM_UTF16_BE: "UTF-16",
}  # fmt: skip


def read_limited(path: str | Path, limit: int) -> bytes:
    """The bytes of the regular file ``path``; :class:`FcvrError` when it is something else or
    larger than ``limit`` bytes."""
    try:  # O_NONBLOCK: opening a FIFO does not wait for a writer
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as exc:
        raise FcvrError(f"cannot read {path}: {exc.strerror}") from None
    if not stat.S_ISREG(os.fstat(fd).st_mode):
        os.close(fd)
        raise FcvrError(f"{path}: not a regular file (a folder, device or pipe)")
    with open(fd, "rb") as f:
        data = f.read(limit + 1)
    if len(data) > limit:
        raise FcvrError(f"{path}: larger than {limit >> 10} KiB, too large for this kind of file")
    return data


def _integer(text: str) -> int:
    digits = len(text.lstrip("-"))
    if digits > MAX_INT_DIGITS:
        raise FcvrError(f"an integer of {digits} digits (at most {MAX_INT_DIGITS})")
    return int(text)


def parse_json(data: bytes | str) -> Any:
    """The JSON value in ``data`` (UTF-8 bytes or text); :class:`FcvrError` saying what is wrong."""
    if isinstance(data, bytes):
        for bom, name in _UTF16_32.items():
            if data.startswith(bom):
                raise FcvrError(f"the text is {name}; save it as UTF-8")
        if b"\0" in data:
            raise FcvrError("not UTF-8 text: it holds NUL bytes (UTF-16 text, or a binary file)")
        try:
            data = data.decode("utf-8-sig")
        except UnicodeDecodeError as exc:
            raise FcvrError(
                f"not UTF-8 text: byte 0x{data[exc.start]:02x} at offset {exc.start} "
                "(save it as UTF-8)"
            ) from None
    try:
        value = json.loads(data, parse_int=_integer)
    except json.JSONDecodeError as exc:
        raise FcvrError(f"not valid JSON: {exc}") from None
    except RecursionError:
        raise FcvrError(f"not usable JSON: nested deeper than {MAX_DEPTH} levels") from None
    _check_depth(value)
    return value


def _check_depth(value: Any) -> None:
    """Refuse nesting deeper than :data:`MAX_DEPTH` (walked with a stack, not recursion)."""
    stack = [(value, 1)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, (dict, list)):
            if depth > MAX_DEPTH:
                raise FcvrError(f"not usable JSON: nested deeper than {MAX_DEPTH} levels")
            stack.extend((child, depth + 1) for child in (item.values() if isinstance(item, dict) else item))


def read_json_file(path: str | Path, limit: int) -> Any:
    """The JSON value in the file ``path`` (at most ``limit`` bytes), read as described above."""
    data = read_limited(path, limit)
    try:
        return parse_json(data)
    except FcvrError as exc:
        raise FcvrError(f"{path}: {exc}") from None
