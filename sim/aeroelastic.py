"""Static aeroelastic coupling of the lattice and the spar, solved once per time step.

Quasi-steady lattice (strong coupling): trim the lattice for L = W on the current elastic shape,
map its lift and torque per span onto the beam nodes, solve the beam, and repeat with the new shape
until no node's deflection moves more than `deflection_tolerance` and no node's twist more than
`twist_tolerance` (fixed-point iteration, optionally under-relaxed). The iteration warm-starts from
the previous step's shape (kept per node, i.e. as a function of the span fraction, so it carries
over when the span changes), which makes a step in slowly varying flight converge in one or two
lattice solves. The loads returned are those of the last shape tried, the deflections those of the
beam under these loads: the two agree to the tolerance.

Free wake (strong coupling with the wake held): the step's wake is shed once, and trial steps on
successive shapes (each trimmed, none advancing the wake) are iterated in the same way until the
beam's response to a trial's loads is within tolerance of the shape tried; that trial is flown and
the wake convected. The first shape tried is the linear extrapolation of the last two steps' shapes,
which is usually within tolerance already (one trial per step).

Load transfer (work-equivalent): the lattice's strip loads, lift per span q and nose-up moment
per span m about the spar point of the strip (both constant over each strip), become the nodal
forces and torques that do the same virtual work on the beam's piecewise-linear (hat) shape
functions, F_i = integral q N_i dy. Total lift and root moment are then conserved to round-off.
The beam runs along the spar's own line, swept by Lambda (Planform.spar_sweep), with the
coordinate xi = y / cos(Lambda): the strip moment about y splits into a torque about the spar,
m cos(Lambda) per unit y, and a bending couple about the in-plane normal, -m sin(Lambda) per unit
y, whose work on the bending slope is a pair of nodal forces; the section's streamwise incidence
change, which the lattice sees, is phi = theta cos(Lambda) - w' sin(Lambda) (bend-twist coupling:
an aft-swept wing that bends up washes out). The lift acts normal to the beam (small angles). The
wing's own weight (inertia relief) is not modelled, which overstates the deflection slightly.
"""

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from aerolang.sim.beam import BeamResponse, CantileverBeam, hat_integrals, hat_values, nodal_slope
from aerolang.sim.flight import planform
from aerolang.sim.gust import GustSample
from aerolang.sim.loads import AeroLoads, ElasticShape
from aerolang.sim.mesh import LatticeSettings
from aerolang.sim.planform import Planform
from aerolang.sim.scenario import AeroelasticConfig, Scenario, StructureConfig
from aerolang.sim.uvlm import FreeWakeUVLM, Trial, WakeSettings
from aerolang.sim.vlm import SteadyVLM


@dataclass(frozen=True, slots=True, eq=False)
class CoupledSolution:
    """The converged (or last) state of one aeroelastic step."""

    loads: AeroLoads
    beam: BeamResponse | None  # None for the rigid wing; along the spar (xi, w, theta)
    iterations: int  # lattice solves used
    converged: bool
    spar_sweep: float = 0.0  # rad, of the spar the beam runs along

    @property
    def shape(self) -> ElasticShape | None:
        """The beam's answer as the lattice sees it (deflection and streamwise twist)."""
        if self.beam is None:
            return None
        cos, sin = math.cos(self.spar_sweep), math.sin(self.spar_sweep)
        beam = self.beam
        return ElasticShape(beam.y * cos, beam.deflection, cos * beam.twist - sin * beam.slope)

    @property
    def tip_deflection(self) -> float:
        return 0.0 if self.beam is None else float(self.beam.deflection[-1])

    @property
    def tip_twist(self) -> float:
        """Streamwise tip twist (rotation about y, nose-up positive) [rad]."""
        if self.beam is None:
            return 0.0
        cos, sin = math.cos(self.spar_sweep), math.sin(self.spar_sweep)
        return float(cos * self.beam.twist[-1] - sin * self.beam.slope[-1])


