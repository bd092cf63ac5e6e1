"""Numeric 2-node beam elements: Hermite cubic shape functions and element matrices.

Degrees of freedom of an element of length L [m]: (w_i, theta_i, w_j, theta_j), w the
vertical displacement [m] (downward positive) and theta = dw/dx [rad] the slope, with x
running from node i to node j. With this convention the shape functions are exactly
002 Eqs. (16)-(19) and the matrices 002 Eqs. (10)-(11).

The symbolic derivations of every matrix here are in ``railedu.derive``; tests check
these numeric versions against them entry by entry.
"""
from __future__ import annotations

import numpy as np


def hermite_shape(x_m, L_m: float) -> np.ndarray:
    """Hermite cubic shape functions N_1..N_4 at distance x [m] from node i.

    N1 = 1 - 3 s^2 + 2 s^3,  N2 = x (1 - s)^2,  N3 = 3 s^2 - 2 s^3,  N4 = x (s^2 - s),
    with s = x / L.  Source: 002 Eqs. (16)-(19).  Returns shape (4,) or (4, n).
    """
    x = np.asarray(x_m, dtype=float)
    s = x / L_m
    return np.array([1 - 3 * s**2 + 2 * s**3,
                     x * (1 - s) ** 2,
                     3 * s**2 - 2 * s**3,
                     x * (s**2 - s)])


def timoshenko_shape(x_m, L_m: float, phi: float) -> np.ndarray:
    """Displacement shape functions N_1..N_4 of the interdependent-interpolation Timoshenko element.

    With s = x / L and Phi the shear parameter (``shear_parameter``):
    N1 = (2 s^3 - 3 s^2 - Phi s + 1 + Phi) / (1 + Phi),
    N2 = L (s^3 - (2 + Phi/2) s^2 + (1 + Phi/2) s) / (1 + Phi),
    N3 = (-2 s^3 + 3 s^2 + Phi s) / (1 + Phi),
    N4 = L (s^3 - (1 - Phi/2) s^2 - (Phi/2) s) / (1 + Phi).
    They interpolate w inside the element consistently with ``timoshenko_stiffness``; for
    Phi = 0 they are hermite_shape.  Used for the element's Winkler bed matrix (a moving
    wheel uses the Hermite functions, see railedu.track.TrackModel.load_vector).
    Derived in railedu.derive.timoshenko (a test compares them).
    """
    x = np.asarray(x_m, dtype=float)
    s = x / L_m
    p = phi
    return np.array([2 * s**3 - 3 * s**2 - p * s + 1 + p,
                     L_m * (s**3 - (2 + p / 2) * s**2 + (1 + p / 2) * s),
                     -2 * s**3 + 3 * s**2 + p * s,
                     L_m * (s**3 - (1 - p / 2) * s**2 - (p / 2) * s)]) / (1 + p)


def consistent_foundation(modulus_N_per_m2: float, L_m: float, phi: float = 0.0) -> np.ndarray:
    """k int_0^L N N^T dx with the element's own shape functions (4-point Gauss: exact to degree 7)."""
    if phi == 0.0:
        return foundation_stiffness(modulus_N_per_m2, L_m)
    g, wts = np.polynomial.legendre.leggauss(4)
    x = 0.5 * L_m * (g + 1)
    N = timoshenko_shape(x, L_m, phi)
    return modulus_N_per_m2 * 0.5 * L_m * (N * wts) @ N.T


def hermite_shape_dx(x_m, L_m: float) -> np.ndarray:
    """Slopes dN_i/dx [1/m for N1, N3; dimensionless for N2, N4] at x [m]."""
    x = np.asarray(x_m, dtype=float)
    s = x / L_m
    return np.array([(-6 * s + 6 * s**2) / L_m,
                     1 - 4 * s + 3 * s**2,
                     (6 * s - 6 * s**2) / L_m,
                     3 * s**2 - 2 * s])


def hermite_shape_dxx(x_m, L_m: float) -> np.ndarray:
    """Curvatures d2N_i/dx2 at x [m] (bending moment M = -EI w'' with w downward)."""
    x = np.asarray(x_m, dtype=float)
    s = x / L_m
    return np.array([(-6 + 12 * s) / L_m**2,
                     (-4 + 6 * s) / L_m,
                     (6 - 12 * s) / L_m**2,
                     (6 * s - 2) / L_m])


