"""Planform, camber mapping and lattice geometry."""

import numpy as np
import pytest
from aerolang.sim.camber import (
    camber_line,
    camber_slope,
    max_camber,
    moment_coefficient_quarter_chord,
    zero_lift_angle,
)
from aerolang.sim.loads import ElasticShape
from aerolang.sim.mesh import (
    LatticeSettings,
    build_lattice,
    spanwise_collocation_fraction,
    spanwise_stations,
)
from aerolang.sim.planform import Planform


def test_case_study_planform_keeps_mean_chord_under_span_morphing():
    for span in (0.7, 0.871, 1.0):
        wing = Planform(span)
        assert wing.mean_chord == pytest.approx(0.2)
        assert wing.area == pytest.approx(0.2 * span)
        assert wing.chord(0.0) == pytest.approx(0.25)
        assert wing.chord(span / 2) == pytest.approx(0.15)
        assert wing.chord(-span / 4) == pytest.approx(0.20)


def test_elastic_axis_is_straight_and_at_its_chord_fraction():
    wing = Planform(0.8, elastic_axis=0.35)
    y = np.linspace(0.0, 0.4, 7)
    axis = wing.leading_edge_x(y) + 0.35 * wing.chord(y)
    assert np.allclose(axis, wing.spar_x(0.0))
    assert np.allclose(wing.spar_x(y), axis)
    assert wing.spar_sweep == 0.0 and wing.spar_length == pytest.approx(0.4)


def test_leading_edge_sweep_and_spar_position_are_independent():
    # An unswept leading edge with the spar at 35 % chord of a tapered wing: the spar line is
    # straight and swept forward by atan(0.35 (c_tip - c_root) / s).
    wing = Planform(0.8, elastic_axis=0.35, leading_edge_sweep=0.0)
    y = np.linspace(0.0, 0.4, 9)
    assert np.allclose(wing.leading_edge_x(y), 0.0)
    assert np.allclose(wing.spar_x(y), 0.35 * wing.chord(y))
    sweep = np.arctan(0.35 * (0.15 - 0.25) / 0.4)
    assert wing.spar_sweep == pytest.approx(sweep)
    assert wing.spar_length == pytest.approx(0.4 / np.cos(sweep))
    # the same spar chord fraction under a 20 deg leading edge
    swept = Planform(0.8, elastic_axis=0.35, leading_edge_sweep=np.radians(20.0))
    assert np.allclose(swept.leading_edge_x(-y), y * np.tan(np.radians(20.0)))
    assert swept.spar_sweep == pytest.approx(np.arctan(np.tan(np.radians(20.0)) - 0.0875))
    # the lattice's elastic axis follows the spar line
    lattice = build_lattice(wing, 0.18, LatticeSettings())
    assert np.allclose(lattice.elastic_axis[:, 0], wing.spar_x(lattice.elastic_axis[:, 1]))
    assert np.allclose(lattice.corners[0, :, 0], 0.0)


def test_mean_aerodynamic_chord_matches_its_integral():
    wing = Planform(0.8)
    y = np.linspace(0.0, 0.4, 20001)
    c = wing.chord(y)
    integral = np.sum(0.5 * (c[1:] ** 2 + c[:-1] ** 2) * np.diff(y))
    assert wing.mean_aerodynamic_chord == pytest.approx(2.0 * integral / wing.area, rel=1e-6)


@pytest.mark.parametrize(
    "field, kwargs",
    [
        ("span", {"span": -0.8}),
        ("taper", {"span": 0.8, "taper": 1.5}),
        ("elastic_axis", {"span": 0.8, "elastic_axis": 1.2}),
        ("kind", {"span": 0.8, "kind": "delta"}),
        ("leading_edge_sweep", {"span": 0.8, "leading_edge_sweep": 1.2}),
        ("leading_edge_sweep", {"span": 0.8, "kind": "elliptic", "leading_edge_sweep": 0.0}),
    ],
)
def test_bad_planform_is_rejected_naming_the_field(field, kwargs):
    with pytest.raises(ValueError, match=f"planform.{field}"):
        Planform(**kwargs)


def test_naca_2412_thin_aerofoil_figures():
    # NACA 2412: thin-aerofoil zero-lift angle -2.08 deg and cm_c/4 = -0.053 (Abbott & von Doenhoff
    # section 4.3 formulas; the measured values are -2.1 deg and -0.05).
    eta_2412 = 0.02 / 0.12
    assert np.degrees(zero_lift_angle(eta_2412)) == pytest.approx(-2.077, abs=2e-3)
    assert moment_coefficient_quarter_chord(eta_2412) == pytest.approx(-0.0531, abs=2e-4)


def test_camber_line_shape_and_slope_are_consistent():
    x = np.linspace(0.0, 1.0, 2001)
    z = camber_line(0.18, x)
    assert z.max() == pytest.approx(max_camber(0.18)) and x[np.argmax(z)] == pytest.approx(0.4)
    assert z[0] == z[-1] == 0.0
    numeric = np.gradient(z, x)
    assert np.allclose(numeric[5:-5], camber_slope(0.18, x)[5:-5], atol=2e-4)


def test_camber_beyond_thin_aerofoil_range_is_rejected():
    with pytest.raises(ValueError, match="camber eta"):
        max_camber(1.0)


