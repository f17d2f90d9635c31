"""Steady vortex-lattice method (ring vortices with a steady horseshoe wake).

Conventions
- Body axes x aft, y starboard, z up; the freestream is V (cos alpha, 0, sin alpha).
- The steady wake leaves the trailing-edge ring line along +x (the chord plane of the root), not
  along the freestream: the lattice is then independent of alpha and the circulation is exactly
  Gamma = V (cos alpha Gamma_x + sin alpha Gamma_z), two right-hand sides of one factorisation.
- Lift comes from Kutta-Joukowski on the spanwise (bound) ring edges with the freestream,
  dF = rho Gamma_b V x dl, so lift per span is rho V Gamma(y) as in lifting-line theory.
- Induced drag is reported from the Trefftz plane (far-field momentum balance on the wake trace):
  it is independent of where induced angles are sampled on the chord and converges fastest with
  the mesh. The near-field Kutta-Joukowski value with the local induced velocities
  is reported alongside as a cross-check.
"""

from __future__ import annotations

import dataclasses
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from aerolang.sim.aero_ckernel import ring_lattice_velocity
from aerolang.sim.aero_linalg import LUFactors, lu_factor, lu_solve
from aerolang.sim.camber import max_camber
from aerolang.sim.loads import AeroLoads, ElasticShape, check_flow
from aerolang.sim.mesh import (
    Lattice,
    LatticeSettings,
    build_lattice,
    cross,
    linearised_normals,
    spanwise_collocation_fraction,
)
from aerolang.sim.planform import Planform

X_AXIS = np.array([1.0, 0.0, 0.0])
Z_AXIS = np.array([0.0, 0.0, 1.0])
MAX_ALPHA = np.radians(30.0)
CACHE_SIZE = 4
"""Lattice systems kept per solver: the rigid wing plus the last few elastic shapes."""


@dataclass(frozen=True, slots=True, eq=False)
class SteadySystem:
    """Everything about one lattice geometry that does not depend on V, alpha or rho.

    Per unit airspeed, the circulation is cos(alpha) gamma_x + sin(alpha) gamma_z; the panel-level
    operators turn circulations into loads, and `reduced` holds them already applied to gamma_x
    and gamma_z, so that a solve costs a few operations on strip arrays.
    """

    lattice: Lattice
    factors: LUFactors  # LU factors of the influence matrix
    gamma_x: np.ndarray  # (n_c, n_s) ring circulation for a unit freestream along x
    gamma_z: np.ndarray  # (n_c, n_s) ring circulation for a unit freestream along z
    strip_width: np.ndarray  # (n_s,) [m]
    strip_station: np.ndarray  # (n_s,) spanwise station of each strip's control points [m]
    trefftz: np.ndarray  # (n_s, n_s): strip circulation -> integral of v_n ds on each wake strip
    near_x: np.ndarray  # (n_c*n_s, n_c*n_s): bound drag form, x part (see _near_field_forms)
    near_z: np.ndarray
    moment_x: np.ndarray  # (n_c, n_s): nose-up moment arm factors of rho V Gamma_b
    moment_z: np.ndarray
    bound_velocity: (
        np.ndarray
    )  # (n_p, n_p, 3): velocity at each bound point per unit ring circulation
    reduced: ReducedLoads


@dataclass(frozen=True, slots=True, eq=False)
class ReducedLoads:
    """Load operators applied to the unit solutions; subscripts x, z stand for cos(alpha) and
    sin(alpha) factors, so e.g. strip circulation = V (cos a strip_x + sin a strip_z)."""

    strip_x: np.ndarray
    strip_z: np.ndarray
    v_n_ds_x: np.ndarray
    v_n_ds_z: np.ndarray
    moment_xx: np.ndarray  # per strip, times rho V^2 cos^2 a
    moment_xz: np.ndarray  # times rho V^2 cos a sin a
    moment_zz: np.ndarray  # times rho V^2 sin^2 a
    near_drag: np.ndarray  # (4,): times rho V^2 (cos^3, cos^2 sin, cos sin^2, sin^3)


