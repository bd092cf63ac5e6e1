"""railedu: railway vehicle-track interaction for teaching.

Conventions (see docs/conventions.md): SI units inside the library, z vertical and
downward positive, x along the track with x = 0 at sleeper 1 and sleeper k (1-based)
at x = (k - 1) * spacing, contact compression positive, one rail modelled.

The package imports no sympy: the symbolic derivations live in ``railedu.derive``
and are imported only on request.
"""
from railedu.errors import InputError, SolverError, RailEduWarning

__version__ = "0.1.0"

__all__ = ["InputError", "SolverError", "RailEduWarning", "__version__"]
