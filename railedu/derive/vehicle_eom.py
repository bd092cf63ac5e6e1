"""Vehicle equations of motion from Lagrange's equations, tied to railedu.vehicle.

Coordinates (z downward positive, pitch phi positive nose-down, so a point a [m] ahead of
a body centre moves by z + a phi):

    quarter car:   z_body, z_w1
    rail vehicle:  z_c, phi_c, z_t1, phi_t1, z_t2, phi_t2, z_w1 .. z_w(2n)
                   (n axles per bogie; bogie 1 and wheel 1 in front)

Energies of the rail vehicle (the share s of the whole vehicle on the modelled rail,
002 Table 1 symbols; bogie i at a_i = +L_c, -L_c; wheel j of a bogie at b_j from
+L_t to -L_t in equal steps, L_t half the bogie wheelbase):

    T = s/2 [ M_c z_c'^2 + J_c phi_c'^2 + sum_i (M_t z_ti'^2 + J_t phi_ti'^2) + sum M_w z_wj'^2 ]
    V = s/2 [ sum_i K_t (z_ti - z_c - a_i phi_c)^2 + sum_ij K_w (z_wij - z_ti - b_j phi_ti)^2 ]
        - s g [ M_c z_c + M_t sum z_ti + M_w sum z_wj ]          (gravity, z downward)
    D = the spring terms of V with K -> C and displacements -> velocities (Rayleigh)
    delta W = - sum_j F_j delta z_wj          (contact force F_j, compression positive)

    d/dt dT/dq' - dT/dq + dD/dq' + dV/dq = Q   ->   M q'' + C q' + K q = f_g + B F

Source: 002 Section 3 and Eqs. (1)-(3), (13) (the 10-DOF wagon and its forces); the
Lagrange formulation as in any vehicle dynamics text (e.g. W. Zhai, *Vehicle-Track
Coupled Dynamics*, Springer 2020, Ch. 2).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from railedu.derive.numeric import numeric_function, values_for

t = sp.Symbol("t", real=True)
g = sp.Symbol("g", positive=True)
s = sp.Symbol("s", positive=True)
M_c, J_c, M_t, J_t, M_w = sp.symbols("M_c J_c M_t J_t M_w", positive=True)
K_w, C_w, K_t, C_t = sp.symbols("K_w C_w K_t C_t", nonnegative=True)
L_c, L_t = sp.symbols("L_c L_t", positive=True)
m_b, m_w, k_s, c_s = sp.symbols("m_b m_w k c", positive=True)

MEANINGS = {
    g: "acceleration of gravity [m/s^2]", s: "share of the vehicle on the modelled rail [-]",
    M_c: "car body mass [kg]", J_c: "car body pitch inertia [kg m^2]",
    M_t: "bogie mass [kg]", J_t: "bogie pitch inertia [kg m^2]", M_w: "wheelset mass [kg]",
    K_w: "primary stiffness per wheelset [N/m]", C_w: "primary damping per wheelset [N s/m]",
    K_t: "secondary stiffness per bogie [N/m]", C_t: "secondary damping per bogie [N s/m]",
    L_c: "half the distance between bogie centres [m]",
    L_t: "half the bogie wheelbase (outer axles) [m]",
    m_b: "sprung (body) mass over the wheel [kg]", m_w: "wheel mass [kg]",
    k_s: "suspension stiffness [N/m]", c_s: "suspension damping [N s/m]",
}


@dataclass(frozen=True, eq=False)          # compared and hashed by identity (cached)
class VehicleEquations:
    """Lagrange's equations of a vehicle: M q'' + C q' + K q = gravity + B F.

    coordinates: the q_i(t) (sympy functions of t); dof_names as in railedu.vehicle;
    M, C, K (n x n), gravity (n x 1), B (n x n_wheels) contact input, contact_forces F;
    T, V, D the energies and dissipation; parameters: the Symbols, in the order the
    numeric functions take them; symbols: {Symbol: meaning [unit]}.
    """
    name: str
    coordinates: tuple
    dof_names: tuple
    M: sp.Matrix
    C: sp.Matrix
    K: sp.Matrix
    gravity: sp.Matrix
    B: sp.Matrix
    contact_forces: tuple
    T: sp.Expr
    V: sp.Expr
    D: sp.Expr
    equations: tuple
    parameters: tuple
    symbols: dict
    axles_per_bogie: int = 0

    @property
    def wheel_dof(self) -> np.ndarray:
        return np.array([i for i, n in enumerate(self.dof_names) if n.startswith("z_w")])


def lagrange_equations(q, T, V, D, Q):
    """[d/dt dT/dq_i' - dT/dq_i + dD/dq_i' + dV/dq_i - Q_i] for every coordinate q_i(t)."""
    out = []
    for qi, Qi in zip(q, Q):
        qd = sp.diff(qi, t)
        out.append(sp.expand(sp.diff(sp.diff(T, qd), t) - sp.diff(T, qi) + sp.diff(D, qd)
                             + sp.diff(V, qi) - Qi))
    return out


def _linear_parts(equations, q, forces):
    """M, C, K, gravity and B of equations that are linear in q'', q', q and F."""
    n = len(q)
    acc, vel, pos = (sp.Matrix(sp.symbols(f"{p}0:{n}")) for p in ("A", "V", "X"))
    swap = {}
    for i, qi in enumerate(q):
        swap[sp.diff(qi, t, 2)] = acc[i]
    for i, qi in enumerate(q):
        swap[sp.diff(qi, t)] = vel[i]
    for i, qi in enumerate(q):
        swap[qi] = pos[i]
    eom = sp.Matrix([e.subs(swap) for e in equations])      # highest derivatives first
    M, C, K = eom.jacobian(acc), eom.jacobian(vel), eom.jacobian(pos)
    Fm = sp.Matrix(forces)
    B = -eom.jacobian(Fm) if forces else sp.zeros(n, 0)
    zero = {v: 0 for v in list(acc) + list(vel) + list(pos) + list(forces)}
    gravity = -eom.subs(zero)
    check = sp.expand(eom - (M * acc + C * vel + K * pos - gravity - B * Fm))
    if check != sp.zeros(n, 1):
        raise ArithmeticError("the equations are not linear in q'', q', q and F")
    return M, C, K, gravity, B


