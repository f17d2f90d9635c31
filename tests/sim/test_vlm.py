"""Steady vortex lattice against independent references (see docs/physics.md, "Validation")."""

import numpy as np
import pytest
from aerolang.sim.camber import moment_coefficient_quarter_chord, zero_lift_angle
from aerolang.sim.loads import ElasticShape
from aerolang.sim.mesh import LatticeSettings
from aerolang.sim.planform import Planform
from aerolang.sim.vlm import SteadyVLM

RHO, V = 1.225, 12.0
ONE_DEG = np.radians(1.0)


def lifting_line_slope(aspect_ratio: float, n_terms: int = 60) -> float:
    """Prandtl's lifting-line lift slope of a flat rectangular wing (a0 = 2 pi), from the monoplane
    equation solved by collocation on the half span (Glauert's method)."""
    theta = np.pi * (np.arange(1, n_terms + 1) - 0.5) / (2 * n_terms)
    n = 2 * np.arange(n_terms) + 1
    mu = 2.0 * np.pi / (4.0 * aspect_ratio)
    matrix = np.sin(np.outer(theta, n)) * (mu * n[None, :] + np.sin(theta)[:, None])
    a = np.linalg.solve(matrix, mu * np.sin(theta))
    return np.pi * aspect_ratio * a[0]


def slope(solver: SteadyVLM) -> float:
    return (solver.solve(V, ONE_DEG, RHO).CL - solver.solve(V, 0.0, RHO).CL) / np.sin(ONE_DEG)


@pytest.mark.parametrize(
    "aspect_ratio, tolerance", [(10.0, 0.05), (20.0, 0.025), (50.0, 0.01), (1000.0, 0.001)]
)
def test_rectangular_lift_slope_approaches_lifting_line_theory(aspect_ratio, tolerance):
    # Lifting-line theory is the large-aspect-ratio limit of lifting-surface theory; the lattice
    # lies below it by an amount that vanishes as the aspect ratio grows (the tips, about one chord
    # wide, are where lifting-line theory fails).
    wing = Planform(span=0.1 * aspect_ratio, root_chord=0.1, taper=1.0, elastic_axis=0.25)
    vlm = slope(SteadyVLM(wing, 0.0, LatticeSettings(n_span=60, n_chord=2)))
    reference = lifting_line_slope(aspect_ratio)
    assert vlm < reference
    assert vlm == pytest.approx(reference, rel=tolerance)


def test_elliptic_wing_has_span_efficiency_one_and_constant_section_lift():
    wing = Planform(span=1.0, root_chord=0.2, kind="elliptic", elastic_axis=0.25)
    loads = SteadyVLM(wing, 0.0, LatticeSettings(n_span=40, n_chord=4)).solve(
        V, np.radians(4.0), RHO
    )
    efficiency = loads.CL**2 / (np.pi * wing.aspect_ratio * loads.CDi)
    assert efficiency == pytest.approx(1.0, abs=0.005)
    # Lifting-line theory: constant section lift and induced angle CL / (pi AR). The lifting
    # surface departs from it within about a chord of the tips, so compare the inboard half-span.
    inboard = loads.y < 0.25
    assert np.allclose(loads.cl_local[inboard], loads.CL, rtol=0.02)
    assert np.allclose(
        loads.alpha_induced[inboard], loads.CL / (np.pi * wing.aspect_ratio), rtol=0.04
    )


def test_circular_wing_lift_slope_matches_the_exact_lifting_surface_value():
    # Kinner (1937), confirmed by Jordan (1973): the flat circular wing has CL_alpha = 1.790 per rad.
    wing = Planform(span=1.0, root_chord=1.0, kind="elliptic", elastic_axis=0.5)
    assert slope(SteadyVLM(wing, 0.0, LatticeSettings(n_span=40, n_chord=8))) == pytest.approx(
        1.790, rel=0.003
    )


def test_elliptic_lift_slope_is_close_to_helmbold():
    # Helmbold's low-aspect-ratio lifting-line formula is an approximation, about 1-3 % above
    # lifting-surface results at these aspect ratios (2 % above Kinner's exact circular-wing value).
    wing = Planform(span=1.0, root_chord=0.2, kind="elliptic", elastic_axis=0.25)
    ar = wing.aspect_ratio
    helmbold = 2.0 * np.pi * ar / (2.0 + np.sqrt(ar * ar + 4.0))
    vlm = slope(SteadyVLM(wing, 0.0, LatticeSettings(n_span=40, n_chord=4)))
    assert 0.96 * helmbold < vlm < helmbold


