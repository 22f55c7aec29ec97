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