def test_half_wing_stations_are_the_starboard_half_of_the_full_ones():
    half = spanwise_stations(0.4, LatticeSettings(n_span=20))
    full = spanwise_stations(0.4, LatticeSettings(n_span=20, symmetric=False))
    assert np.allclose(half, full[10:])
    assert np.allclose(full, -full[::-1])


def test_lattice_points_lie_on_the_camber_surface():
    wing = Planform(0.8)
    lattice = build_lattice(wing, 0.18, LatticeSettings(n_span=8, n_chord=6))
    corners = lattice.corners
    chord = wing.chord(corners[..., 1])
    xc = (corners[..., 0] - wing.leading_edge_x(corners[..., 1])) / chord
    assert np.allclose(corners[..., 2], chord * camber_line(0.18, xc), atol=1e-12)
    assert np.all(lattice.normals[..., 2] > 0.99)


def test_elastic_twist_rotates_sections_about_the_elastic_axis():
    wing = Planform(0.8)
    settings = LatticeSettings(n_span=8, n_chord=4)
    twist = np.radians(3.0)
    shape = ElasticShape(y_nodes=[0.0, 0.4], w=[0.0, 0.02], phi=[0.0, twist])
    rigid = build_lattice(wing, 0.0, settings)
    bent = build_lattice(wing, 0.0, settings, shape)
    tip = rigid.strip_y.size - 1
    # flat plate: leading edge at the tip rises by (x_ea - x_le) sin(phi) plus the deflection
    arm = wing.elastic_axis * wing.chord(0.4)
    assert bent.corners[0, tip, 2] == pytest.approx(0.02 + arm * np.sin(twist))
    assert bent.corners[-1, tip, 2] == pytest.approx(0.02 - (wing.chord(0.4) - arm) * np.sin(twist))
    assert np.allclose(bent.corners[:, 0], rigid.corners[:, 0])
    assert np.allclose(bent.corners[..., 1], rigid.corners[..., 1])


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"y_nodes": [0.0, 0.2, 0.4], "w": [0.0, 0.1], "phi": [0.0, 0.0, 0.0]}, "one value per"),
        ({"y_nodes": [0.1, 0.2], "w": [0.0, 0.0], "phi": [0.0, 0.0]}, "start at the root"),
        ({"y_nodes": [0.0, 0.2], "w": [0.0, np.nan], "phi": [0.0, 0.0]}, "elastic.w"),
    ],
)
def test_bad_elastic_shape_is_rejected(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ElasticShape(**kwargs)


def test_elastic_shape_must_span_the_wing():
    shape = ElasticShape(y_nodes=[0.0, 0.3], w=[0.0, 0.01], phi=[0.0, 0.0])
    with pytest.raises(ValueError, match="semi-span"):
        build_lattice(Planform(0.8), 0.18, LatticeSettings(), shape)


@pytest.mark.parametrize(
    "field, kwargs",
    [
        ("n_span", {"n_span": 7}),
        ("n_chord", {"n_chord": 0}),
        ("span_spacing", {"span_spacing": "sine"}),
        ("core_size", {"core_size": -1.0}),
        ("core_size", {"core_size": 0.0}),
        ("core_size", {"core_size": float("nan")}),
        ("wake_legs", {"wake_legs": "curved"}),
        ("forces", {"forces": "bernoulli"}),
    ],
)
def test_bad_lattice_settings_are_rejected(field, kwargs):
    with pytest.raises(ValueError, match=f"lattice.{field}"):
        LatticeSettings(**kwargs)


def test_cosine_spacings_cluster_at_the_tips_only_or_at_tips_and_root():
    tips = spanwise_stations(1.0, LatticeSettings(n_span=20))
    both = spanwise_stations(1.0, LatticeSettings(n_span=20, span_spacing="cosine_tips_root"))
    k = np.arange(11) / 10
    assert np.allclose(tips, np.sin(0.5 * np.pi * k))  # full-span cosine: sine per half wing
    assert np.allclose(both, 0.5 * (1.0 - np.cos(np.pi * k)))  # cosine per half wing
    width_tips, width_both = np.diff(tips), np.diff(both)
    assert width_tips[0] == width_tips.max() and width_tips[-1] == width_tips.min()
    assert width_both[0] == pytest.approx(width_both[-1]) and width_both[0] < width_both[5] / 5
    # the full wing is the mirror of the half wing, control points too
    full = LatticeSettings(n_span=20, span_spacing="cosine_tips_root", symmetric=False)
    stations = spanwise_stations(1.0, full)
    assert np.allclose(stations[10:], both) and np.allclose(stations[:11], -both[::-1])
    fraction = spanwise_collocation_fraction(full)
    assert np.allclose(fraction[10:], 1.0 - fraction[:10][::-1])


def test_core_radius_scales_with_the_smallest_panel():
    for n_span, spacing in ((20, "cosine"), (640, "uniform"), (640, "cosine")):
        settings = LatticeSettings(n_span=n_span, n_chord=1, span_spacing=spacing)
        lattice = build_lattice(Planform(0.8), 0.18, settings)
        smallest = np.min(np.diff(lattice.strip_y))
        assert lattice.core_radius == pytest.approx(0.01 * smallest)
