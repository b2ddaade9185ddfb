"""What the commands' arguments share: a parser whose errors are one line, and argparse types
that turn a bad value into that one line instead of a traceback."""

from __future__ import annotations

import argparse
import math


class OneLineParser(argparse.ArgumentParser):
    """Bad arguments get one line on stderr and exit status 2, without the usage block."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def number(kind):
    """An argparse type: a finite float that is positive (``"positive"``) or >= 0 (``"nonnegative"``)
    or any finite value (``"finite"``), so a bad value is one line from argparse, not a traceback."""

    def parse(text):
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not finite")
        if kind == "positive" and value <= 0.0:
            raise argparse.ArgumentTypeError(f"{text!r} must be > 0")
        if kind == "nonnegative" and value < 0.0:
            raise argparse.ArgumentTypeError(f"{text!r} must be >= 0")
        return value

    parse.__name__ = f"{kind} number"
    return parse


def integer(minimum: int):
    """An argparse type: an integer >= minimum (a bad one is one line from argparse)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{text!r} must be >= {minimum}")
        return value

    parse.__name__ = f"integer >= {minimum}"
    return parse


def assignment(text: str) -> tuple[str, str]:
    """An argparse type: ``NAME=VALUE`` as ``(name, value)`` (a bad one is one line from argparse)."""
    name, sep, value = text.partition("=")
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=VALUE")
    return name, value
