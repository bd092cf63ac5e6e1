"""railedu.derive: the symbolic truth behind the numeric solver (needs sympy).

Every function derives its result from a principle (nodal conditions, energies,
Lagrange's equations, the ODE), caches it, and returns sympy objects; ``numeric.py``
turns them into numpy functions.  Tests check the numeric modules railedu.elements,
railedu.vehicle, railedu.contact and railedu.boef against these results entry by entry.

This package is never imported by ``railedu`` itself or by the solver: ``import railedu``
stays free of sympy.

    shape.py        hermite_shape_functions            002 Eqs. (15)-(19)
    beam.py         beam_element, foundation_matrix,   002 Eqs. (10)-(11)
                    point_load_vector
    timoshenko.py   timoshenko_element, pinned_pinned_frequencies_hz
    vehicle_eom.py  vehicle_equations, numeric_matrices, vehicle_modes, static_wheel_loads
    contact.py      hertz_linearisation, hertz_numbers  002 Eqs. (14), (20)
    winkler.py      winkler_point_load                  (Hetenyi 1946)
    display.py      show_matrix, show_equation, show_vector, show_lagrange
"""
from railedu.derive.beam import beam_element, foundation_matrix, point_load_vector
from railedu.derive.contact import hertz_linearisation, hertz_numbers
from railedu.derive.numeric import numeric_function, values_for
from railedu.derive.shape import hermite_shape_functions
from railedu.derive.timoshenko import pinned_pinned_frequencies_hz, timoshenko_element
from railedu.derive.vehicle_eom import (natural_modes, numeric_matrices, parameter_values,
                                        static_wheel_loads, vehicle_equations, vehicle_modes)
from railedu.derive.winkler import winkler_point_load

__all__ = ["beam_element", "foundation_matrix", "point_load_vector", "hertz_linearisation",
           "hertz_numbers", "numeric_function", "values_for", "hermite_shape_functions",
           "pinned_pinned_frequencies_hz", "timoshenko_element", "natural_modes",
           "numeric_matrices", "parameter_values", "static_wheel_loads", "vehicle_equations",
           "vehicle_modes", "winkler_point_load"]
