"""Unsteady vortex-lattice method with a free vortex wake (Katz & Plotkin, Low-Speed Aerodynamics,
2nd ed., sec. 13.12, in the body frame of the wing).

One time step:
1. shed: the wake's newest node row is re-attached at the trailing-edge ring line, and the ring
   between it and the previous row (which has moved downstream) takes the trailing-edge ring
   circulation of the previous step (Kelvin's theorem and the Kutta condition);
2. solve the wing's ring circulations for zero normal flow with the freestream and the known wake;
3. loads: Kutta-Joukowski on every bound edge with the local velocity (freestream plus all induced
   velocities), plus the unsteady Bernoulli term rho dGamma/dt A n on every panel;
4. convect every wake node with the local velocity (freestream plus wing and wake induced, free
   wake) over dt, explicit Euler.
The wake keeps at most `max_rows` rows; older rows are dropped and, with `far_wake`, the oldest
kept row is continued to infinity along the freestream by a horseshoe (so the truncated wake keeps
its trailing vorticity). Velocities at wake nodes use the Scully core of `WakeSettings.core_radius`
for all filaments; velocities on the wing use the lattice core for the wake too, because the
newest wake edge coincides with the trailing-edge ring edge and the two must cancel in steady flow.
"""

from __future__ import annotations

import dataclasses
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from aerolang.sim.aero_ckernel import (
    ring_field,
    ring_lattice_velocity,
    segment_velocity,
    semi_infinite_velocity,
)
from aerolang.sim.aero_linalg import LUFactors, lu_factor, lu_solve
from aerolang.sim.camber import max_camber
from aerolang.sim.gust import GustSample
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

CACHE_SIZE = 4
MAX_ALPHA = np.radians(30.0)


@dataclass(frozen=True, slots=True)
class WakeSettings:
    """The free vortex wake.

    max_rows     wake rows kept (truncation length = max_rows * V * dt) [-]
    core_radius  Scully core radius of all filaments when velocities are taken at wake nodes [m]
    free         convect wake nodes with the induced velocity (True) or with the freestream only
    far_wake     close the truncated wake with a horseshoe of its oldest row to infinity
    """

    max_rows: int = 40
    core_radius: float = 0.01
    free: bool = True
    far_wake: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.max_rows, int) or self.max_rows < 1:
            raise ValueError(f"wake.max_rows must be a positive integer, got {self.max_rows!r}")
        if not np.isfinite(self.core_radius) or self.core_radius <= 0.0:
            raise ValueError(
                f"wake.core_radius must be a positive length in m, got {self.core_radius!r}"
            )


@dataclass(frozen=True, slots=True, eq=False)
class WingSystem:
    """Geometry-dependent operators of the wing lattice (no wake)."""

    lattice: Lattice
    factors: LUFactors  # LU of the wing-on-wing normal-wash matrix (closed rings)
    normals: np.ndarray  # (n_p, 3) control-point normals of the boundary condition (with
    # elastic_geometry="linearised": turned by the elastic shape)
    bound_points: np.ndarray  # (n_p, 3) where bound-edge forces are evaluated
    bound_edges: np.ndarray  # (n_p, 3) bound edge vectors
    bound_from_wing: np.ndarray  # (n_p, n_p, 3) velocity at bound points per unit ring circulation
    panel_area_normal: np.ndarray  # (n_p, 3) panel area times unit normal
    panel_centres: np.ndarray  # (n_p, 3)
    strip_width: np.ndarray
    strip_station: np.ndarray


