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

Load transfer: the strip lift per span q(y) (N/m) and the torque per span about the elastic axis
m(y) (N m/m) given at the strip stations are interpolated linearly onto the beam nodes and taken to
zero at the tip, where the circulation of a lifting surface vanishes; the lift acts normal to the
beam (small angles). The wing's own weight (inertia relief) is not modelled, which overstates the
deflection slightly.
"""

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from aerolang.sim.beam import BeamResponse, CantileverBeam
from aerolang.sim.flight import planform
from aerolang.sim.loads import AeroLoads, ElasticShape
from aerolang.sim.mesh import LatticeSettings
from aerolang.sim.scenario import AeroelasticConfig, Scenario, StructureConfig
from aerolang.sim.uvlm import FreeWakeUVLM, WakeSettings
from aerolang.sim.vlm import SteadyVLM


@dataclass(frozen=True, slots=True, eq=False)
class CoupledSolution:
    """The converged (or last) state of one aeroelastic step."""

    loads: AeroLoads
    beam: BeamResponse | None  # None for the rigid wing
    iterations: int  # lattice solves used
    converged: bool

    @property
    def tip_deflection(self) -> float:
        return 0.0 if self.beam is None else self.beam.tip_deflection

    @property
    def tip_twist(self) -> float:
        return 0.0 if self.beam is None else self.beam.tip_twist


def nodal_loads(loads: AeroLoads, y_nodes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Lift and torque per span at the beam nodes, zero at the tip node."""
    tip = y_nodes[-1]
    y = np.append(loads.y, tip)
    q = np.interp(y_nodes, y, np.append(loads.lift_per_span, 0.0))
    m = np.interp(y_nodes, y, np.append(loads.moment_per_span, 0.0))
    return q, m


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
        # Current deflection and twist at the nodes (a shape in span fraction).
        self._w = np.zeros(structure.n_elements + 1)
        self._phi = np.zeros(structure.n_elements + 1)
        self._previous: tuple[np.ndarray, np.ndarray] | None = (
            None  # the step before's, for extrapolate()
        )

    def beam(self, semi_span: float) -> CantileverBeam:
        if semi_span != self._beam.y[-1]:
            self._beam = self._unit_beam.with_length(semi_span)
        return self._beam

    def shape(self, semi_span: float) -> ElasticShape | None:
        """The current elastic shape on a half-wing of `semi_span` m (None: rigid)."""
        if self.structure.rigid:
            return None
        return ElasticShape(self.beam(semi_span).y, self._w, self._phi)

    def extrapolate(self) -> None:
        """Free wake: start the next step's iteration from the linear extrapolation of the last
        two steps' shapes (a shape moving at constant rate, as under a rate-limited span drive, is
        predicted exactly), so that nearly every step needs one trial."""
        current = (self._w, self._phi)
        if self._previous is not None:
            self._w = 2.0 * self._w - self._previous[0]
            self._phi = 2.0 * self._phi - self._previous[1]
        self._previous = current

    def update(self, loads: AeroLoads, semi_span: float) -> tuple[BeamResponse, bool]:
        """Beam response to `loads`; moves the current shape towards it; True if within tolerance."""
        cfg = self.settings
        response = self.beam(semi_span).solve(*nodal_loads(loads, self._beam.y))
        dw = response.deflection - self._w
        dphi = response.twist - self._phi
        converged = bool(
            np.max(np.abs(dw)) <= cfg.deflection_tolerance
            and np.max(np.abs(dphi)) <= cfg.twist_tolerance
        )
        self._w = self._w + cfg.relaxation * dw
        self._phi = self._phi + cfg.relaxation * dphi
        return response, converged

    def iterate(
        self, loads_on: Callable[[ElasticShape | None], AeroLoads], semi_span: float
    ) -> CoupledSolution:
        """The loads `loads_on` gives for the current shape, and the beam's answer to them, repeated
        from the shape it answers until the two agree to tolerance (the rigid wing: once)."""
        if self.structure.rigid:
            return CoupledSolution(loads_on(None), None, 1, True)
        for iteration in range(1, self.settings.max_iterations + 1):  # noqa: B007 (the count is returned)
            loads = loads_on(self.shape(semi_span))
            response, converged = self.update(loads, semi_span)
            if converged:
                break
        return CoupledSolution(loads, response, iteration, converged)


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
            lattice.core_radius,
            lattice.elastic_geometry,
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

    def solve(self, span: float, eta: float, airspeed: float) -> CoupledSolution:
        """Lift = weight at this span, camber and airspeed (free wake: and advance the wake by dt)."""
        self._morph(span, eta)
        flight = self.scenario.flight
        if not self.free_wake:
            solution = self.wing.iterate(
                lambda shape: self._solver.trim(airspeed, flight.air_density, flight.weight, shape),
                0.5 * span,
            )
        else:
            solution = self._free_wake_step(0.5 * span, airspeed)
        self.unconverged_steps += not solution.converged
        return solution

    def _free_wake_step(self, semi_span: float, airspeed: float) -> CoupledSolution:
        """Trials of the step on successive shapes, the wake held, until the beam's response to a
        trial's loads is within tolerance of the shape tried; that trial is flown."""
        flight, solver = self.scenario.flight, self._solver
        trials = []

        def fly(shape: ElasticShape | None) -> AeroLoads:
            trials.append(
                solver.trim_trial(self.dt, airspeed, flight.air_density, flight.weight, shape)
            )
            return trials[-1].loads

        self.wing.extrapolate()
        solution = self.wing.iterate(fly, semi_span)
        solver.commit(trials[-1])
        return solution

    def warm_up(self, span: float, eta: float, airspeed: float) -> None:
        """Free wake: fly `wake.warmup` s at the initial state so t = 0 starts on a developed wake."""
        if self.free_wake:
            for _ in range(round(self.scenario.wake.warmup / self.dt)):
                self.solve(span, eta, airspeed)
            self.unconverged_steps = 0