def reduce_loads(
    gamma_x: np.ndarray,
    gamma_z: np.ndarray,
    trefftz: np.ndarray,
    near_x: np.ndarray,
    near_z: np.ndarray,
    moment_x: np.ndarray,
    moment_z: np.ndarray,
) -> ReducedLoads:
    bx, bz = bound_circulation(gamma_x), bound_circulation(gamma_z)
    sx, sz = gamma_x[-1], gamma_z[-1]
    bound = np.stack([bx.ravel(), bz.ravel()])  # (2, n_p): rows x, z
    gamma = np.column_stack([gamma_x.ravel(), gamma_z.ravel()])
    # D / (rho V^2) = (c bx + s bz) . (c Nx + s Nz) . (c gx + s gz); f[i, j] = b_i . N . g_j
    fx, fz = bound @ near_x @ gamma, bound @ near_z @ gamma
    near = np.array(
        [fx[0, 0], fx[0, 1] + fz[0, 0] + fx[1, 0], fz[0, 1] + fx[1, 1] + fz[1, 0], fz[1, 1]]
    )
    return ReducedLoads(
        strip_x=sx,
        strip_z=sz,
        v_n_ds_x=trefftz @ sx,
        v_n_ds_z=trefftz @ sz,
        moment_xx=np.sum(bx * moment_x, axis=0),
        moment_xz=np.sum(bx * moment_z + bz * moment_x, axis=0),
        moment_zz=np.sum(bz * moment_z, axis=0),
        near_drag=near,
    )


class SteadyVLM:
    """Steady lattice of one wing shape (planform, camber eta); elastic shapes vary per call.

    solve(V, alpha, rho, elastic) gives the loads at a geometric angle of attack; trim(V, rho, lift,
    elastic) finds the angle of attack at which the wing carries a required lift (level flight).
    Systems are cached by elastic shape (and, with freestream-aligned wake legs, by the angle of
    attack), so repeated solves of one geometry cost a few products.
    """

    def __init__(self, planform: Planform, eta: float, settings: LatticeSettings | None = None):
        max_camber(eta)  # rejects an unusable camber parameter up front
        self.planform = planform
        self.eta = float(eta)
        self.settings = settings or LatticeSettings()
        self._systems: OrderedDict[tuple, SteadySystem] = OrderedDict()

    def system(self, elastic: ElasticShape | None = None, alpha: float = 0.0) -> SteadySystem:
        """The lattice system of a shape; with `wake_legs = "freestream"` its legs along alpha."""
        freestream_legs = self.settings.wake_legs == "freestream"
        key = (None if elastic is None else elastic.key(), float(alpha) if freestream_legs else 0.0)
        found = self._systems.get(key)
        if found is None:
            if elastic is not None and self.settings.elastic_geometry == "linearised":
                found = linearised_system(self.system(None, alpha), self.planform, elastic)
            else:
                found = assemble_steady_system(
                    build_lattice(self.planform, self.eta, self.settings, elastic),
                    spanwise_collocation_fraction(self.settings),
                    np.array([np.cos(alpha), 0.0, np.sin(alpha)]) if freestream_legs else X_AXIS,
                )
            self._systems[key] = found
            if len(self._systems) > CACHE_SIZE:
                self._systems.popitem(last=False)
        else:
            self._systems.move_to_end(key)
        return found

    def solve(
        self, V: float, alpha: float, rho: float, elastic: ElasticShape | None = None
    ) -> AeroLoads:
        check_flow(V, alpha, rho)
        return self._loads(self.system(elastic, alpha), V, alpha, rho)

    def _loads(self, system: SteadySystem, V: float, alpha: float, rho: float) -> AeroLoads:
        if self.settings.forces == "local":
            return local_velocity_loads(system, self.planform, V, alpha, rho)
        return steady_loads(system, self.planform, V, alpha, rho)

    def trim(
        self, V: float, rho: float, lift: float, elastic: ElasticShape | None = None
    ) -> AeroLoads:
        """Loads at the angle of attack (nearest zero) where the whole wing's lift equals `lift` [N].

        Planar legs and freestream forces: in closed form. Freestream-aligned legs move the lattice
        with alpha and local-velocity forces add a term quadratic in the circulation, so these
        iterate from the closed-form angle (fixed point on the legs' direction, secant on the
        lift) until the lift is within 1e-10 of `lift`.
        """
        check_flow(V, 0.0, rho)
        if not np.isfinite(lift):
            raise ValueError(f"required lift must be finite in N, got {lift!r}")
        alpha = self._closed_form_trim(self.system(elastic, 0.0), V, rho, lift)
        if self.settings.wake_legs == "planar" and self.settings.forces == "freestream":
            return steady_loads(self.system(elastic), self.planform, V, alpha, rho)
        tolerance = 1e-10 * max(abs(lift), 1e-9)
        for _ in range(30):
            system = self.system(elastic, alpha)
            if self.settings.forces == "local":
                loads = self._secant_trim(system, V, rho, lift, alpha, tolerance)
            else:
                loads = steady_loads(
                    system, self.planform, V, self._closed_form_trim(system, V, rho, lift), rho
                )
            if self.settings.wake_legs == "planar" or abs(loads.alpha - alpha) <= 1e-12:
                return loads
            alpha = loads.alpha
        raise ArithmeticError(f"steady trim to lift {lift:.6g} N did not converge")

    def _closed_form_trim(self, system: SteadySystem, V: float, rho: float, lift: float) -> float:
        """Freestream Kutta-Joukowski on this system: lift = rho V^2 R cos(a - phase)."""
        lx, lz = (
            system.reduced.strip_x @ system.strip_width,
            system.reduced.strip_z @ system.strip_width,
        )
        amplitude, phase = np.hypot(lx, lz), np.arctan2(lz, lx)
        ratio = lift / (rho * V * V * amplitude * self._halves())
        alpha = phase - np.arccos(ratio) if abs(ratio) <= 1.0 else np.inf
        if abs(alpha) > MAX_ALPHA:
            raise ValueError(
                f"lift {lift:.3g} N needs an angle of attack beyond 30 deg at V = {V:.3g} m/s"
            )
        return float(alpha)

    def _secant_trim(
        self,
        system: SteadySystem,
        V: float,
        rho: float,
        lift: float,
        alpha: float,
        tolerance: float,
    ) -> AeroLoads:
        a0, l0 = alpha, local_velocity_loads(system, self.planform, V, alpha, rho)
        if abs(l0.lift - lift) <= tolerance:
            return l0
        a1 = a0 + 1e-3
        l1 = local_velocity_loads(system, self.planform, V, a1, rho)
        for _ in range(30):
            if abs(l1.lift - lift) <= tolerance:
                return l1
            a0, a1 = a1, a1 + (lift - l1.lift) * (a1 - a0) / (l1.lift - l0.lift)
            if not abs(a1) <= MAX_ALPHA:
                raise ValueError(
                    f"lift {lift:.3g} N needs an angle of attack beyond 30 deg at V = {V:.3g} m/s"
                )
            l0, l1 = l1, local_velocity_loads(system, self.planform, V, a1, rho)
        raise ArithmeticError(f"steady trim to lift {lift:.6g} N did not converge")

    def _halves(self) -> float:
        return 2.0 if self.settings.symmetric else 1.0