class FreeWakeUVLM:
    """Time-marching lattice of one wing with its free wake; `step` advances by dt.

    The wing is fixed in the body frame; the freestream V (cos alpha, 0, sin alpha) may change
    from step to step (airspeed steps, trim). `set_shape` morphs the wing (span, camber) while the
    wake is kept; `reset` removes the wake (impulsive start on the next step).
    """

    def __init__(
        self,
        planform: Planform,
        eta: float,
        settings: LatticeSettings | None = None,
        wake: WakeSettings | None = None,
    ):
        self.settings = settings or LatticeSettings()
        self.wake = wake or WakeSettings()
        self._systems: OrderedDict[bytes | None, WingSystem] = OrderedDict()
        max_camber(eta)
        self.planform, self.eta = planform, float(eta)
        self.reset()

    def set_shape(self, planform: Planform, eta: float) -> None:
        """Morph the wing (span, camber); the wake stays and re-attaches at the new trailing edge."""
        max_camber(eta)
        if planform != self.planform or float(eta) != self.eta:
            self._systems.clear()
        self.planform, self.eta = planform, float(eta)

    def reset(self) -> None:
        self.time = 0.0
        self.wake_nodes: np.ndarray | None = None  # (n_w+1, n_s+1, 3), newest row first
        self.wake_gamma = np.zeros((0, self.settings.modelled_span_panels))
        self.truncated = False
        self._gamma_previous: np.ndarray | None = None
        self._alpha_previous = 0.0

    @property
    def wake_rows(self) -> int:
        return self.wake_gamma.shape[0]

    def system(self, elastic: ElasticShape | None = None) -> WingSystem:
        key = None if elastic is None else elastic.key()
        found = self._systems.get(key)
        if found is None:
            if elastic is not None and self.settings.elastic_geometry == "linearised":
                rigid = self.system(None)
                normals = linearised_normals(rigid.lattice, self.planform, elastic).reshape(-1, 3)
                found = dataclasses.replace(rigid, normals=normals)
            else:
                found = assemble_wing_system(
                    build_lattice(self.planform, self.eta, self.settings, elastic),
                    spanwise_collocation_fraction(self.settings),
                )
            self._systems[key] = found
            if len(self._systems) > CACHE_SIZE:
                self._systems.popitem(last=False)
        else:
            self._systems.move_to_end(key)
        return found

    def step(
        self,
        dt: float,
        V: float,
        alpha: float,
        rho: float,
        elastic: ElasticShape | None = None,
        gust: GustSample | None = None,
    ) -> AeroLoads:
        """Advance by dt at the given freestream; the loads are those at the end of the step."""
        trial = self.trial(dt, V, alpha, rho, elastic, gust)
        self.commit(trial)
        return trial.loads

    def trial(
        self,
        dt: float,
        V: float,
        alpha: float,
        rho: float,
        elastic: ElasticShape | None = None,
        gust: GustSample | None = None,
    ) -> Trial:
        """The step by dt at this angle of attack and elastic shape, without advancing (see
        trim_trial). A gust adds its velocity at the control points, the bound edges and the
        free wake's nodes (the wake moves with the air)."""
        check_flow(V, alpha, rho)
        self._check_dt(dt)
        stage = self._begin(self.system(elastic), gust)
        loads, gamma = stage.loads(dt, V, alpha, rho)
        return Trial(stage, loads, gamma, dt, V, alpha, self.time)

    def trim_step(
        self,
        dt: float,
        V: float,
        rho: float,
        lift: float,
        elastic: ElasticShape | None = None,
        tolerance: float = 1e-9,
        gust: GustSample | None = None,
    ) -> AeroLoads:
        """Advance by dt at the angle of attack for which the wing carries `lift` [N] at the end of
        the step (secant iteration on alpha; the wake and its velocities are computed once)."""
        trial = self.trim_trial(dt, V, rho, lift, elastic, tolerance, gust)
        self.commit(trial)
        return trial.loads

    def trim_trial(
        self,
        dt: float,
        V: float,
        rho: float,
        lift: float,
        elastic: ElasticShape | None = None,
        tolerance: float = 1e-9,
        gust: GustSample | None = None,
    ) -> Trial:
        """The trimmed step by dt on this elastic shape, without advancing: the wake is shed and
        held, so trials of several shapes (the aeroelastic iteration) see the same wake, and the
        one flown is then `commit`ted."""
        check_flow(V, 0.0, rho)
        self._check_dt(dt)
        if not np.isfinite(lift):
            raise ValueError(f"required lift must be finite in N, got {lift!r}")
        stage = self._begin(self.system(elastic), gust)
        a0 = self._alpha_previous
        l0 = stage.loads(dt, V, a0, rho)
        a1 = a0 + np.radians(0.5)
        l1 = stage.loads(dt, V, a1, rho)
        for _ in range(20):
            slope = (l1[0].lift - l0[0].lift) / (a1 - a0)
            a0, l0 = a1, l1
            a1 = a1 + (lift - l1[0].lift) / slope
            if not abs(a1) <= MAX_ALPHA:
                raise ValueError(
                    f"lift {lift:.3g} N needs an angle of attack beyond 30 deg at V = {V:.3g} m/s"
                )
            l1 = stage.loads(dt, V, a1, rho)
            if abs(l1[0].lift - lift) <= tolerance * max(abs(lift), 1.0):
                break
        else:
            raise ArithmeticError(
                f"free-wake trim did not converge to lift {lift:.6g} N in 20 iterations"
            )
        loads, gamma = l1
        return Trial(stage, loads, gamma, dt, V, a1, self.time)

    def commit(self, trial: Trial) -> None:
        """Advance by the trial's step: convect the wake and keep the wing's circulation."""
        if trial.time != self.time:
            raise ValueError("a trial step can be committed once, at the time it was made")
        self._finish(trial.stage, trial.dt, trial.V, trial.alpha, trial.gamma)

    @staticmethod
    def _check_dt(dt: float) -> None:
        if not np.isfinite(dt) or dt <= 0.0:
            raise ValueError(f"time step dt must be positive in s, got {dt!r}")

    def _begin(self, system: WingSystem, gust: GustSample | None = None) -> _Stage:
        trailing = system.lattice.rings[-1]
        if self.wake_nodes is None:
            nodes, gamma = trailing[None].copy(), self.wake_gamma
        else:
            nodes = np.concatenate([trailing[None], self.wake_nodes])
            gamma = np.concatenate([self._gamma_previous[-1][None], self.wake_gamma])
        truncated = self.truncated
        if gamma.shape[0] > self.wake.max_rows:
            nodes, gamma, truncated = (
                nodes[: self.wake.max_rows + 1],
                gamma[: self.wake.max_rows],
                True,
            )
        return _Stage(self, system, nodes, gamma, truncated, gust)

    def _finish(self, stage: _Stage, dt: float, V: float, alpha: float, gamma: np.ndarray) -> None:
        freestream = V * np.array([np.cos(alpha), 0.0, np.sin(alpha)])
        if self.wake.free:
            points = stage.nodes.reshape(-1, 3)
            velocity = freestream + stage.velocity_at(points, gamma, self.wake.core_radius)
            if stage.gust is not None:
                velocity += stage.gust.velocity(points, alpha)
            nodes = stage.nodes + dt * velocity.reshape(stage.nodes.shape)
        else:
            nodes = stage.nodes + dt * freestream
        self.wake_nodes, self.wake_gamma, self.truncated = nodes, stage.gamma, stage.truncated
        self._gamma_previous = gamma
        self._alpha_previous = alpha
        self.time += dt