@lru_cache(maxsize=None)
def quarter_car_equations() -> VehicleEquations:
    """Body m_b on a spring k and dashpot c over the wheel m_w (values on the modelled rail)."""
    zb, zw = sp.Function("z_body")(t), sp.Function("z_w1")(t)
    F = sp.Symbol("F_1")
    T = sp.Rational(1, 2) * (m_b * sp.diff(zb, t)**2 + m_w * sp.diff(zw, t)**2)
    V = sp.Rational(1, 2) * k_s * (zw - zb)**2 - g * (m_b * zb + m_w * zw)
    D = sp.Rational(1, 2) * c_s * (sp.diff(zw, t) - sp.diff(zb, t))**2
    q = (zb, zw)
    eqs = lagrange_equations(q, T, V, D, [0, -F])
    M, C, K, grav, B = _linear_parts(eqs, q, (F,))
    params = (m_b, m_w, k_s, c_s, g)
    return VehicleEquations("quarter_car", q, ("z_body", "z_w1"), M, C, K, grav, B, (F,),
                            T, V, D, tuple(eqs), params, {p: MEANINGS[p] for p in params}, 0)


def wheel_arms(axles_per_bogie: int):
    """Lever arms b_j [in units of L_t] of the wheels of a bogie, front first: +1 .. -1."""
    n = axles_per_bogie
    if n == 1:
        return (sp.Integer(0),)
    return tuple(1 - sp.Rational(2 * j, n - 1) for j in range(n))