def assemble_steady_system(
    lattice: Lattice, fraction: np.ndarray, wake_direction: np.ndarray = X_AXIS
) -> SteadySystem:
    n_c, n_s = lattice.shape
    core_radius = lattice.core_radius
    symmetric = lattice.symmetric
    points = lattice.collocation.reshape(-1, 3)
    normals = lattice.normals.reshape(-1, 3)
    trailing_edge = lattice.rings[-1]
    bound_a, bound_b = lattice.rings[:-1, :-1], lattice.rings[:-1, 1:]
    on_bound = ((1.0 - fraction)[:, None] * bound_a + fraction[:, None] * bound_b).reshape(-1, 3)
    n_panels = n_c * n_s
    # one kernel pass for the control points and the bound-edge points of the drag check
    velocity = ring_lattice_velocity(
        np.concatenate([points, on_bound]), lattice.rings, core_radius, symmetric, wake_direction
    ).reshape(2 * n_panels, n_panels, 3)
    matrix = np.einsum("pqk,pk->pq", velocity[:n_panels], normals)
    rhs = -np.column_stack([normals @ X_AXIS, normals @ Z_AXIS])
    factors = lu_factor(matrix)
    solution = lu_solve(factors, rhs)
    gamma_x, gamma_z = solution[:, 0].reshape(n_c, n_s), solution[:, 1].reshape(n_c, n_s)
    strip_width = np.diff(lattice.strip_y)
    near_x, near_z = _near_field_forms(lattice, velocity[n_panels:])
    moment_x, moment_z = _moment_factors(lattice)
    station = lattice.strip_y[:-1] + fraction * strip_width
    trefftz = _trefftz_matrix(trailing_edge, fraction, core_radius, symmetric)
    return SteadySystem(
        lattice,
        factors,
        gamma_x,
        gamma_z,
        strip_width,
        station,
        trefftz,
        near_x,
        near_z,
        moment_x,
        moment_z,
        velocity[n_panels:],
        reduce_loads(gamma_x, gamma_z, trefftz, near_x, near_z, moment_x, moment_z),
    )