def nodal_forces(
    loads: AeroLoads, y_nodes: np.ndarray, spar_sweep: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Work-equivalent nodal forces (N) and torques about the spar (N m) at the beam nodes, whose
    spanwise stations are `y_nodes` (root to tip), from the strip loads of `loads`."""
    weights, jumps = _transfer(loads.strip_width, y_nodes)
    cos, sin = math.cos(spar_sweep), math.sin(spar_sweep)
    couple = -loads.moment_per_span * sin * cos  # bending couple per unit spar length
    forces = weights @ loads.lift_per_span + jumps @ couple
    torques = cos * (weights @ loads.moment_per_span)
    return forces, torques


_TRANSFERS: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}


def _transfer(strip_width: np.ndarray, y_nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(W, J): W[i, j] the integral of N_i over strip j, J[i, j] that of dN_i / dy. Both depend
    only on the span fractions (W scales with the semi-span), so they are cached by those."""
    edges = np.concatenate([[0.0], np.cumsum(strip_width)])
    scale = y_nodes[-1]
    key = np.round(edges / scale, 12).tobytes() + np.round(y_nodes / scale, 12).tobytes()
    unit = _TRANSFERS.get(key)
    if unit is None:
        nodes = y_nodes / scale
        points = edges / scale
        hats = hat_values(nodes, points)
        unit = (hat_integrals(nodes, points), (hats[1:] - hats[:-1]).T)
        if len(_TRANSFERS) > 64:
            _TRANSFERS.clear()
        _TRANSFERS[key] = unit
    return scale * unit[0], unit[1]


class AeroelasticWing:
    """The spar's current shape and its update from loads; solves a steady step to tolerance."""

    def __init__(self, structure: StructureConfig, settings: AeroelasticConfig):
        self.structure = structure
        self.settings = settings
        # Assembled once at unit length; rescaled to each span (exact, see CantileverBeam.with_length).
        self._unit_beam = CantileverBeam.create(
            1.0, structure.n_elements, structure.bending_stiffness, structure.torsional_stiffness
        )
        self._beam = self._unit_beam
        # Current deflection and torsion at the nodes along the spar (a shape in span fraction).
        self._w = np.zeros(structure.n_elements + 1)
        self._theta = np.zeros(structure.n_elements + 1)
        self._previous: tuple[np.ndarray, np.ndarray] | None = (
            None  # the step before's, for extrapolate()
        )

    def beam(self, wing: Planform) -> CantileverBeam:
        """The spar of `wing` along its own line (length semi-span / cos(sweep))."""
        length = wing.spar_length
        if length != self._beam.y[-1]:
            self._beam = self._unit_beam.with_length(length)
        return self._beam

    def shape(self, wing: Planform) -> ElasticShape | None:
        """The current elastic shape on `wing` (None: rigid)."""
        if self.structure.rigid:
            return None
        return self._as_shape(self.beam(wing), wing.spar_sweep, self._w, self._theta)

    @staticmethod
    def _as_shape(
        beam: CantileverBeam, sweep: float, w: np.ndarray, theta: np.ndarray
    ) -> ElasticShape:
        """Deflection and streamwise twist theta cos(sweep) - w' sin(sweep) at the nodes' y."""
        cos, sin = math.cos(sweep), math.sin(sweep)
        phi = theta if sin == 0.0 else cos * theta - sin * nodal_slope(beam.y, w)
        return ElasticShape(beam.y * cos, w, phi)

    def extrapolate(self) -> None:
        """Free wake: start the next step's iteration from the linear extrapolation of the last
        two steps' shapes (a shape moving at constant rate, as under a rate-limited span drive, is
        predicted exactly), so that nearly every step needs one trial."""
        current = (self._w, self._theta)
        if self._previous is not None:
            self._w = 2.0 * self._w - self._previous[0]
            self._theta = 2.0 * self._theta - self._previous[1]
        self._previous = current

    def update(self, loads: AeroLoads, wing: Planform) -> tuple[BeamResponse, bool]:
        """Beam response to `loads`; moves the current shape towards it; True if within tolerance."""
        cfg = self.settings
        beam = self.beam(wing)
        sweep = wing.spar_sweep
        response = beam.solve_forces(*nodal_forces(loads, beam.y * math.cos(sweep), sweep))
        dw = response.deflection - self._w
        dtheta = response.twist - self._theta
        converged = bool(
            np.max(np.abs(dw)) <= cfg.deflection_tolerance
            and np.max(np.abs(dtheta)) <= cfg.twist_tolerance
        )
        self._w = self._w + cfg.relaxation * dw
        self._theta = self._theta + cfg.relaxation * dtheta
        return response, converged

    def iterate(
        self, loads_on: Callable[[ElasticShape | None], AeroLoads], wing: Planform
    ) -> CoupledSolution:
        """The loads `loads_on` gives for the current shape, and the beam's answer to them, repeated
        from the shape it answers until the two agree to tolerance (the rigid wing: once)."""
        if self.structure.rigid:
            return CoupledSolution(loads_on(None), None, 1, True)
        for iteration in range(1, self.settings.max_iterations + 1):  # noqa: B007 (the count is returned)
            loads = loads_on(self.shape(wing))
            response, converged = self.update(loads, wing)
            if converged:
                break
        return CoupledSolution(loads, response, iteration, converged, wing.spar_sweep)


def wake_settings(scenario: Scenario) -> WakeSettings:
    """The scenario's wake: its truncation length becomes rows of (initial airspeed x dt)."""
    wake, dt = scenario.wake, scenario.simulation.dt
    rows = max(1, round(wake.length / (scenario.flight.airspeed * dt)))
    return WakeSettings(
        max_rows=rows, core_radius=wake.core_radius, free=wake.free, far_wake=wake.far_wake
    )


class CoupledAero:
    """The aero model of a scenario on the aeroelastic wing: one `solve` per time step.

    Quasi-steady: the steady lattice is rebuilt only when the span or the camber changes (for an
    unchanged shape its cached influence system is reused). Free wake: one time-marching lattice
    whose wing is morphed in place, keeping its wake.
    """

    def __init__(self, scenario: Scenario):
        lattice = scenario.lattice
        self.settings = LatticeSettings(
            lattice.n_span,
            lattice.n_chord,
            lattice.span_spacing,
            lattice.chord_spacing,
            True,
            lattice.core_size,
            lattice.elastic_geometry,
            wake_legs=lattice.wake_legs,
            forces=lattice.forces,
        )
        self.scenario = scenario
        self.dt = scenario.simulation.dt
        self.free_wake = scenario.simulation.aero_model == "free_wake"
        self.wing = AeroelasticWing(scenario.structure, scenario.aeroelastic)
        self.unconverged_steps = 0
        self._solver: SteadyVLM | FreeWakeUVLM | None = None
        self._shape = (float("nan"), float("nan"))

    def _morph(self, span: float, eta: float) -> None:
        if (span, eta) == self._shape:
            return
        shape = planform(self.scenario.wing, span)
        if not self.free_wake:
            self._solver = SteadyVLM(shape, eta, self.settings)
        elif self._solver is None:
            self._solver = FreeWakeUVLM(shape, eta, self.settings, wake_settings(self.scenario))
        else:
            self._solver.set_shape(shape, eta)
        self._shape = (span, eta)

    def solve(
        self,
        span: float,
        eta: float,
        airspeed: float,
        gust: GustSample | None = None,
        lift: float | None = None,
    ) -> CoupledSolution:
        """The angle of attack trimmed for `lift` (default the weight) at this span, camber and
        airspeed (free wake: and advance the wake by dt). A quasi-steady gust is trimmed out at
        once: the loads' alpha is then the wing's effective angle, body alpha + w_g / V."""
        self._morph(span, eta)
        flight = self.scenario.flight
        required = flight.weight if lift is None else lift
        if not self.free_wake:
            solution = self.wing.iterate(
                lambda shape: self._solver.trim(airspeed, flight.air_density, required, shape),
                self._solver.planform,
            )
        else:
            solution = self._free_wake_step(
                lambda shape: self._solver.trim_trial(
                    self.dt, airspeed, flight.air_density, required, shape, gust=gust
                )
            )
        self.unconverged_steps += not solution.converged
        return solution

    def solve_at(
        self, span: float, eta: float, airspeed: float, alpha: float, gust: GustSample | None = None
    ) -> CoupledSolution:
        """The elastic wing at the body angle of attack `alpha` (flown by the pitch dynamics);
        free wake: advance the wake by dt with the gust at every panel; quasi-steady: the gust as
        the angle w_g / V at the root quarter chord (the loads' alpha is then that sum)."""
        self._morph(span, eta)
        rho = self.scenario.flight.air_density
        solver = self._solver
        if not self.free_wake:
            if gust is not None:
                alpha += math.atan(gust.at(self.gust_reference_x) / airspeed)
            solution = self.wing.iterate(
                lambda shape: solver.solve(airspeed, alpha, rho, shape), solver.planform
            )
        else:
            solution = self._free_wake_step(
                lambda shape: solver.trial(self.dt, airspeed, alpha, rho, shape, gust)
            )
        self.unconverged_steps += not solution.converged
        return solution

    @property
    def gust_reference_x(self) -> float:
        """Where the quasi-steady wing samples a gust: the root quarter chord [m]."""
        return 0.25 * self.scenario.wing.root_chord

    def _free_wake_step(self, trial_on: Callable[[ElasticShape | None], Trial]) -> CoupledSolution:
        """Trials of the step on successive shapes, the wake held, until the beam's response to a
        trial's loads is within tolerance of the shape tried; that trial is flown."""
        trials = []

        def fly(shape: ElasticShape | None) -> AeroLoads:
            trials.append(trial_on(shape))
            return trials[-1].loads

        self.wing.extrapolate()
        solution = self.wing.iterate(fly, self._solver.planform)
        self._solver.commit(trials[-1])
        return solution

    def warm_up(self, span: float, eta: float, airspeed: float, lift: float | None = None) -> None:
        """Free wake: fly `wake.warmup` s at the initial state so t = 0 starts on a developed wake."""
        if self.free_wake:
            for _ in range(round(self.scenario.wake.warmup / self.dt)):
                self.solve(span, eta, airspeed, lift=lift)
            self.unconverged_steps = 0