def beam_stiffness(EI_Nm2: float, L_m: float) -> np.ndarray:
    """Euler-Bernoulli element stiffness K = EI/L^3 [[12, 6L, -12, 6L], ...] [N/m, N, N m].

    From the strain energy (1/2) int EI w''^2 dx.  Source: 002 Eq. (10).
    """
    L = L_m
    return EI_Nm2 / L**3 * np.array([[12, 6 * L, -12, 6 * L],
                                     [6 * L, 4 * L**2, -6 * L, 2 * L**2],
                                     [-12, -6 * L, 12, -6 * L],
                                     [6 * L, 2 * L**2, -6 * L, 4 * L**2]])


def beam_mass(mass_kg_per_m: float, L_m: float) -> np.ndarray:
    """Consistent mass m L/420 [[156, 22L, 54, -13L], ...] [kg, kg m, kg m^2].

    From the kinetic energy (1/2) int m w_t^2 dx.  Source: 002 Eq. (11).
    """
    L = L_m
    return mass_kg_per_m * L / 420 * np.array([[156, 22 * L, 54, -13 * L],
                                               [22 * L, 4 * L**2, 13 * L, -3 * L**2],
                                               [54, 13 * L, 156, -22 * L],
                                               [-13 * L, -3 * L**2, -22 * L, 4 * L**2]])


def foundation_stiffness(modulus_N_per_m2: float, L_m: float) -> np.ndarray:
    """Consistent Winkler foundation matrix k int N N^T dx = (k L / 420) [[156, 22L, ...]].

    Same pattern as the consistent mass with m replaced by the foundation modulus
    k [N/m^2]; the energy is (1/2) int k w^2 dx.
    """
    return beam_mass(modulus_N_per_m2, L_m)


def shear_parameter(EI_Nm2: float, shear_stiffness_N: float, L_m: float) -> float:
    """Phi = 12 EI / (kappa G A L^2) [-], the Timoshenko shear parameter of an element."""
    return 12.0 * EI_Nm2 / (shear_stiffness_N * L_m**2)


def timoshenko_stiffness(EI_Nm2: float, shear_stiffness_N: float, L_m: float) -> np.ndarray:
    """Shear-deformable element stiffness with interdependent interpolation.

    K = EI / ((1 + Phi) L^3) [[12, 6L, -12, 6L], [6L, (4+Phi)L^2, -6L, (2-Phi)L^2], ...],
    Phi = 12 EI / (kappa G A L^2), kappa G A = ``shear_stiffness_N`` [N]; theta is the
    rotation of the cross-section.  Tends to 002 Eq. (10) as kappa G A -> infinity.
    """
    L = L_m
    phi = shear_parameter(EI_Nm2, shear_stiffness_N, L)
    return EI_Nm2 / ((1 + phi) * L**3) * np.array([
        [12, 6 * L, -12, 6 * L],
        [6 * L, (4 + phi) * L**2, -6 * L, (2 - phi) * L**2],
        [-12, -6 * L, 12, -6 * L],
        [6 * L, (2 - phi) * L**2, -6 * L, (4 + phi) * L**2]])


def timoshenko_mass(mass_kg_per_m: float, rotary_inertia_kg_m: float, EI_Nm2: float,
                    shear_stiffness_N: float, L_m: float) -> np.ndarray:
    """Consistent mass of the interdependent-interpolation Timoshenko element.

    Translational part rho A L / (210 (1+Phi)^2) [...] plus rotary part
    rho I / (30 (1+Phi)^2 L) [...] (rho I = ``rotary_inertia_kg_m`` [kg m]).  For
    Phi = 0 and rho I = 0 it is 002 Eq. (11).
    """
    L = L_m
    p = shear_parameter(EI_Nm2, shear_stiffness_N, L)
    a = 70 * p**2 + 147 * p + 78
    b = (35 * p**2 + 77 * p + 44) * L / 4
    c = 35 * p**2 + 63 * p + 27
    d = (35 * p**2 + 63 * p + 26) * L / 4
    e = (7 * p**2 + 14 * p + 8) * L**2 / 4
    f = (7 * p**2 + 14 * p + 6) * L**2 / 4
    trans = mass_kg_per_m * L / (210 * (1 + p) ** 2) * np.array([
        [a, b, c, -d], [b, e, d, -f], [c, d, a, -b], [-d, -f, -b, e]])
    g = (15 * p - 3) * L
    h = (10 * p**2 + 5 * p + 4) * L**2
    q = (5 * p**2 - 5 * p - 1) * L**2
    rot = rotary_inertia_kg_m / (30 * (1 + p) ** 2 * L) * np.array([
        [36, -g, -36, -g], [-g, h, g, q], [-36, g, 36, g], [-g, q, g, h]])
    return trans + rot