def test_case_study_wing_converges_when_the_mesh_doubles():
    wing = Planform(0.8)
    coarse = SteadyVLM(wing, 0.18, LatticeSettings(n_span=20, n_chord=4)).solve(
        V, np.radians(6.0), RHO
    )
    fine = SteadyVLM(wing, 0.18, LatticeSettings(n_span=40, n_chord=8)).solve(
        V, np.radians(6.0), RHO
    )
    assert coarse.CL == pytest.approx(fine.CL, rel=0.005)
    assert coarse.CDi == pytest.approx(fine.CDi, rel=0.01)


def test_half_wing_with_image_equals_the_full_wing_and_the_full_wing_is_symmetric():
    wing = Planform(0.9)
    half = SteadyVLM(wing, 0.2, LatticeSettings(n_span=20, n_chord=4)).solve(
        V, np.radians(5.0), RHO
    )
    full_solver = SteadyVLM(wing, 0.2, LatticeSettings(n_span=20, n_chord=4, symmetric=False))
    full = full_solver.solve(V, np.radians(5.0), RHO)
    assert half.CL == pytest.approx(full.CL, rel=1e-10)
    assert half.CDi == pytest.approx(full.CDi, rel=1e-9)
    assert np.allclose(half.lift_per_span, full.lift_per_span, rtol=1e-9)
    gamma = full_solver.system().gamma_x
    assert np.allclose(gamma, gamma[:, ::-1], rtol=1e-10)


@pytest.mark.parametrize(
    "wing, tolerance",
    [
        (Planform(1.0, root_chord=0.2, taper=1.0, elastic_axis=0.25), 0.006),
        (Planform(0.8), 0.012),
    ],
)
def test_trefftz_and_near_field_induced_drag_agree(wing, tolerance):
    loads = SteadyVLM(wing, 0.18, LatticeSettings(n_span=20, n_chord=4)).solve(
        V, np.radians(5.0), RHO
    )
    assert loads.CDi_near_field == pytest.approx(loads.CDi, rel=tolerance)
    assert np.sum(
        loads.lift_per_span * loads.alpha_induced * loads.strip_width
    ) * 2 == pytest.approx(loads.induced_drag, rel=1e-12)


def test_trim_finds_the_angle_of_attack_for_the_required_lift():
    solver = SteadyVLM(Planform(0.871), 0.193)
    weight = 12.3
    trimmed = solver.trim(V, RHO, weight)
    assert trimmed.lift == pytest.approx(weight, rel=1e-12)
    again = solver.solve(V, trimmed.alpha, RHO)
    assert again.lift == pytest.approx(weight, rel=1e-12)
    assert trimmed.CL == pytest.approx(2 * weight / (RHO * V * V * 0.871 * 0.2), rel=1e-12)


def test_trim_beyond_the_angle_range_is_a_clear_error():
    with pytest.raises(ValueError, match="angle of attack beyond"):
        SteadyVLM(Planform(0.7), 0.12).trim(3.0, RHO, 12.3)


def test_two_dimensional_limit_recovers_thin_aerofoil_camber_and_moment():
    wing = Planform(span=100.0, root_chord=0.1, taper=1.0, elastic_axis=0.35)
    solver = SteadyVLM(wing, 0.18, LatticeSettings(n_span=40, n_chord=16))
    loads = solver.solve(V, 0.0, RHO)
    root = 0
    assert loads.cl_local[root] / (2 * np.pi) == pytest.approx(-zero_lift_angle(0.18), rel=0.02)
    q_c = 0.5 * RHO * V * V * wing.root_chord
    # about the elastic axis: quarter-chord moment plus lift times the arm (0.35 - 0.25) c
    expected = (
        moment_coefficient_quarter_chord(0.18) * q_c * wing.root_chord
        + loads.lift_per_span[root] * 0.10 * wing.root_chord
    )
    assert loads.moment_per_span[root] == pytest.approx(expected, rel=0.02)


def test_uniform_twist_acts_as_incidence_and_uniform_heave_changes_nothing():
    wing = Planform(0.8)
    solver = SteadyVLM(wing, 0.18)
    twist = ElasticShape(y_nodes=[0.0, 0.4], w=[0.0, 0.0], phi=[np.radians(2.0)] * 2)
    heave = ElasticShape(y_nodes=[0.0, 0.4], w=[0.03, 0.03], phi=[0.0, 0.0])
    base = solver.solve(V, np.radians(3.0), RHO)
    assert solver.solve(V, np.radians(3.0), RHO, heave).CL == pytest.approx(base.CL, rel=1e-12)
    assert solver.solve(V, np.radians(1.0), RHO, twist).CL == pytest.approx(base.CL, rel=0.01)


