"""The two errors and the warning class that railedu raises.

``InputError`` is bad input: its message names the field, the value, the unit and what
is allowed. ``SolverError`` is a run that went wrong (diverging, NaN, no convergence):
its message says where and when.
"""


class InputError(ValueError):
    """Bad input: one clear message naming field, value, unit and what is allowed."""

    def __init__(self, field: str, value, allowed: str, unit: str = ""):
        self.field = field
        self.value = value
        self.allowed = allowed
        self.unit = unit
        shown = f"{value!r}" + (f" {unit}" if unit else "")
        super().__init__(f"{field} = {shown}: {allowed}")


class SolverError(RuntimeError):
    """A simulation that cannot go on (diverged, NaN, contact iteration failed)."""


class RailEduWarning(UserWarning):
    """A warning that says what to do (time step too large, speed above critical ...)."""


def require_positive(field: str, value: float, unit: str, allow_zero: bool = False) -> float:
    """Return ``float(value)`` or raise InputError unless it is positive (or zero if allowed)."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(field, value, "must be a number", unit) from None
    if v != v or v in (float("inf"), float("-inf")):
        raise InputError(field, value, "must be a finite number", unit)
    if allow_zero:
        if v < 0:
            raise InputError(field, value, "must be zero or positive", unit)
    elif v <= 0:
        raise InputError(field, value, "must be positive", unit)
    return v
