"""The track: a rail of beam elements on discrete sleeper supports (or a Winkler bed).

Nouns are small frozen dataclasses in SI units; ``assemble_track`` turns them into the
sparse mass, damping and stiffness matrices M, C, K of the track.

Support chain at every sleeper (any layer below the pad may be omitted)::

    rail --pad (k_p, c_p)--> sleeper (m_s) --ballast (k_b, c_b)--> ballast mass (m_b)
         --subgrade (k_f, c_f)--> ground

Source of the model: 002 Section 3 and Table 1 (Zakeri et al. 2020).  The last spring of
the chain is tied to the ground.  A layer mass given as 0 leaves a massless node (a pad
and a ballast spring in series with no sleeper mass between them).

DOF numbering (interleaved along x so the matrices are banded): for each rail node from
x = 0: [w, theta] and, at a sleeper node, then [sleeper] and [ballast mass] where present.
z is downward positive; theta = dw/dx.

Ends: the rail at each end carries the static impedance of the track that would continue
beyond it (the Schur complement of a long extension of the same track condensed onto the
end node's w and theta) plus a dashpot, so that the end neither stiffens nor softens the
track and waves leaving the model are damped; a wheel beyond an end loads it through that
continuing track.  See railedu.ends.
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from railedu import elements



@dataclass(frozen=True)
class Rail:
    """Rail properties for one rail.

    E_Pa: Young's modulus E [Pa]; I_m4: second moment of area I [m^4];
    mass_kg_per_m: mass per unit length m = rho A [kg/m];
    shear_modulus_Pa, shear_coefficient, area_m2: for the Timoshenko beam (kappa G A);
    damping_alpha_per_s, damping_beta_s: Rayleigh damping C = alpha M + beta K of the rail
    (002 Eq. 12), zero by default.
    """
    E_Pa: float = 2.06e11              # 002 Table 1, E
    I_m4: float = 3.22e-5              # 002 Table 1, I (printed with unit N/m, read as m^4)
    mass_kg_per_m: float = 60.0        # 002 Table 1, rho = 60 "kg/m^3" with A = 1 m^2: 60 kg/m
    shear_modulus_Pa: float = 7.9e10   # steel, for the Timoshenko option
    shear_coefficient: float = 0.4     # kappa of a rail section (typical for UIC60; chosen)
    area_m2: float = 7.67e-3           # UIC60 section area (for kappa G A and rho I)
    damping_alpha_per_s: float = 0.0
    damping_beta_s: float = 0.0

    @property
    def EI_Nm2(self) -> float:
        return self.E_Pa * self.I_m4

    @property
    def shear_stiffness_N(self) -> float:
        """kappa G A [N]."""
        return self.shear_coefficient * self.shear_modulus_Pa * self.area_m2

    @property
    def rotary_inertia_kg_m(self) -> float:
        """rho I [kg m] = m I / A."""
        return self.mass_kg_per_m * self.I_m4 / self.area_m2


@dataclass(frozen=True)
class Layer:
    """A spring-dashpot layer: stiffness k [N/m] and damping c [N s/m] per sleeper (per rail)."""
    k_N_per_m: float
    c_Ns_per_m: float = 0.0


@dataclass(frozen=True)
class Defect:
    """A local change of the track.

    kind = "unsupported_sleeper": the ballast under ``sleeper`` acts only in compression
    once the sleeper has closed ``gap_mm`` (None: never in contact).
    kind = "soft_spot": ballast and subgrade stiffness times ``stiffness_factor`` on
    sleepers ``from_sleeper`` .. ``to_sleeper`` (inclusive).
    kind = "pad_stiffness": pad stiffness times ``factor`` at ``sleeper`` (None: all).
    Sleepers are counted from 1 as in the papers.
    """
    kind: str
    sleeper: int | None = None
    gap_mm: float | None = None
    from_sleeper: int | None = None
    to_sleeper: int | None = None
    stiffness_factor: float | None = None
    factor: float | None = None


@dataclass(frozen=True)
class Track:
    """A straight track of ``n_sleepers`` sleepers at ``sleeper_spacing_m`` [m].

    foundation: "discrete" (sleepers with the layer chain) or "winkler" (continuous bed
    of modulus ``winkler_modulus_N_per_m2`` [N/m^2] and damping
    ``winkler_damping_Ns_per_m2`` [N s/m^2] under the same rail length).
    beam: "euler_bernoulli" or "timoshenko".
    Per-sleeper factors (tuples of length n_sleepers, or None for all ones) multiply the
    pad, ballast and subgrade stiffness: they carry support scatter.
    """
    rail: Rail = field(default_factory=Rail)
    n_sleepers: int = 60
    sleeper_spacing_m: float = 0.6
    elements_per_bay: int = 2
    foundation: str = "discrete"
    beam: str = "euler_bernoulli"
    pad: Layer | None = Layer(2.4e8, 2.48e4)
    sleeper_mass_kg: float | None = 160.0
    ballast: Layer | None = Layer(7.0e7, 1.8e5)
    ballast_mass_kg: float | None = 700.0
    subgrade: Layer | None = Layer(1.3e8, 6.23e4)
    winkler_modulus_N_per_m2: float | None = None
    winkler_damping_Ns_per_m2: float = 0.0
    defects: tuple = ()
    pad_k_factors: tuple | None = None
    ballast_k_factors: tuple | None = None
    subgrade_k_factors: tuple | None = None
    end_treatment: str = "semi_infinite"   # or "free"

    @property
    def length_m(self) -> float:
        return (self.n_sleepers - 1) * self.sleeper_spacing_m

    def sleeper_x_m(self, sleeper: int) -> float:
        """Position of sleeper k (1-based) [m]: x = (k - 1) * spacing."""
        return (sleeper - 1) * self.sleeper_spacing_m

    def sleeper_at(self, x_m: float) -> int:
        """The sleeper (1-based) nearest to position x [m]: k = round(x / spacing) + 1."""
        return int(round(x_m / self.sleeper_spacing_m)) + 1


def with_defects(track: Track, *defects: Defect) -> Track:
    """A copy of ``track`` with ``defects`` added."""
    return replace(track, defects=tuple(track.defects) + tuple(defects))


# validation and per-sleeper values live in railedu.supports (re-exported here)
from railedu.supports import (DEFECT_KINDS, Supports, equivalent_winkler_modulus_N_per_m2,  # noqa: E402,F401
                              support_stiffness_N_per_m, supports, validate_track)


# --------------------------------------------------------------------------- assembly

@dataclass(frozen=True)
class TrackModel:
    """The assembled track.

    node_x_m (n_nodes,): rail node positions; rail_w_dof, rail_theta_dof (n_nodes,);
    sleeper_dof, ballast_dof (n_sleepers,): -1 where absent; sleeper_node (n_sleepers,);
    M, C, K: scipy CSR matrices (n_dof, n_dof) [kg, N s/m, N/m];
    gap elements (compression-only ballast springs): gap_top_dof, gap_bottom_dof (-1 =
    ground), gap_k, gap_c, gap_m, gap_sleeper (1-based).
    """
    track: Track
    node_x_m: np.ndarray
    element_length_m: float
    rail_w_dof: np.ndarray
    rail_theta_dof: np.ndarray
    sleeper_dof: np.ndarray
    ballast_dof: np.ndarray
    sleeper_node: np.ndarray
    M: sp.csr_matrix
    C: sp.csr_matrix
    K: sp.csr_matrix
    gap_top_dof: np.ndarray
    gap_bottom_dof: np.ndarray
    gap_k: np.ndarray
    gap_c: np.ndarray
    gap_m: np.ndarray
    gap_sleeper: np.ndarray
    end: object = None
    shear_parameter: float = 0.0      # Phi of the rail elements (0: Euler-Bernoulli)

    @property
    def n_dof(self) -> int:
        return self.K.shape[0]

    @property
    def n_elements(self) -> int:
        return len(self.node_x_m) - 1

    def element_dofs(self, e: int) -> np.ndarray:
        """The 4 rail DOFs (w_i, theta_i, w_j, theta_j) of element e (0-based)."""
        return np.array([self.rail_w_dof[e], self.rail_theta_dof[e],
                         self.rail_w_dof[e + 1], self.rail_theta_dof[e + 1]])

    def locate(self, x_m: float) -> tuple[int, float]:
        """Element index and local coordinate [m] of position x (clipped to the rail)."""
        L = self.element_length_m
        e = int(np.clip(np.floor(x_m / L), 0, self.n_elements - 1))
        return e, float(np.clip(x_m - e * L, 0.0, L))

    def load_vector(self, x_m: float) -> tuple[np.ndarray, np.ndarray]:
        """DOFs and nodal loads of a unit point load at x: the Hermite functions of 002 Eq. (15).

        The same functions interpolate the rail under a wheel, for both beam theories.  For
        the Timoshenko element they are not its own interpolation (elements.timoshenko_shape),
        which turns nearly linear between nodes when Phi >> 1 (short elements): a wheel
        moving on it feels every node as a kink and rings at the element-passing
        frequency.  Loads at nodes, and everything static at nodes, are exact either way.
        """
        e, xl = self.locate(x_m)
        return self.element_dofs(e), elements.hermite_shape(xl, self.element_length_m)


def _dof_numbering(track: Track, n_nodes: int, epb: int):
    n_s = track.n_sleepers
    discrete = track.foundation == "discrete"
    has_sleeper = discrete and track.ballast is not None
    has_ballast = discrete and track.subgrade is not None
    w = np.empty(n_nodes, dtype=np.int64)
    th = np.empty(n_nodes, dtype=np.int64)
    s_dof = -np.ones(n_s, dtype=np.int64)
    b_dof = -np.ones(n_s, dtype=np.int64)
    nxt = 0
    for node in range(n_nodes):
        w[node], th[node] = nxt, nxt + 1
        nxt += 2
        if discrete and node % epb == 0:
            k = node // epb
            if has_sleeper:
                s_dof[k] = nxt
                nxt += 1
            if has_ballast:
                b_dof[k] = nxt
                nxt += 1
    return w, th, s_dof, b_dof, nxt


def _rail_element(track: Track, L: float):
    r = track.rail
    if track.beam == "timoshenko":
        ke = elements.timoshenko_stiffness(r.EI_Nm2, r.shear_stiffness_N, L)
        me = elements.timoshenko_mass(r.mass_kg_per_m, r.rotary_inertia_kg_m, r.EI_Nm2,
                                      r.shear_stiffness_N, L)
    else:
        ke = elements.beam_stiffness(r.EI_Nm2, L)
        me = elements.beam_mass(r.mass_kg_per_m, L)
    return ke, me


class _Coo:
    """Collects (row, col, value) triplets of a symmetric matrix."""

    def __init__(self):
        self.r, self.c, self.v = [], [], []

    def block(self, dofs, mat):
        dofs = np.asarray(dofs)
        self.r.append(np.repeat(dofs, len(dofs)))
        self.c.append(np.tile(dofs, len(dofs)))
        self.v.append(np.asarray(mat, dtype=float).ravel())

    def blocks(self, dofs, mat):
        """The same element matrix ``mat`` (m, m) at every row of ``dofs`` (n_el, m): what a loop
        of ``block`` over the elements gives, in one step."""
        dofs = np.asarray(dofs)
        n, m = dofs.shape
        self.r.append(np.repeat(dofs, m, axis=1).ravel())
        self.c.append(np.tile(dofs, (1, m)).ravel())
        self.v.append(np.tile(np.asarray(mat, dtype=float).ravel(), n))

    def springs(self, i, j, k):
        """Springs k between DOFs i and j (j = -1: ground), one per entry of the arrays; zero
        springs skipped.  A spring between i and j adds [[k, -k], [-k, k]] to rows and columns
        (i, j); one to ground adds k at (i, i)."""
        i = np.asarray(i)
        j, k = np.broadcast_to(j, i.shape), np.broadcast_to(np.asarray(k, dtype=float), i.shape)
        keep = k != 0.0
        i, j, k = i[keep], j[keep], k[keep]
        g = j < 0
        if g.any():
            self.r.append(i[g])
            self.c.append(i[g])
            self.v.append(k[g])
        i, j, k = i[~g], j[~g], k[~g]
        if len(k):
            self.r.append(np.concatenate([i, i, j, j]))
            self.c.append(np.concatenate([i, j, i, j]))
            self.v.append(np.concatenate([k, -k, -k, k]))

    def masses(self, i, m):
        """Lumped masses m at DOFs i (on the diagonal, like springs to ground)."""
        self.springs(i, -1, m)

    def matrix(self, n):
        if not self.r:
            return sp.csr_matrix((n, n))
        return sp.coo_matrix((np.concatenate(self.v), (np.concatenate(self.r), np.concatenate(self.c))),
                             shape=(n, n)).tocsr()


def assemble_track(track: Track) -> TrackModel:
    """Assemble M, C, K of the track (validated first).  See the module docstring."""
    validate_track(track)
    epb = int(track.elements_per_bay)
    L = track.sleeper_spacing_m / epb
    n_el = (track.n_sleepers - 1) * epb
    n_nodes = n_el + 1
    w, th, s_dof, b_dof, n_dof = _dof_numbering(track, n_nodes, epb)
    Kc, Mc, Cc = _Coo(), _Coo(), _Coo()
    ke, me = _rail_element(track, L)
    r = track.rail
    phi = elements.shear_parameter(r.EI_Nm2, r.shear_stiffness_N, L) if track.beam == "timoshenko" else 0.0
    ce = r.damping_alpha_per_s * me + r.damping_beta_s * ke
    # element e joins nodes e and e + 1: DOFs (w_e, theta_e, w_e+1, theta_e+1), the same matrices
    el_dofs = np.column_stack([w[:-1], th[:-1], w[1:], th[1:]])
    Kc.blocks(el_dofs, ke)
    Mc.blocks(el_dofs, me)
    if np.any(ce):
        Cc.blocks(el_dofs, ce)
    gaps = dict(top=[], bottom=[], k=[], c=[], m=[], sleeper=[])
    if track.foundation == "winkler":
        kf = elements.consistent_foundation(track.winkler_modulus_N_per_m2, L, phi)
        cf = elements.consistent_foundation(track.winkler_damping_Ns_per_m2, L, phi)
        Kc.blocks(el_dofs, kf)
        if track.winkler_damping_Ns_per_m2:
            Cc.blocks(el_dofs, cf)
    else:
        sup = supports(track)
        rail = w[np.arange(track.n_sleepers) * epb]    # the rail node above each sleeper
        below_pad = np.asarray(s_dof)                  # the sleeper's DOF; -1: pad to ground
        below_ballast = np.asarray(b_dof)              # the ballast mass's DOF; -1: none
        Kc.springs(rail, below_pad, sup.pad_k)
        Cc.springs(rail, below_pad, sup.pad_c)
        sl = below_pad >= 0                            # sleepers that are masses of their own
        Mc.masses(below_pad[sl], sup.sleeper_m[sl])
        linear = sl & (sup.ballast_mode == 0)
        Kc.springs(below_pad[linear], below_ballast[linear], sup.ballast_k[linear])
        Cc.springs(below_pad[linear], below_ballast[linear], sup.ballast_c[linear])
        for k in np.flatnonzero(sl & (sup.ballast_mode == 2)):     # ballast gap elements
            for key, val in (("top", below_pad[k]), ("bottom", below_ballast[k]), ("k", sup.ballast_k[k]),
                             ("c", sup.ballast_c[k]), ("m", sup.gap_m[k]), ("sleeper", k + 1)):
                gaps[key].append(val)
        bal = sl & (below_ballast >= 0)
        Mc.masses(below_ballast[bal], sup.ballast_m[bal])
        Kc.springs(below_ballast[bal], -1, sup.subgrade_k[bal])
        Cc.springs(below_ballast[bal], -1, sup.subgrade_c[bal])
    end = None
    if track.end_treatment == "semi_infinite":
        from railedu.ends import end_model
        end = end_model(track)
        for node in (0, n_nodes - 1):
            sign = -1.0 if node == 0 else 1.0          # mirror: theta flips sign at the left end
            mirror = np.diag([1.0, sign])
            Kc.block([w[node], th[node]], mirror @ end.k_end @ mirror)
            Cc.block([w[node]], [[end.c_end]])
    return TrackModel(
        track=track, node_x_m=np.arange(n_nodes) * L, element_length_m=L,
        rail_w_dof=w, rail_theta_dof=th, sleeper_dof=s_dof, ballast_dof=b_dof,
        sleeper_node=np.arange(track.n_sleepers) * epb,
        M=Mc.matrix(n_dof), C=Cc.matrix(n_dof), K=Kc.matrix(n_dof),
        gap_top_dof=np.array(gaps["top"], dtype=np.int64),
        gap_bottom_dof=np.array(gaps["bottom"], dtype=np.int64),
        gap_k=np.array(gaps["k"], dtype=float), gap_c=np.array(gaps["c"], dtype=float),
        gap_m=np.array(gaps["m"], dtype=float), gap_sleeper=np.array(gaps["sleeper"], dtype=np.int64),
        end=end, shear_parameter=phi)


def _support_damping_per_sleeper(track: Track) -> float:
    """Series dashpot of the layer chain (upper bound of the static damping) [N s/m]."""
    cs = [l.c_Ns_per_m for l in (track.pad, track.ballast, track.subgrade) if l is not None]
    if any(c == 0 for c in cs):
        return 0.0
    return 1.0 / sum(1.0 / c for c in cs)


def static_point_stiffness_N_per_m(model: TrackModel, x_m: float) -> float:
    """Static rail stiffness P / w(x) [N/m] under a point load at x (K u = N P)."""
    dofs, N = model.load_vector(x_m)
    f = np.zeros(model.n_dof)
    f[dofs] = N
    K = model.K.tocsc()
    free = _constrained_free(model)
    u = np.zeros(model.n_dof)
    u[free] = spla.spsolve(K[free][:, free], f[free])
    return 1.0 / float(N @ u[dofs])


def _constrained_free(model: TrackModel) -> np.ndarray:
    """DOFs with stiffness (a sleeper whose ballast is removed still hangs on its pad)."""
    diag = model.K.diagonal()
    return np.flatnonzero(diag > 0)
