"""The cantilever beam against analytic solutions and independent numerical integration."""

import numpy as np
import pytest
from aerolang.sim.beam import CantileverBeam, TubeSpar, hat_values
from aerolang.sim.scenario import StructureConfig
from scipy.integrate import quad

LENGTH = 0.45  # m, a semi-span of the case-study wing
EI = 17.2  # N m^2
GJ = 1.37  # N m^2


def test_uniform_load_tip_deflection_matches_q_l4_over_8_ei():
    q = 14.0  # N/m
    beam = CantileverBeam.create(LENGTH, 32, EI, GJ)
    response = beam.solve(np.full(beam.y.size, q), np.zeros(beam.y.size))
    w, slope = response.deflection, response.slope
    assert w[-1] == pytest.approx(q * LENGTH**4 / (8.0 * EI), rel=5e-3)
    assert slope[-1] == pytest.approx(q * LENGTH**3 / (6.0 * EI), rel=5e-3)
    # The whole curve: w(y) = q y^2 (6 L^2 - 4 L y + y^2) / (24 EI).
    y = beam.y
    exact = q * y**2 * (6 * LENGTH**2 - 4 * LENGTH * y + y**2) / (24.0 * EI)
    assert np.max(np.abs(w - exact)) < 5e-3 * exact[-1]


def test_uniform_torque_tip_twist_matches_m_l2_over_2_gj():
    m = 0.2  # N m/m
    beam = CantileverBeam.create(LENGTH, 32, EI, GJ)
    response = beam.solve(np.zeros(beam.y.size), np.full(beam.y.size, m))
    phi = response.twist
    assert np.all(response.deflection == 0.0)  # torsion does not leak into bending
    assert phi[-1] == pytest.approx(m * LENGTH**2 / (2.0 * GJ), rel=5e-3)
    assert phi[0] == 0.0


def test_bending_is_second_order_accurate():
    q = 10.0
    exact = q * LENGTH**4 / (8.0 * EI)
    errors = []
    for n in (8, 16, 32, 64):
        beam = CantileverBeam.create(LENGTH, n, EI, GJ)
        errors.append(abs(beam.solve(np.full(n + 1, q), np.zeros(n + 1)).tip_deflection - exact))
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(orders - 2.0) < 0.1), orders


def _elliptic(y):
    return 20.0 * np.sqrt(np.maximum(1.0 - (y / LENGTH) ** 2, 0.0))


def _tapered_ei(y):
    return EI * (1.0 - 0.5 * y / LENGTH)


def work_equivalent(beam: CantileverBeam, load) -> np.ndarray:
    """F_i = integral of load * N_i over the hat function's support (quadrature)."""
    y, forces = beam.y, np.zeros(beam.y.size)
    for i in range(y.size):
        lo, hi = y[max(i - 1, 0)], y[min(i + 1, y.size - 1)]
        forces[i] = quad(lambda t, i=i: load(t) * hat_values(y, np.array([t]))[0, i], lo, hi)[0]
    return forces


N_DEFAULT = StructureConfig().n_elements


def test_nonuniform_load_and_stiffness_against_numerical_integration():
    """Elliptic load on a spar whose EI halves towards the tip vs double quadrature of M / EI, at
    the simulator's default element count, with the work-equivalent nodal loads the coupling uses
    (sampling the load at the nodes instead is 0.70 % off at the tip: its slope is infinite
    there)."""
    n = N_DEFAULT
    beam = CantileverBeam.create(LENGTH, n, _tapered_ei(np.linspace(0, LENGTH, n + 1)), GJ)
    w = beam.solve_forces(work_equivalent(beam, _elliptic), np.zeros(n + 1)).deflection

    def moment(s):  # bending moment at s from the load outboard of it
        return quad(lambda t: _elliptic(t) * (t - s), s, LENGTH)[0]

    def deflection(y):  # w(y) = integral_0^y M(s) (y - s) / EI(s) ds
        return quad(lambda s: moment(s) * (y - s) / _tapered_ei(s), 0.0, y, limit=200)[0]

    for station in (n // 4, n // 2, 3 * n // 4, n):
        reference = deflection(beam.y[station])
        assert w[station] == pytest.approx(reference, rel=5e-3), station


def test_nonuniform_torque_against_numerical_integration():
    """Linearly varying torque on a tapered GJ: phi(y) = integral_0^y T(s) / GJ(s) ds."""

    def torque(y):
        return 0.3 * (1.0 - y / LENGTH) + 0.05

    def gj(y):
        return GJ * (1.0 - 0.4 * y / LENGTH)

    n = N_DEFAULT
    beam = CantileverBeam.create(LENGTH, n, EI, gj(np.linspace(0, LENGTH, n + 1)))
    phi = beam.solve_forces(np.zeros(beam.y.size), work_equivalent(beam, torque)).twist

    def carried(s):
        return quad(torque, s, LENGTH)[0]

    for station in (n // 4, n // 2, n):
        reference = quad(lambda s: carried(s) / gj(s), 0.0, beam.y[station])[0]
        assert phi[station] == pytest.approx(reference, rel=5e-3), station


def test_superposition_and_sign_conventions():
    beam = CantileverBeam.create(LENGTH, 24, EI, GJ)
    q1, q2 = np.linspace(1, 2, 25), np.full(25, -0.5)
    combined = beam.solve(q1 + q2, q1 - q2)
    separate = [beam.solve(q1, q1), beam.solve(q2, -q2)]
    assert np.allclose(
        combined.deflection, separate[0].deflection + separate[1].deflection, rtol=1e-12
    )
    assert np.allclose(combined.twist, separate[0].twist + separate[1].twist, rtol=1e-12)
    assert beam.solve(np.ones(25), np.ones(25)).tip_deflection > 0.0  # upward load bends up
    assert beam.solve(np.ones(25), np.ones(25)).tip_twist > 0.0  # nose-up torque twists nose up


def test_with_length_equals_reassembly():
    unit = CantileverBeam.create(1.0, 20, EI, GJ)
    direct = CantileverBeam.create(0.37, 20, EI, GJ)
    scaled = unit.with_length(0.37)
    load = np.linspace(3.0, 0.0, 21)
    a, b = scaled.solve(load, 0.5 * load), direct.solve(load, 0.5 * load)
    assert np.allclose(a.deflection, b.deflection, rtol=1e-12)
    assert np.allclose(a.twist, b.twist, rtol=1e-12)


def test_tube_spar_section_properties():
    spar = TubeSpar()
    second_moment = np.pi * (0.008**4 - 0.006**4) / 64.0
    assert spar.second_moment == pytest.approx(second_moment)
    assert spar.bending_stiffness == pytest.approx(125e9 * second_moment)
    assert spar.torsional_stiffness == pytest.approx(5e9 * 2 * second_moment)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (
            {"length": 0.0, "n_elements": 10, "bending_stiffness": 1.0, "torsional_stiffness": 1.0},
            "length",
        ),
        (
            {"length": 1.0, "n_elements": 2, "bending_stiffness": 1.0, "torsional_stiffness": 1.0},
            "elements",
        ),
        (
            {
                "length": 1.0,
                "n_elements": 10,
                "bending_stiffness": -1.0,
                "torsional_stiffness": 1.0,
            },
            "EI",
        ),
        (
            {
                "length": 1.0,
                "n_elements": 10,
                "bending_stiffness": 1.0,
                "torsional_stiffness": np.nan,
            },
            "GJ",
        ),
    ],
)
def test_bad_beam_parameters_are_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        CantileverBeam.create(**kwargs)