@dataclass(frozen=True, slots=True, eq=False)
class Trial:
    """A trimmed step not yet taken (`FreeWakeUVLM.trim_trial`)."""

    stage: _Stage
    loads: AeroLoads
    gamma: np.ndarray
    dt: float
    V: float
    alpha: float
    time: float  # the model's time when the trial was made


class _Stage:
    """One step after shedding: the wing system, the wake at its new rows, and their fields."""

    def __init__(
        self,
        model: FreeWakeUVLM,
        system: WingSystem,
        nodes: np.ndarray,
        gamma: np.ndarray,
        truncated: bool,
        gust: GustSample | None = None,
    ):
        self.model, self.system, self.nodes, self.gamma, self.truncated = (
            model,
            system,
            nodes,
            gamma,
            truncated,
        )
        self.gust = gust
        lattice = system.lattice
        n_p = system.normals.shape[0]
        points = np.concatenate([lattice.collocation.reshape(-1, 3), system.bound_points])
        # the wake's newest edge lies on the wing's trailing-edge ring edge: both take the wing's
        # core at wing points so that they cancel in steady flow
        wake_velocity = self.wake_velocity_at(points, lattice.core_radius)
        self.wake_at_control = wake_velocity[:n_p]
        self.wake_at_bound = wake_velocity[n_p:]
        self.wake_wash = np.einsum("pk,pk->p", self.wake_at_control, system.normals)
        self.previous = model._gamma_previous

    def wake_velocity_at(self, points: np.ndarray, core_radius: float) -> np.ndarray:
        symmetric = self.system.lattice.symmetric
        if self.gamma.shape[0] == 0:
            return np.zeros_like(points)
        velocity = ring_field(points, self.nodes, self.gamma, core_radius, symmetric)
        if self.truncated and self.model.wake.far_wake:
            velocity += self._far_wake_velocity(points, core_radius)
        return velocity

    def _far_wake_velocity(self, points: np.ndarray, core_radius: float) -> np.ndarray:
        """Horseshoe continuation of the oldest row: its rear edges cancelled, legs to infinity."""
        symmetric = self.system.lattice.symmetric
        last_nodes, last_gamma = self.nodes[-1], self.gamma[-1]
        rear = segment_velocity(points, last_nodes[:-1], last_nodes[1:], core_radius, symmetric)
        direction = last_nodes.mean(axis=0) - self.nodes[-2].mean(axis=0)
        direction /= np.linalg.norm(direction)
        legs = semi_infinite_velocity(points, last_nodes, direction, core_radius, symmetric)
        leg_strength = np.diff(last_gamma, prepend=0.0, append=0.0)  # node j: Gamma_(j-1) - Gamma_j
        return np.einsum("psk,s->pk", rear, last_gamma) - np.einsum("psk,s->pk", legs, leg_strength)

    def velocity_at(
        self, points: np.ndarray, wing_gamma: np.ndarray, core_radius: float
    ) -> np.ndarray:
        """Induced velocity of wing and wake at arbitrary points (wake convection)."""
        rings = self.system.lattice.rings
        wing = ring_field(points, rings, wing_gamma, core_radius, self.system.lattice.symmetric)
        return wing + self.wake_velocity_at(points, core_radius)

    def loads(self, dt: float, V: float, alpha: float, rho: float) -> tuple[AeroLoads, np.ndarray]:
        system = self.system
        n_c, n_s = system.lattice.shape
        ca, sa = np.cos(alpha), np.sin(alpha)
        freestream = V * np.array([ca, 0.0, sa])
        rhs = -(system.normals @ freestream) - self.wake_wash
        if self.gust is not None:
            collocation = system.lattice.collocation.reshape(-1, 3)
            rhs -= np.einsum("pk,pk->p", self.gust.velocity(collocation, alpha), system.normals)
        gamma = lu_solve(system.factors, rhs).reshape(n_c, n_s)
        bound = np.diff(gamma, axis=0, prepend=0.0).ravel()
        local = (
            freestream
            + np.einsum("pqk,q->pk", system.bound_from_wing, gamma.ravel())
            + self.wake_at_bound
        )
        if self.gust is not None:
            local = local + self.gust.velocity(system.bound_points, alpha)
        force = rho * bound[:, None] * cross(local, system.bound_edges)
        rate = (gamma - (0.0 if self.previous is None else self.previous)) / dt
        unsteady = rho * rate.ravel()[:, None] * system.panel_area_normal
        lift_dir = np.array([-sa, 0.0, ca])
        drag_dir = np.array([ca, 0.0, sa])
        total = force + unsteady
        width = system.strip_width
        lift_strip = (total @ lift_dir).reshape(n_c, n_s).sum(axis=0)
        drag_strip = (total @ drag_dir).reshape(n_c, n_s).sum(axis=0)
        axis = system.lattice.elastic_axis
        arm_bound = system.bound_points.reshape(n_c, n_s, 3) - axis[None]
        arm_panel = system.panel_centres.reshape(n_c, n_s, 3) - axis[None]
        f_b, f_u = force.reshape(n_c, n_s, 3), unsteady.reshape(n_c, n_s, 3)
        moment_strip = (
            arm_bound[..., 2] * f_b[..., 0]
            - arm_bound[..., 0] * f_b[..., 2]
            + arm_panel[..., 2] * f_u[..., 0]
            - arm_panel[..., 0] * f_u[..., 2]
        ).sum(axis=0)
        halves = 2.0 if system.lattice.symmetric else 1.0
        lift, drag = halves * lift_strip.sum(), halves * drag_strip.sum()
        dynamic_pressure = 0.5 * rho * V * V
        area = self.model.planform.area
        y = system.strip_station
        starboard = slice(None) if system.lattice.symmetric else slice(y.size // 2, None)
        chord = self.model.planform.chord(y)
        lift_per_span = lift_strip / width
        with np.errstate(divide="ignore", invalid="ignore"):
            alpha_induced = np.where(lift_strip != 0.0, drag_strip / lift_strip, 0.0)
        loads = AeroLoads(
            CL=lift / (dynamic_pressure * area),
            CDi=drag / (dynamic_pressure * area),
            lift=float(lift),
            induced_drag=float(drag),
            area=area,
            alpha=float(alpha),
            V=float(V),
            rho=float(rho),
            y=y[starboard],
            strip_width=width[starboard],
            chord=chord[starboard],
            lift_per_span=lift_per_span[starboard],
            moment_per_span=(moment_strip / width)[starboard],
            cl_local=(lift_per_span / (dynamic_pressure * chord))[starboard],
            alpha_induced=alpha_induced[starboard],
            circulation=gamma[-1][starboard],
            elastic_axis=self.model.planform.elastic_axis,
            drag_method="near-field",
            CDi_near_field=drag / (dynamic_pressure * area),
            unsteady_lift_per_span=((unsteady @ lift_dir).reshape(n_c, n_s).sum(axis=0) / width)[
                starboard
            ],
        )
        return loads, gamma


def assemble_wing_system(lattice: Lattice, fraction: np.ndarray) -> WingSystem:
    core_radius = lattice.core_radius
    n_c, n_s = lattice.shape
    n_p = n_c * n_s
    rings = lattice.rings
    bound_a, bound_b = rings[:-1, :-1], rings[:-1, 1:]
    bound_points = ((1.0 - fraction)[:, None] * bound_a + fraction[:, None] * bound_b).reshape(
        -1, 3
    )
    points = np.concatenate([lattice.collocation.reshape(-1, 3), bound_points])
    velocity = ring_lattice_velocity(points, rings, core_radius, lattice.symmetric).reshape(
        2 * n_p, n_p, 3
    )
    normals = lattice.normals.reshape(-1, 3)
    matrix = np.einsum("pqk,pk->pq", velocity[:n_p], normals)
    corners = lattice.corners
    area_normal = 0.5 * cross(
        corners[1:, 1:] - corners[:-1, :-1], corners[:-1, 1:] - corners[1:, :-1]
    )
    centres = 0.25 * (corners[1:, 1:] + corners[:-1, :-1] + corners[:-1, 1:] + corners[1:, :-1])
    width = np.diff(lattice.strip_y)
    return WingSystem(
        lattice=lattice,
        factors=lu_factor(matrix),
        normals=normals,
        bound_points=bound_points,
        bound_edges=(bound_b - bound_a).reshape(-1, 3),
        bound_from_wing=velocity[n_p:],
        panel_area_normal=area_normal.reshape(-1, 3),
        panel_centres=centres.reshape(-1, 3),
        strip_width=width,
        strip_station=lattice.strip_y[:-1] + fraction * width,
    )
