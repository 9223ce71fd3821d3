"""The ``fcvr`` command line: one module per sub-command, each with ``add_parser`` and ``run``."""

from __future__ import annotations

import argparse
import importlib
import logging
import os
import sys
import traceback
from collections.abc import Sequence

from .. import __version__
from ..errors import FcvrError

#: sub-command name -> module (relative to this package) with ``add_parser(sub)`` and ``run(args)``
COMMANDS = {
    "open": "open_cmd",
    "info": "info_cmd",
    "render": "render_cmd",
    "lines": "lines_cmd",
    "bench": "bench_cmd",
    "samples": "samples_cmd",
}


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line (the usage is one ``--help`` away)."""

    def error(self, message: str):  # type: ignore[override]
        self.exit(2, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="fcvr", description="Focus + context volume rendering of medical scans.")
    parser.add_argument("--version", action="version", version=f"fcvr-vtk {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress and timings")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in COMMANDS.values():
        mod = importlib.import_module(f".{module}", __name__)
        p = mod.add_parser(sub)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING, format="fcvr: %(message)s"
    )
    if args.command is None:
        parser.print_help()
        return 2
    try:
        code = int(args._run(args) or 0)
        sys.stdout.flush()  # a reader that left shows here, inside the handler below
        return code
    except FcvrError as exc:
        print(f"fcvr {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"fcvr {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. `fcvr info ... | head`: the reader left, nothing to say
        _drop_stdout()
        return 141
    except OSError as exc:  # e.g. `fcvr info > /dev/full`: writing the output failed
        _drop_stdout()
        where = exc.filename or "cannot write the output"
        print(f"fcvr {args.command}: error: {where}: {exc.strerror or exc}", file=sys.stderr)
        return 1
    except Exception as exc:  # a bug: still one line; -v shows where
        if args.verbose:
            traceback.print_exc()
        first = (str(exc).splitlines() or [""])[0]
        print(
            f"fcvr {args.command}: internal error: {type(exc).__name__}: {first}"
            + ("" if args.verbose else " (run with -v for the traceback)"),
            file=sys.stderr,
        )
        return 1


def _drop_stdout() -> None:
    """Point stdout at the null device, so that Python's flush at exit does not fail again."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
