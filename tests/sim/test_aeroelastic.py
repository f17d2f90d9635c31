"""Load transfer from the lattice to the spar, and the spar along its own (swept) line."""

import dataclasses
import math

import numpy as np
import pytest
from aerolang.sim.aeroelastic import AeroelasticWing, nodal_forces
from aerolang.sim.beam import CantileverBeam, hat_integrals
from aerolang.sim.mesh import LatticeSettings
from aerolang.sim.planform import Planform
from aerolang.sim.scenario import AeroelasticConfig, StructureConfig
from aerolang.sim.vlm import SteadyVLM

EI, GJ = 5.0, 3.0


def case_loads(n_span: int = 20, spacing: str = "cosine"):
    settings = LatticeSettings(n_span, 4, span_spacing=spacing)
    return SteadyVLM(Planform(0.8), 0.18, settings).solve(12.0, math.radians(5.0), 1.225)


@pytest.mark.parametrize("n_elements", [10, 32, 64])
@pytest.mark.parametrize("spacing", ["cosine", "uniform", "cosine_tips_root"])
def test_work_equivalent_loads_conserve_lift_torque_and_root_moment(n_elements, spacing):
    loads = case_loads(20, spacing)
    beam = CantileverBeam.create(0.4, n_elements, EI, GJ)
    forces, torques = nodal_forces(loads, beam.y)
    edges = np.concatenate([[0.0], np.cumsum(loads.strip_width)])
    lift = loads.lift_per_span @ loads.strip_width
    root_moment = loads.lift_per_span @ (0.5 * np.diff(edges**2))
    torque = loads.moment_per_span @ loads.strip_width
    assert 2.0 * lift == pytest.approx(loads.lift, rel=1e-12)
    assert forces.sum() == pytest.approx(lift, rel=1e-13)
    assert forces @ beam.y == pytest.approx(root_moment, rel=1e-13)
    assert torques.sum() == pytest.approx(torque, rel=1e-12)
    # the beam carries that root moment, M(0) = EI 2 w_1 / h^2 (ghost node), and root torque
    # (exact in exact arithmetic; the pentadiagonal solve loses a few digits, cond ~ N^4)
    response = beam.solve_forces(forces, torques)
    h = beam.y[1]
    assert EI * 2.0 * response.deflection[1] / h**2 == pytest.approx(root_moment, rel=1e-8)
    assert GJ * response.twist[1] / h == pytest.approx(torque - torques[0], rel=1e-8)


def test_hat_integrals_are_exact_for_linear_loads():
    nodes = np.linspace(0.0, 1.0, 9)
    edges = np.array([0.0, 0.07, 0.3, 0.31, 0.62, 1.0])
    weights = hat_integrals(nodes, edges)
    assert np.allclose(weights.sum(axis=0), np.diff(edges), rtol=0, atol=1e-15)
    assert np.allclose(nodes @ weights, 0.5 * np.diff(edges**2), rtol=0, atol=1e-15)


def fake_loads(lift_per_span: float, moment_per_span: float, semi_span: float, n: int = 200):
    base = case_loads()
    width = np.full(n, semi_span / n)
    y = (np.arange(n) + 0.5) * width
    return dataclasses.replace(
        base,
        y=y,
        strip_width=width,
        lift_per_span=np.full(n, lift_per_span),
        moment_per_span=np.full(n, moment_per_span),
    )


def solve_swept(wing: Planform, loads):
    structure = StructureConfig(bending_stiffness=EI, torsional_stiffness=GJ, n_elements=64)
    aeroelastic = AeroelasticConfig(deflection_tolerance=1e-14, twist_tolerance=1e-14)
    return AeroelasticWing(structure, aeroelastic).iterate(lambda shape: loads, wing)


@pytest.mark.parametrize("sweep_deg", [-25.0, 0.0, 30.0])
def test_swept_spar_bend_twist_coupling_matches_the_swept_cantilever(sweep_deg):
    """A rectangular wing swept by Lambda: its spar is a cantilever of length L = s / cos Lambda.
    A uniform lift q per span on the spar bends it, w'(L) = q cos(Lambda) L^3 / (6 EI), and the
    section's streamwise incidence changes by -w' sin(Lambda) (wash-out when swept aft); a uniform
    moment m about y twists it by theta = m cos^2(Lambda) L^2 / (2 GJ) and bends it by the couple
    -m sin(Lambda) cos(Lambda) per unit length, w'(L) = mu L^2 / (2 EI)."""
    sweep = math.radians(sweep_deg)
    wing = Planform(0.8, taper=1.0, elastic_axis=0.35, leading_edge_sweep=sweep)
    assert wing.spar_sweep == pytest.approx(sweep)
    s, L = 0.4, 0.4 / math.cos(sweep)
    cos, sin = math.cos(sweep), math.sin(sweep)
    q, m = 10.0, 0.3
    lifted = solve_swept(wing, fake_loads(q, 0.0, s))
    slope = q * cos * L**3 / (6.0 * EI)
    assert lifted.tip_deflection == pytest.approx(q * cos * L**4 / (8.0 * EI), rel=5e-3)
    assert lifted.tip_twist == pytest.approx(-slope * sin, rel=5e-3, abs=1e-15)
    assert lifted.shape.y_nodes[-1] == pytest.approx(s)
    twisted = solve_swept(wing, fake_loads(0.0, m, s))
    theta = m * cos**2 * L**2 / (2.0 * GJ)
    mu = -m * sin * cos
    assert twisted.beam.tip_twist == pytest.approx(theta, rel=1e-9)
    assert twisted.tip_deflection == pytest.approx(mu * L**3 / (3.0 * EI), rel=5e-3, abs=1e-15)
    expected = theta * cos - mu * L**2 / (2.0 * EI) * sin
    assert twisted.tip_twist == pytest.approx(expected, rel=5e-3)


def test_unswept_spar_at_35_percent_chord_on_a_tapered_wing_couples_bending_into_twist():
    """The OpenAeroStruct case of issue 18: unswept leading edge, spar at 35 % chord of the
    tapered wing, so the spar is swept forward and bending washes the tip in (nose up)."""
    wing = Planform(0.8, elastic_axis=0.35, leading_edge_sweep=0.0)
    assert wing.spar_sweep < 0.0
    solution = solve_swept(wing, fake_loads(10.0, 0.0, 0.4))
    assert solution.tip_twist > 0.0  # forward-swept spar: bending up raises the incidence
