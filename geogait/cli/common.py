"""What every subcommand of the command line shares: the parser class, number and count
types, output paths, the gait arguments and the exit-status text."""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import re
import sys
from pathlib import Path

import numpy as np

from geogait._io import atomic_write
from geogait._io import check_out_path as _check_out_path
from geogait.gaits import GAIT_PAIRS

__all__ = ["Parser", "subcommand", "number", "count", "positive_int", "check_out_path", "write_output",
           "parse_labels", "add_gait_args", "recording_path", "human_size", "clean_zero",
           "format_pose", "json_float", "write_csv", "EXIT_CODES", "API_TO_CLI", "MAX_LABELS",
           "PROG", "PROGRESS_GAITS", "DEFAULT_DIR"]

#: Where `record` writes by default, and where `replay` looks for a scenario name.
DEFAULT_DIR = Path("build/recordings")
PROG = "geogait"
#: How every command ends, documented here once (and shown by ``--help``).
EXIT_CODES = ("exit status: 0 done; 2 bad arguments or input (one line 'geogait: error: "
              "...' on stderr says what to change, checked before any work); 1 a file could "
              "not be read or written; 130 interrupted (Ctrl-C; nothing half-written is left)")
#: Library wording -> command-line wording, applied to every error message of a command that
#: has the flag (and the hint in parentheses dropped where it has not).
API_TO_CLI = {"allow_out_of_range=True": "--allow-out-of-range"}
#: Most labels ``--labels`` may expand to (``1-1000000000`` is refused, not expanded).
MAX_LABELS = 1000
#: A field of at least this many gaits says on stderr that it is computing (about 1 s).
PROGRESS_GAITS = 40_000
#: A number in any notation Python's float() reads, with a leading minus sign: argparse
#: would otherwise take ``-1e-1`` or ``-inf`` for an option.
_NEGATIVE_NUMBER = re.compile(
    r"^-(\d+\.?\d*(e[+-]?\d+)?|\.\d+(e[+-]?\d+)?|inf(inity)?|nan)$", re.IGNORECASE)


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr, exit status 2 (EXIT_CODES).

    Every sub-parser made by its ``add_subparsers().add_parser`` is one too.  Negative
    numbers in any notation are values.

    >>> p = Parser(prog="demo"); _ = p.add_argument("--x", nargs=2, type=float)
    >>> p.parse_args(["--x", "-1e-1", "-inf"]).x
    [-0.1, -inf]
    """

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NEGATIVE_NUMBER

    def error(self, message):  # noqa: D102 - argparse API
        message = " ".join(str(message).split())  # one line, whatever the user typed
        self.exit(2, f"{PROG}: error: {message} (see {self.prog} --help)\n")


_Parser = Parser  # the name other modules used before


def number(text: str) -> float:
    """``type=`` of a numeric option: a finite float in any notation (``-1e-1``, ``.5``).

    >>> number("-1e-1")
    -0.1
    >>> number("-inf")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: expected a finite number; got '-inf'
    """
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number; got {text!r}") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"expected a finite number; got {text!r}")
    return v


@contextlib.contextmanager
def subcommand(sub, name: str, func, *, help: str, description: str, json=None):
    """``with subcommand(sub, name, func, help=..., description=...) as p:`` add its arguments.

    Adds the sub-parser ``name`` whose handler is ``func``; ``json`` (``True`` for "print
    one JSON object", or the help text) adds ``--json`` after the body's arguments.

    >>> sub = Parser(prog="demo").add_subparsers()
    >>> with subcommand(sub, "hi", print, help="say hi", description="Say hi.", json=True) as p:
    ...     _ = p.add_argument("--loud", action="store_true")
    >>> vars(p.parse_args(["--json"]))
    {'loud': False, 'json': True, 'func': <built-in function print>}
    """
    p = sub.add_parser(name, help=help, description=description)
    yield p
    if json:
        p.add_argument("--json", action="store_true",
                       help="print one JSON object" if json is True else json)
    p.set_defaults(func=func)


def count(lo: int = 1, hi: int | None = None, what: str = ""):
    """``type=count(lo, hi)``: a whole number in ``[lo, hi]``; the bound is in the message.

    >>> count(2, 1001)("41")
    41
    >>> count(2, 1001, "points per axis")("100000")
    Traceback (most recent call last):
    ...
    argparse.ArgumentTypeError: must be at most 1001 points per axis; got 100000
    """
    unit = f" {what}" if what else ""

    def parse(text: str) -> int:
        try:
            v = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number; got {text!r}") from None
        if v < lo:
            raise argparse.ArgumentTypeError(f"must be at least {lo}{unit}; got {v}")
        if hi is not None and v > hi:
            raise argparse.ArgumentTypeError(f"must be at most {hi}{unit}; got {v}")
        return v

    parse.__name__ = "count"  # argparse names the type in "invalid count value"
    return parse


def check_out_path(path, suffixes=None, make_parents: bool = False) -> Path:
    """Check an ``--out`` before any work (see :func:`geogait._io.check_out_path`).

    Raises :class:`~geogait.errors.OutputPathError` (exit 2) for a missing or read-only
    folder, a path that is a folder, or a wrong file ending; the message names ``path``.
    """
    return _check_out_path(path, suffixes=suffixes, make_parents=make_parents, what="--out")


def write_output(path, write) -> Path:
    """Write ``path`` atomically with ``write(fileobj)``; an OS error names ``path`` (exit 1)."""
    return atomic_write(path, write)


# --------------------------------------------------------------------------- helpers
def parse_labels(text: str) -> list:
    """Parse a label list such as ``"4-15"``, ``"1,3,5"`` or ``"1-3,7"``.

    >>> parse_labels("4-7,9")
    [4, 5, 6, 7, 9]
    """
    out = []
    try:
        for part in text.split(","):
            if "-" in part.strip()[1:]:
                lo, hi = part.split("-", 1)
                lo, hi = int(lo), int(hi)
                if hi - lo + 1 > MAX_LABELS - len(out):
                    raise argparse.ArgumentTypeError(
                        f"{text!r} names more than {MAX_LABELS} labels")
                out.extend(range(lo, hi + 1))
            else:
                out.append(int(part))
            if len(out) > MAX_LABELS:
                raise argparse.ArgumentTypeError(f"{text!r} names more than {MAX_LABELS} labels")
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"labels must look like '4-15' or '1,2,3'; got {text!r}") from None
    if not out:
        raise argparse.ArgumentTypeError(f"no labels in {text!r}")
    return out


def clean_zero(v, zero: float = 1e-12) -> float:
    """A float for human output: rounding noise below ``zero`` printed as 0."""
    v = float(v)
    return 0.0 if abs(v) < zero else v


def format_pose(z) -> str:
    x, y, th = (clean_zero(v) for v in z)
    return f"x = {x:+.6f}  y = {y:+.6f}  theta = {th:+.6f} rad"


def json_float(v):
    v = float(v)
    return v if np.isfinite(v) else None


def write_csv(path, header, rows, fmt):
    """CSV text with a header row to ``path`` (atomically) or to stdout when ``path`` is None."""
    buf = io.StringIO()
    buf.write(",".join(header) + "\n")
    np.savetxt(buf, rows, delimiter=",", fmt=fmt)
    text = buf.getvalue()
    if path is None:
        sys.stdout.write(text)
    else:
        write_output(path, lambda f: f.write(text.encode()))


# --------------------------------------------------------------------------- displacement
positive_int = count(1)


def add_gait_args(p, *, gait="trot", gait_help="two-beat gait (default: trot = S13 <-> S24)",
                  scale=(1.0, 1.0), slide=(0.0, 0.0), cycles=1, allow_out_of_range=True):
    """Add ``--gait``, ``--scale``, ``--slide`` (and ``--cycles``, ``--allow-out-of-range``).

    ``scale``/``slide``/``cycles`` are the defaults; ``scale``/``slide`` None leaves the
    command to choose, ``cycles`` None adds no ``--cycles``.
    """
    p.add_argument("--gait", default=gait, choices=sorted(GAIT_PAIRS), help=gait_help)
    for flag, what, u, default in (("--scale", "scaling", "U1", scale),
                                   ("--slide", "sliding", "U2", slide)):
        shown = "see the description" if default is None else " ".join(f"{v:g}" for v in default)
        p.add_argument(flag, nargs=2, type=number, metavar=(u + "A", u + "B"), default=default,
                       help=f"{what} inputs {u.lower()} of the two subgaits, each in [-1, 1] "
                       f"(default: {shown})")
    if cycles is not None:
        p.add_argument("--cycles", type=positive_int, default=cycles,
                       help=f"number of cycles (default {cycles})")
    if allow_out_of_range:
        p.add_argument("--allow-out-of-range", action="store_true",
                       help="permit inputs outside [-1, 1]")




def recording_path(out, name: str) -> Path:
    if out is None:
        return DEFAULT_DIR / f"{name}.rrd"
    p = Path(out)
    return p if p.suffix == ".rrd" else p / f"{name}.rrd"


def human_size(n: int) -> str:
    return f"{n / 1e6:.2f} MB" if n >= 1e5 else f"{n / 1e3:.1f} kB"


