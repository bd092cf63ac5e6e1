"""Hermite shape functions: solved from the nodal conditions, checked against the physics
of rigid motions, against 002 Eqs. (16)-(19), and against the numeric railedu.elements."""
import numpy as np
import pytest

sp = pytest.importorskip("sympy", reason="sympy missing: derivations NOT tested")

from railedu import elements
from railedu.derive import numeric_function
from railedu.derive.shape import (L, hermite_shape_derivatives, hermite_shape_functions,
                                  seed002_shape_functions, x)

N = hermite_shape_functions()


def dof(expr):
    """The four nodal values of w(x) evaluated here, independently of shape.nodal_dofs."""
    slope = sp.diff(expr, x)
    return [sp.simplify(expr.subs(x, 0)), sp.simplify(slope.subs(x, 0)),
            sp.simplify(expr.subs(x, L)), sp.simplify(slope.subs(x, L))]


def test_each_function_has_one_unit_nodal_value_and_three_zeros():
    table = sp.Matrix([dof(Ni) for Ni in N])
    assert table == sp.eye(4)          # exact: dof_j(N_i) = delta_ij


def test_rigid_translation_is_reproduced():
    # w_i = w_j = 1, theta_i = theta_j = 0 must give w(x) = 1 everywhere (N1 + N3 = 1)
    assert sp.simplify(N[0] + N[2] - 1) == 0


def test_rigid_rotation_is_reproduced():
    # a rigid rotation w = theta0 x has q = (0, theta0, theta0 L, theta0): N2 + L N3 + N4 = x
    assert sp.simplify(N[1] + L * N[2] + N[3] - x) == 0


def test_slope_sign_convention_theta_is_dw_dx():
    # theta_i = 1 alone gives a slope of +1 at node i: theta is dw/dx, not -dw/dx
    assert sp.diff(N[1], x).subs(x, 0) == 1


def test_equal_to_002_eqs_16_to_19():
    assert sp.simplify(N - seed002_shape_functions()) == sp.zeros(4, 1)


def test_shape_functions_are_cubics():
    # a beam with no distributed load bends as a cubic (EI w'''' = 0): degree 3 exactly
    assert [sp.degree(sp.expand(Ni), x) for Ni in N] == [3, 3, 3, 3]


@pytest.mark.parametrize("order, numeric", [(0, elements.hermite_shape),
                                            (1, elements.hermite_shape_dx),
                                            (2, elements.hermite_shape_dxx)])
def test_numeric_shape_functions_equal_the_derivation(order, numeric):
    f = numeric_function(hermite_shape_derivatives(order) if order else N, (x, L))
    rng = np.random.default_rng(20240516)
    for _ in range(20):
        L_m = rng.uniform(0.05, 2.0)
        x_m = rng.uniform(0.0, L_m, size=7)
        want = f(x_m, L_m).reshape(4, -1)
        got = numeric(x_m, L_m)
        # rounding only: the two are the same polynomials in different algebraic forms
        scale = np.abs(want).max(axis=1, keepdims=True)
        assert np.all(np.abs(got - want) <= 1e-12 * scale)
