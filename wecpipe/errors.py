"""Exception types shared by the package.

InputError and its subclasses are the user's fault (bad case file, bad option,
unreadable import file): the CLI prints them on one line and exits with status 2.
ConvergenceError means a numerical solve failed for a named point: exit status 1.
SimulationError means an SPH run stopped (instability check of SPEC section 5): exit status 1.
"""


class InputError(ValueError):
    """Bad user input: a one-line message naming field, value and what is allowed."""


class ConvergenceError(RuntimeError):
    """An iteration did not converge; the message names the point that failed."""


class SimulationError(RuntimeError):
    """An SPH run stopped on an instability check; the message names step, particle and cause."""


_SAFE = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-")


def check_name(value, where, *, max_len=100):
    """A name that becomes part of output file names: one safe path component (letters,
    digits, '.', '_', '-'; not starting with '.'; at most max_len characters), so that no
    output leaves --out. Returns it; raises InputError naming `where` otherwise."""
    ok = (isinstance(value, str) and 0 < len(value) <= max_len and not value.startswith(".")
          and set(value) <= _SAFE)
    if not ok:
        shown = value if not isinstance(value, str) or len(value) <= 60 else value[:57] + "..."
        raise InputError(f"{where} = {shown!r}: must be 1 to {max_len} letters, digits, '.', '_' or '-', "
                         "not starting with '.' (it names the output files)")
    return value
