"""The command line of every sph4foam analysis module: one parser and one main guard.

    from .common import cli

    @cli.guard
    def main(argv=None) -> int:
        ap = cli.parser(__name__, __doc__)
        ...
        return cmd(ap.parse_args(argv))

A bad input ends the program with one line on stderr and exit status 2, never a traceback:

    error: <what> (<path>): <fix>

``InputError(what, path, fix)`` is that line; the guard also turns an ``OSError`` (missing,
unreadable or unwritable file), a ``KeyError`` (a missing entry or column) and a ``ValueError``
(a malformed value) raised while reading the inputs into it. Bad arguments (argparse) give the
usage and the same line, also with exit status 2; ``-h`` prints the usage and exits 0.
"""

from __future__ import annotations

import argparse
import functools
import sys

__all__ = ["InputError", "ArgumentParser", "parser", "guard", "labelled", "EXIT_INPUT"]

EXIT_INPUT = 2  # bad input or usage (argparse's own code); 1 stays "the check failed"


class InputError(ValueError):
    """An input the analysis cannot use: what is wrong, the file or directory, how to fix it."""

    def __init__(self, what: str, path=None, fix: str | None = None):
        self.what, self.path, self.fix = what, path, fix
        super().__init__(str(self))

    def __str__(self) -> str:
        return self.what + (f" ({self.path})" if self.path is not None else "") + (f": {self.fix}" if self.fix else "")


class ArgumentParser(argparse.ArgumentParser):
    """argparse with the error line of the guard (sub-parsers inherit the class)."""

    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(EXIT_INPUT, f"error: {message} ({self.prog}): see {self.prog} -h\n")


def parser(module: str, doc: str | None, description: str | None = None) -> ArgumentParser:
    """The parser of ``python -m <module>``, its docstring as the help text."""
    return ArgumentParser(prog=f"python -m {module}", description=description or doc,
                          formatter_class=argparse.RawDescriptionHelpFormatter)


def labelled(item: str) -> str:
    """argparse type of ``--case LABEL=DIR``: both parts present (returned unchanged)."""
    label, eq, path = item.partition("=")
    if not eq or not label.strip() or not path.strip():
        raise argparse.ArgumentTypeError(f"{item!r} is not LABEL=DIR (e.g. N32=cases/N32)")
    return item


def _line(e: BaseException) -> str:
    if isinstance(e, InputError):
        return str(e)
    if isinstance(e, OSError):
        where = e.filename if e.filename is not None else "?"
        what = (e.strerror or str(e)).rstrip(".")
        return f"{what} ({where}): check the path and its permissions"
    if isinstance(e, KeyError):
        return f"missing entry or column {e.args[0] if e.args else e!r}: check the input files and the arguments"
    return f"{e}: check the input files and the arguments"


def guard(main):
    """Wrap a module's main: an input fault is one 'error:' line on stderr and exit status 2."""

    @functools.wraps(main)
    def wrapped(argv=None) -> int:
        try:
            return main(argv)
        except (InputError, OSError, KeyError, ValueError) as e:
            sys.stdout.flush()
            print(f"error: {_line(e)}", file=sys.stderr)
            return EXIT_INPUT

    return wrapped
