"""From a symbolic result to a numpy function (pydy style: arguments are Symbol objects).

``numeric_function(expr, args)`` lambdifies once; the returned function takes the values
in the order of ``args`` and returns float arrays.  ``values_for(args, mapping)`` turns a
dict keyed by the Symbol objects themselves into that ordered tuple, so a misspelt or
missing parameter raises instead of drifting.
"""
from __future__ import annotations

import numpy as np
import sympy as sp


def numeric_function(expr, args):
    """A numpy function f(*values) of a sympy expression or Matrix, arguments ``args``."""
    args = tuple(args)
    f = sp.lambdify(args, expr, modules="numpy")

    def evaluate(*values):
        if len(values) != len(args):
            raise TypeError(f"expected {len(args)} values for {args}, got {len(values)}")
        return np.asarray(f(*values), dtype=float)

    evaluate.args = args
    evaluate.__doc__ = f"Numeric value of a derived expression; arguments {args}."
    return evaluate


def values_for(args, mapping: dict) -> tuple:
    """The values of ``args`` from a dict keyed by the Symbol objects (KeyError if missing)."""
    missing = [s for s in args if s not in mapping]
    if missing:
        raise KeyError(f"no value given for {missing}")
    return tuple(float(mapping[s]) for s in args)