def test_tip_washout_from_bending_free_twist_lowers_lift_at_the_tip():
    wing = Planform(0.8)
    solver = SteadyVLM(wing, 0.18)
    y = np.linspace(0.0, 0.4, 11)
    washout = ElasticShape(y_nodes=y, w=0.05 * (y / 0.4) ** 2, phi=-np.radians(3.0) * y / 0.4)
    rigid = solver.solve(V, np.radians(4.0), RHO)
    flexed = solver.solve(V, np.radians(4.0), RHO, washout)
    assert flexed.CL < rigid.CL
    assert np.all(flexed.cl_local < rigid.cl_local)
    # the twist-induced loading sheds trailing vorticity of the same sense as lift inboard, so even
    # the untwisted root loses lift; the loss grows outboard
    loss = rigid.cl_local - flexed.cl_local
    assert loss[loss.size // 2] > 1.5 * loss[0]


@pytest.mark.parametrize(
    "V_, alpha, rho, name",
    [
        (0.0, 0.0, RHO, "airspeed V"),
        (V, 1.0, RHO, "angle of attack"),
        (V, 0.0, -1.0, "air density"),
    ],
)
def test_bad_flow_conditions_are_rejected(V_, alpha, rho, name):
    with pytest.raises(ValueError, match=name):
        SteadyVLM(Planform(0.8), 0.18).solve(V_, alpha, rho)


def test_linearised_elastic_geometry_matches_the_exact_lattice_for_small_deflections():
    # Tip deflection 5 % of the semi-span and 2 deg of tip twist, beyond the case study's range.
    y = np.linspace(0.0, 0.4, 21)
    shape = ElasticShape(
        y, 0.02 * (y / 0.4) ** 2 * (3 - y / 0.4), np.radians(2.0) * y / 0.4 * (2 - y / 0.4)
    )
    wing = Planform(0.8)
    exact = SteadyVLM(wing, 0.18).trim(V, RHO, 12.3, shape)
    linear = SteadyVLM(wing, 0.18, LatticeSettings(elastic_geometry="linearised")).trim(
        V, RHO, 12.3, shape
    )
    assert np.degrees(linear.alpha) == pytest.approx(np.degrees(exact.alpha), abs=0.1)
    scale = np.max(exact.lift_per_span)
    assert np.allclose(linear.lift_per_span, exact.lift_per_span, atol=1e-3 * scale)
    assert np.allclose(
        linear.moment_per_span, exact.moment_per_span, atol=1e-3 * scale * wing.root_chord
    )
    assert linear.CDi == pytest.approx(exact.CDi, rel=0.01)


def test_linearised_geometry_reuses_the_rigid_factorisation():
    solver = SteadyVLM(Planform(0.8), 0.18, LatticeSettings(elastic_geometry="linearised"))
    shape = ElasticShape([0.0, 0.4], [0.0, 0.01], [0.0, 0.01])
    assert solver.system(shape).factors is solver.system(None).factors


@pytest.mark.parametrize("mirror", [False, True])
def test_compiled_kernels_match_the_numpy_reference(mirror):
    from aerolang.sim import aero_ckernel, biot_savart

    rng = np.random.default_rng(7)
    points, rings, gamma = (
        rng.normal(size=(30, 3)),
        rng.normal(size=(4, 6, 3)),
        rng.normal(size=(3, 5)),
    )
    steady = np.array([1.0, 0.0, 0.0])
    for steady_direction in (None, steady):
        assert np.allclose(
            aero_ckernel.ring_lattice_velocity(points, rings, 0.01, mirror, steady_direction),
            biot_savart.ring_lattice_velocity(points, rings, 0.01, mirror, steady_direction),
            rtol=1e-12,
            atol=1e-12,
        )
    assert np.allclose(
        aero_ckernel.ring_field(points, rings, gamma, 0.01, mirror),
        biot_savart.ring_field(points, rings, gamma, 0.01, mirror),
        rtol=1e-12,
        atol=1e-12,
    )


def test_panel_normals_lose_camber_lift_on_coarse_chordwise_meshes():
    # Why the default normals follow the exact camber slope: the panel-diagonal normals of the
    # peers converge to the same camber lift only as the chordwise mesh is refined.
    def camber_lift(n_chord, normals):
        settings = LatticeSettings(20, n_chord, normals=normals)
        return SteadyVLM(Planform(0.8), 0.18, settings).solve(V, 0.0, RHO).CL

    converged = camber_lift(32, "camber_slope")
    assert camber_lift(4, "camber_slope") == pytest.approx(converged, rel=0.01)
    assert camber_lift(4, "panel") < 0.85 * converged
    # first-order convergence of the panel normals: the error halves as the mesh doubles
    error_16, error_32 = (converged - camber_lift(n, "panel") for n in (16, 32))
    assert 0.0 < error_32 < 0.6 * error_16


def test_dense_lu_solves_with_pivoting_and_reports_a_singular_matrix():
    from aerolang.sim.aero_linalg import lu_factor, lu_solve

    rng = np.random.default_rng(3)
    matrix = rng.normal(size=(40, 40))
    matrix[[0, 1]] = matrix[[1, 0]]
    matrix[0, 0] = 0.0  # needs a row exchange at the first column
    rhs = rng.normal(size=(40, 2))
    factors = lu_factor(matrix)
    assert np.allclose(lu_solve(factors, rhs), np.linalg.solve(matrix, rhs), rtol=1e-10, atol=1e-12)
    assert np.allclose(
        lu_solve(factors, rhs[:, 0]), np.linalg.solve(matrix, rhs[:, 0]), rtol=1e-10, atol=1e-12
    )
    with pytest.raises(ArithmeticError, match="singular"):
        lu_factor(np.zeros((3, 3)))


@pytest.mark.parametrize("legs", ["planar", "freestream"])
@pytest.mark.parametrize("forces", ["freestream", "local"])
def test_every_wake_model_and_force_rule_trims_to_the_required_lift(legs, forces):
    settings = LatticeSettings(wake_legs=legs, forces=forces)
    solver = SteadyVLM(Planform(0.87), 0.196, settings)
    loads = solver.trim(12.0, 1.225, 12.26)
    assert loads.lift == pytest.approx(12.26, rel=1e-9)
    again = solver.solve(12.0, loads.alpha, 1.225)
    assert again.lift == pytest.approx(12.26, rel=1e-9)


def test_local_velocity_lift_is_the_freestream_lift_less_the_tilted_induced_force():
    """Kutta-Joukowski with the local velocity on a flat wing with a planar wake: the downwash
    turns each bound force back by the induced angle, so in wind axes the lift loses the body-x
    force times sin(alpha), D_near tan(alpha) to first order."""
    alpha = np.radians(10.0)
    planar = SteadyVLM(Planform(0.8), 0.0, LatticeSettings()).solve(12.0, alpha, 1.225)
    local = SteadyVLM(Planform(0.8), 0.0, LatticeSettings(forces="local")).solve(12.0, alpha, 1.225)
    assert local.CL - planar.CL == pytest.approx(-planar.CDi_near_field * np.tan(alpha), rel=0.02)
    assert local.CDi == planar.CDi  # the Trefftz drag does not depend on the force rule


def test_freestream_aligned_legs_differ_from_planar_legs_at_second_order_in_alpha():
    differences = []
    for degrees in (2.5, 5.0, 10.0):
        alpha = np.radians(degrees)
        cl = [
            SteadyVLM(Planform(0.8), 0.0, LatticeSettings(wake_legs=legs)).solve(12, alpha, 1.2).CL
            for legs in ("planar", "freestream")
        ]
        differences.append(cl[1] / cl[0] - 1.0)
    ratios = np.array(differences[1:]) / np.array(differences[:-1])
    assert np.all((ratios > 3.5) & (ratios < 4.5)), differences  # relative change ~ alpha^2
    assert 0.0 < differences[-1] < 0.01


def test_near_field_drag_does_not_drift_with_the_spanwise_mesh():
    """The core scales with the panel: at 640 x 1 a fixed 1e-4 m core put the near-field CDi
    3.4 % above its value on coarse meshes; with the scaled core the ratio to Trefftz holds."""
    ratios = []
    for n_span in (20, 640):
        settings = LatticeSettings(n_span, 1, span_spacing="uniform")
        loads = SteadyVLM(Planform(0.8), 0.18, settings).solve(12.0, np.radians(5.0), 1.225)
        ratios.append(loads.CDi_near_field / loads.CDi)
    assert ratios[1] == pytest.approx(ratios[0], rel=5e-4)