def linearised_system(
    rigid: SteadySystem, planform: Planform, elastic: ElasticShape
) -> SteadySystem:
    """The elastic wing to first order in the deformation: the rigid wing's influence matrix and
    load operators, with the boundary condition on the deformed normals.

    The vortex positions stay where they are (see mesh.linearised_normals), an error of second
    order in the deflection (the approach of linear static aeroelasticity, e.g. doublet-lattice
    practice); it keeps one factorisation per span and camber, which makes the coupling cheap.
    """
    lattice = rigid.lattice
    n_c, n_s = lattice.shape
    normals = linearised_normals(lattice, planform, elastic)
    nx, nz = normals[..., 0], normals[..., 2]  # the freestream has no y component
    rhs = -np.column_stack([nx.ravel(), nz.ravel()])
    solution = lu_solve(rigid.factors, rhs)
    gamma_x, gamma_z = solution[:, 0].reshape(n_c, n_s), solution[:, 1].reshape(n_c, n_s)
    reduced = reduce_loads(
        gamma_x, gamma_z, rigid.trefftz, rigid.near_x, rigid.near_z, rigid.moment_x, rigid.moment_z
    )
    return dataclasses.replace(rigid, gamma_x=gamma_x, gamma_z=gamma_z, reduced=reduced)


def bound_circulation(gamma: np.ndarray) -> np.ndarray:
    """Circulation of the spanwise edge on the quarter chord of each panel: Gamma_i - Gamma_(i-1)."""
    bound = gamma.copy()
    bound[1:] -= gamma[:-1]
    return bound


def _trefftz_matrix(
    trailing_edge: np.ndarray, fraction: np.ndarray, core_radius: float, symmetric: bool
) -> np.ndarray:
    """Matrix T with (T Gamma_strip)_j = integral over wake strip j of the normal induced velocity.

    Far downstream the wake is a set of 2-D point vortices at the trailing-edge ring nodes (y, z):
    node k carries Gamma_(k-1) - Gamma_k, the image of a half-wing carries the opposite strength
    at (-y, z). The velocity is evaluated at the middle of each wake strip; v_n ds = v . (-dz, dy).
    """
    node_yz = trailing_edge[:, 1:]
    middle = node_yz[:-1] + fraction[:, None] * (node_yz[1:] - node_yz[:-1])
    step = node_yz[1:] - node_yz[:-1]
    sources, sign = node_yz, 1.0
    if symmetric:
        sources = np.concatenate([node_yz, node_yz * np.array([-1.0, 1.0])])
        sign = np.concatenate([np.ones(node_yz.shape[0]), -np.ones(node_yz.shape[0])])
    ry = middle[:, 0, None] - sources[None, :, 0]
    rz = middle[:, 1, None] - sources[None, :, 1]
    # unit vortex along +x: v = (x_hat x r) / (2 pi r^2) = (-r_z, r_y) / (2 pi r^2); v_n ds = v . (-dz, dy)
    v_n = (
        sign
        * (rz * step[:, 1, None] + ry * step[:, 0, None])
        / (2.0 * np.pi * (ry * ry + rz * rz + core_radius**2))
    )
    if symmetric:
        v_n = v_n[:, : node_yz.shape[0]] + v_n[:, node_yz.shape[0] :]
    # node k carries Gamma_(k-1) - Gamma_k: the matrix is the difference of neighbouring columns
    return v_n[:, 1:] - v_n[:, :-1]


