"""The one place where a value the user passes is checked: command-line options and the
Python API's arguments call the same functions here, at their boundary.

A bad value raises :class:`OptionError` naming the option or argument, the value and
what was expected (a bad *file* raises :class:`~analysis.io.network.NetworkFormatError`
instead, naming the file and the field).  Every check returns the value converted
(text from the command line becomes a number), so a caller checks and converts at once.
"""

import math
import numbers


class OptionError(ValueError):
    """An option (command line) or argument (Python API) has a value it cannot have."""

    def __init__(self, name, value, expected, message=None):
        self.name, self.value, self.expected = name, value, expected
        super().__init__(message or f"{name} {value!r}: expected {expected}")


def _float(value, name, expected):
    if isinstance(value, bool):
        raise OptionError(name, value, expected)
    try:
        return float(value)
    except (TypeError, ValueError, OverflowError):
        raise OptionError(name, value, expected) from None


def _int(value, name, expected):
    if isinstance(value, bool) or (isinstance(value, float) and not value.is_integer()):
        raise OptionError(name, value, expected)
    if isinstance(value, numbers.Integral):
        return int(value)
    try:
        return int(str(value).strip())
    except (TypeError, ValueError, OverflowError):
        raise OptionError(name, value, expected) from None


def friction(value, name="mu"):
    """A friction coefficient: a number >= 0 (0: frictionless, normal forces only), or inf
    (f_n >= 0 only)."""
    expected = "a friction coefficient >= 0 or inf"
    mu = _float(value, name, expected)
    if not mu >= 0:                   # also NaN
        raise OptionError(name, value, expected)
    return mu


def tolerance(value, name="tol"):
    """A solver tolerance: a finite number in (0, 1)."""
    expected = "a tolerance, a number in (0, 1)"
    tol = _float(value, name, expected)
    if not 0 < tol < 1:
        raise OptionError(name, value, expected)
    return tol


def gap(value, name="gap"):
    """A contact rule's relative gap or overlap threshold: a finite number >= 0."""
    expected = "a finite number >= 0"
    x = _float(value, name, expected)
    if not (math.isfinite(x) and x >= 0):
        raise OptionError(name, value, expected)
    return x


def finite(value, name):
    """Any finite number."""
    x = _float(value, name, "a finite number")
    if not math.isfinite(x):
        raise OptionError(name, value, "a finite number")
    return x


def seed(value, name="seed"):
    """A random seed: an integer >= 0."""
    s = _int(value, name, "an integer >= 0")
    if s < 0:
        raise OptionError(name, value, "an integer >= 0")
    return s


def count(value, name, minimum=1, maximum=None):
    """A count: an integer >= ``minimum`` (and <= ``maximum`` where given)."""
    expected = f"an integer >= {minimum}" + (f" and <= {maximum}" if maximum is not None else "")
    n = _int(value, name, expected)
    if n < minimum or (maximum is not None and n > maximum):
        raise OptionError(name, value, expected)
    return n


def choice(value, name, choices):
    """One of ``choices``."""
    if value not in choices:
        raise OptionError(name, value, "one of " + ", ".join(map(str, choices)))
    return value


def parse_value(text):
    """KEY=VALUE text -> an int, a float, or the text itself (--meta, run variants)."""
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return text


# root attributes the importer itself records: --meta may not set them
RESERVED_META = ("format", "version", "dim", "contact_rule", "contact_gap", "contact_overlap_min", "N")


def meta(items, name="--meta"):
    """KEY=VALUE items -> {KEY: value}: metadata a user stores as root attributes (none of
    the attributes the importer records itself)."""
    out = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise OptionError(name, item, "KEY=VALUE")
        if key in RESERVED_META:
            raise OptionError(name, item, f"a KEY other than {', '.join(RESERVED_META)} "
                              f"(recorded by the importer itself)")
        out[key] = parse_value(value)
    return out


def gaps(value, name="--gaps"):
    """'0,1e-5,3e-4' -> sorted distinct gaps, each a finite number >= 0."""
    parts = [p.strip() for p in str(value).split(",")]
    if any(not p for p in parts):
        raise OptionError(name, value, "comma-separated gaps, e.g. 0,1e-5,3e-4")
    out = [gap(p, name) for p in parts]
    if len(set(out)) != len(out):
        raise OptionError(name, value, "each gap once")
    return sorted(out)


def frame_list(value, name="--frames"):
    """last, or K,K,... (negative K counts from the end) -> a list of ints."""
    if value == "last":
        return [-1]
    try:
        return [int(x) for x in str(value).split(",")]
    except ValueError:
        raise OptionError(name, value, "all, last or K,K,... (frame indices; -1: the last)") from None