@lru_cache(maxsize=None)
def rail_vehicle_equations(axles_per_bogie: int) -> VehicleEquations:
    """Car body, two bogies, 2 n wheels: 6 + 2 n coordinates (10 for 002's wagon)."""
    n = int(axles_per_bogie)
    fn = lambda name: sp.Function(name)(t)
    zc, pc = fn("z_c"), fn("phi_c")
    bogies = [(fn(f"z_t{i + 1}"), fn(f"phi_t{i + 1}")) for i in range(2)]
    wheels = [fn(f"z_w{j + 1}") for j in range(2 * n)]
    forces = sp.symbols(f"F_1:{2 * n + 1}")
    d = lambda e: sp.diff(e, t)
    a = (L_c, -L_c)
    b = [arm * L_t for arm in wheel_arms(n)]
    T = M_c * d(zc)**2 + J_c * d(pc)**2 + M_w * sum(d(zw)**2 for zw in wheels)
    springs, dashpots = 0, 0
    for i, (zt, pt) in enumerate(bogies):
        T += M_t * d(zt)**2 + J_t * d(pt)**2
        secondary = zt - (zc + a[i] * pc)
        springs += K_t * secondary**2
        dashpots += C_t * d(secondary)**2
        for j in range(n):
            primary = wheels[i * n + j] - (zt + b[j] * pt)
            springs += K_w * primary**2
            dashpots += C_w * d(primary)**2
    half = s / 2
    T, D = half * T, half * dashpots
    V = half * springs - s * g * (M_c * zc + M_t * sum(zt for zt, _ in bogies) + M_w * sum(wheels))
    q = (zc, pc) + tuple(c for pair in bogies for c in pair) + tuple(wheels)
    Q = [0] * 6 + [-F for F in forces]
    eqs = lagrange_equations(q, T, V, D, Q)
    M, C, K, grav, B = _linear_parts(eqs, q, forces)
    names = tuple(str(c.func) for c in q)
    params = (M_c, J_c, M_t, J_t, M_w, K_w, C_w, K_t, C_t, L_c, L_t, s, g)
    return VehicleEquations(f"rail_vehicle_{n}_axles_per_bogie", q, names, M, C, K, grav, B,
                            forces, T, V, D, tuple(eqs), params,
                            {p: MEANINGS[p] for p in params}, n)


def vehicle_equations(name: str) -> VehicleEquations:
    """Equations of a vehicle preset: "quarter_car", "zakeri2020_wagon" (10 DOF),
    "field_locomotive" (12 DOF), or any other RailVehicle preset of railedu.presets."""
    from railedu.presets import get_vehicle
    from railedu.vehicle import QuarterCar, RailVehicle
    v = get_vehicle(name)
    if isinstance(v, QuarterCar):
        return quarter_car_equations()
    if isinstance(v, RailVehicle):
        return rail_vehicle_equations(v.axles_per_bogie)
    raise ValueError(f"{name!r} has no equations of motion to derive (a prescribed load)")


# --------------------------------------------------------------------------- numbers

def parameter_values(eq: VehicleEquations, vehicle) -> dict:
    """{Symbol: value [SI]} of a QuarterCar or RailVehicle dataclass (keys: the Symbols)."""
    from railedu.vehicle import GRAVITY_MS2, QuarterCar, RailVehicle
    if isinstance(vehicle, QuarterCar) and eq.axles_per_bogie == 0:
        return {m_b: vehicle.body_mass_kg, m_w: vehicle.wheel_mass_kg,
                k_s: vehicle.suspension_k_N_per_m, c_s: vehicle.suspension_c_Ns_per_m,
                g: GRAVITY_MS2}
    if isinstance(vehicle, RailVehicle) and vehicle.axles_per_bogie == eq.axles_per_bogie:
        n = vehicle.axles_per_bogie
        return {M_c: vehicle.carbody_mass_kg, J_c: vehicle.carbody_pitch_inertia_kg_m2,
                M_t: vehicle.bogie_mass_kg, J_t: vehicle.bogie_pitch_inertia_kg_m2,
                M_w: vehicle.wheel_mass_kg, K_w: vehicle.primary_k_N_per_m,
                C_w: vehicle.primary_c_Ns_per_m, K_t: vehicle.secondary_k_N_per_m,
                C_t: vehicle.secondary_c_Ns_per_m, L_c: vehicle.bogie_centres_m / 2,
                L_t: (n - 1) / 2 * vehicle.axle_spacing_m, s: vehicle.share_on_rail,
                g: GRAVITY_MS2}
    raise ValueError(f"{type(vehicle).__name__} does not match the equations {eq.name!r}")


@lru_cache(maxsize=None)
def _functions(eq: VehicleEquations):
    return tuple(numeric_function(mat, eq.parameters) for mat in (eq.M, eq.C, eq.K, eq.gravity))


@dataclass(frozen=True)
class NumericVehicle:
    """M [kg, kg m^2], C [N s/m], K [N/m] (n, n) and gravity_N (n,) of the derived equations."""
    dof_names: tuple
    M: np.ndarray
    C: np.ndarray
    K: np.ndarray
    gravity_N: np.ndarray