def _near_field_forms(lattice: Lattice, induced: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bilinear forms for the near-field induced drag: D = rho * gb . (cos a Nx + sin a Nz) . gamma,

    with gb the bound-edge circulations and `induced` (panels, rings, 3) the velocity induced by
    each ring and its wake on each bound edge, at the spanwise station of the control points: the
    force on bound edge p is rho gb_p (v_p x l_p), its drag part v_p . (l_p x e_D). Taking all
    vortices (not only the trailing ones, as Katz & Plotkin do for unswept wings) keeps the check
    valid on the tapered wing, whose bound lines are swept.
    """
    edge = (lattice.rings[:-1, 1:] - lattice.rings[:-1, :-1]).reshape(-1, 3)
    # l x x = (0, l_z, -l_y), l x z = (l_y, -l_x, 0)
    near_x = induced[..., 1] * edge[:, None, 2] - induced[..., 2] * edge[:, None, 1]
    near_z = induced[..., 0] * edge[:, None, 1] - induced[..., 1] * edge[:, None, 0]
    return near_x, near_z


def _moment_factors(lattice: Lattice) -> tuple[np.ndarray, np.ndarray]:
    """Nose-up moment about the elastic axis of the force rho V gb (e x dl) on each bound edge, per
    unit rho V gb, for e = x and e = z: (r x (e x dl))_y with r from the elastic axis to the edge."""
    rings = lattice.rings
    edge_y = rings[:-1, 1:, 1] - rings[:-1, :-1, 1]
    arm = 0.5 * (rings[:-1, 1:] + rings[:-1, :-1]) - lattice.elastic_axis[None, :, :]
    # x x l = (0, -l_z, l_y) and z x l = (-l_y, l_x, 0), so (r x F)_y = r_z F_x - r_x F_z gives
    return -arm[..., 0] * edge_y, -arm[..., 2] * edge_y


def steady_loads(
    system: SteadySystem, planform: Planform, V: float, alpha: float, rho: float
) -> AeroLoads:
    ca, sa = np.cos(alpha), np.sin(alpha)
    r = system.reduced
    strip_gamma = V * (ca * r.strip_x + sa * r.strip_z)
    v_n_ds = V * (ca * r.v_n_ds_x + sa * r.v_n_ds_z)
    width = system.strip_width
    rho_v2 = rho * V * V
    lift_per_span = rho * V * strip_gamma
    moment_per_span = (
        rho_v2 * (ca * ca * r.moment_xx + ca * sa * r.moment_xz + sa * sa * r.moment_zz) / width
    )
    near_drag = rho_v2 * (r.near_drag @ np.array([ca**3, ca * ca * sa, ca * sa * sa, sa**3]))
    halves = 2.0 if system.lattice.symmetric else 1.0
    lift = halves * float(lift_per_span @ width)
    induced_drag = -0.5 * halves * rho * float(strip_gamma @ v_n_ds)
    dynamic_pressure = 0.5 * rho_v2
    area = planform.area
    y = system.strip_station
    starboard = slice(None) if system.lattice.symmetric else slice(y.size // 2, None)
    chord = planform.chord(y)
    return AeroLoads(
        CL=lift / (dynamic_pressure * area),
        CDi=induced_drag / (dynamic_pressure * area),
        lift=lift,
        induced_drag=induced_drag,
        area=area,
        alpha=float(alpha),
        V=float(V),
        rho=float(rho),
        y=y[starboard],
        strip_width=width[starboard],
        chord=chord[starboard],
        lift_per_span=lift_per_span[starboard],
        moment_per_span=moment_per_span[starboard],
        cl_local=(lift_per_span / (dynamic_pressure * chord))[starboard],
        alpha_induced=(-v_n_ds / (2.0 * V * width))[starboard],
        circulation=strip_gamma[starboard],
        elastic_axis=planform.elastic_axis,
        drag_method="trefftz",
        CDi_near_field=float(halves * near_drag / (dynamic_pressure * area)),
    )


def local_velocity_loads(
    system: SteadySystem, planform: Planform, V: float, alpha: float, rho: float
) -> AeroLoads:
    """Kutta-Joukowski on every bound edge with the local velocity, dF = rho Gamma_b (V + v) x dl,
    v induced by all rings and their wake at the edge's spanwise control station (the peers'
    force); lift, moment and the near-field drag from these forces, the Trefftz drag as before."""
    base = steady_loads(system, planform, V, alpha, rho)
    lattice = system.lattice
    n_c, n_s = lattice.shape
    ca, sa = np.cos(alpha), np.sin(alpha)
    gamma = V * (ca * system.gamma_x + sa * system.gamma_z)
    bound = bound_circulation(gamma).ravel()
    rings = lattice.rings
    edges = (rings[:-1, 1:] - rings[:-1, :-1]).reshape(-1, 3)
    local = V * np.array([ca, 0.0, sa]) + np.einsum(
        "pqk,q->pk", system.bound_velocity, gamma.ravel()
    )
    force = (rho * bound[:, None] * cross(local, edges)).reshape(n_c, n_s, 3)
    lift_strip = (force @ np.array([-sa, 0.0, ca])).sum(axis=0)
    drag_strip = (force @ np.array([ca, 0.0, sa])).sum(axis=0)
    arm = 0.5 * (rings[:-1, 1:] + rings[:-1, :-1]) - lattice.elastic_axis[None, :, :]
    moment_strip = (arm[..., 2] * force[..., 0] - arm[..., 0] * force[..., 2]).sum(axis=0)
    halves = 2.0 if lattice.symmetric else 1.0
    width = system.strip_width
    lift = halves * float(lift_strip.sum())
    dynamic_pressure = 0.5 * rho * V * V
    starboard = slice(None) if lattice.symmetric else slice(n_s // 2, None)
    lift_per_span = (lift_strip / width)[starboard]
    return dataclasses.replace(
        base,
        CL=lift / (dynamic_pressure * base.area),
        lift=lift,
        lift_per_span=lift_per_span,
        moment_per_span=(moment_strip / width)[starboard],
        cl_local=lift_per_span / (dynamic_pressure * base.chord),
        CDi_near_field=halves * float(drag_strip.sum()) / (dynamic_pressure * base.area),
    )