def numeric_matrices(eq: VehicleEquations, vehicle) -> NumericVehicle:
    """The derived M, C, K, gravity evaluated for a vehicle dataclass (lambdified once)."""
    vals = values_for(eq.parameters, parameter_values(eq, vehicle))
    M, C, K, grav = (f(*vals) for f in _functions(eq))
    return NumericVehicle(eq.dof_names, M, C, K, grav.ravel())


@dataclass(frozen=True)
class VehicleModes:
    """Undamped modes: frequencies_hz (n_modes,), shapes (n_dof, n_modes) with the largest
    entry of each +1 [m or rad per unit], dof_names of the rows (wheels dropped if held)."""
    frequencies_hz: np.ndarray
    shapes: np.ndarray
    dof_names: tuple


def natural_modes(M: np.ndarray, K: np.ndarray, dof_names, wheels_fixed: bool = True) -> VehicleModes:
    """Solve K phi = omega^2 M phi (wheels held at z = 0 when ``wheels_fixed``)."""
    from scipy.linalg import eigh
    keep = [i for i, n in enumerate(dof_names) if not (wheels_fixed and n.startswith("z_w"))]
    lam, vec = eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)])
    big = np.argmax(np.abs(vec), axis=0)
    vec = vec / vec[big, np.arange(vec.shape[1])]
    return VehicleModes(np.sqrt(np.clip(lam, 0, None)) / (2 * np.pi), vec,
                        tuple(dof_names[i] for i in keep))


def vehicle_modes(eq: VehicleEquations, vehicle, wheels_fixed: bool = True) -> VehicleModes:
    """Modes of a vehicle dataclass from the derived (lambdified) matrices."""
    num = numeric_matrices(eq, vehicle)
    return natural_modes(num.M, num.K, eq.dof_names, wheels_fixed)


@lru_cache(maxsize=None)
def static_wheel_loads(eq: VehicleEquations) -> sp.Matrix:
    """Wheel reactions [N] of the vehicle standing on rigid rails (wheels held at z = 0).

    K_ss u_s = f_s for the sprung coordinates, then R_w = f_w - K_ws u_s.
    """
    w = list(eq.wheel_dof)
    sprung = [i for i in range(len(eq.dof_names)) if i not in w]
    Kss = eq.K.extract(sprung, sprung)
    u = Kss.LUsolve(eq.gravity.extract(sprung, [0]))
    R = eq.gravity.extract(w, [0]) - eq.K.extract(w, sprung) * u
    return R.applyfunc(sp.factor)


@dataclass(frozen=True)
class ModeSideView:
    """Vertical displacements of one mode shape at points of a side view (x ahead [m]).

    carbody_x_m (2,) the drawn ends of the car body, carbody_z (2,); bogie_x_m (2, 2) the
    outer axle positions of each bogie, bogie_z (2, 2); wheel_x_m (n_w,), wheel_z (n_w,).
    Displacements in the units of the mode shape (largest entry 1), z downward: z + x phi.
    """
    carbody_x_m: np.ndarray
    carbody_z: np.ndarray
    bogie_x_m: np.ndarray
    bogie_z: np.ndarray
    wheel_x_m: np.ndarray
    wheel_z: np.ndarray


def mode_side_view(modes: VehicleModes, vehicle, mode: int, overhang_m: float = 1.5) -> ModeSideView:
    """Where the bodies of a rail vehicle move in mode ``mode`` (0-based), for drawing."""
    from railedu.vehicle import rail_vehicle_layout
    shape = dict(zip(modes.dof_names, modes.shapes[:, mode]))
    get = lambda name: shape.get(name, 0.0)
    bogie_a, wheel_b = rail_vehicle_layout(vehicle)
    end = bogie_a[0] + wheel_b[0] + overhang_m
    car_x = np.array([-end, end])
    car_z = get("z_c") + car_x * get("phi_c")
    bogie_x = np.array([[a + wheel_b[-1], a + wheel_b[0]] for a in bogie_a])
    bogie_z = np.array([get(f"z_t{i + 1}") + (bogie_x[i] - a) * get(f"phi_t{i + 1}")
                        for i, a in enumerate(bogie_a)])
    wheel_x = np.concatenate([a + wheel_b for a in bogie_a])
    wheel_z = np.array([get(f"z_w{j + 1}") for j in range(len(wheel_x))])
    return ModeSideView(car_x, car_z, bogie_x, bogie_z, wheel_x, wheel_z)
