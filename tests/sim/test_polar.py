"""The section profile-drag polar: its table, its interpolation and its consistency with sim/camber.py."""

import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
from aerolang.sim import camber, xfoil_polar
from aerolang.sim.loads import AeroLoads
from aerolang.sim.polar import naca2412_polar, wing_profile_drag

# An independent XFOIL 6.99 run of NACA 2412 from XFOIL's own NACA generator (not this project's
# coordinates), Re = 1.6e5, Ncrit = 9: alpha 2..6 deg -> (cl, cd).
XFOIL_NACA2412_RE160K = [
    (0.5165, 0.01129),
    (0.6117, 0.01187),
    (0.7068, 0.01265),
    (0.8010, 0.01352),
    (0.8922, 0.01452),
]
ETA_NACA2412 = 0.02 / camber.THICKNESS_RATIO  # 2 % camber on a 12 % section


def test_table_covers_the_flight_envelope():
    polar = naca2412_polar()
    assert polar.cd.shape == (polar.log_reynolds.size, polar.eta.size, polar.cl.size)
    assert np.all(np.isfinite(polar.cd)) and np.all(polar.cd > 0.004) and np.all(polar.cd < 0.2)
    reynolds = np.exp(polar.log_reynolds)
    # V 11-13 m/s on chords 0.15-0.25 m at nu = 1.46e-5 m^2/s, camber 0.12-0.24, cl up to 1.1.
    assert reynolds[0] <= 11.0 * 0.15 / 1.46e-5 and reynolds[-1] >= 13.0 * 0.25 / 1.46e-5
    assert polar.eta[0] <= 0.12 and polar.eta[-1] >= 0.24
    assert polar.cl[0] <= 0.0 and polar.cl[-1] >= 1.1


def test_interpolated_naca2412_matches_an_independent_xfoil_run():
    polar = naca2412_polar()
    cl, cd = np.array(XFOIL_NACA2412_RE160K).T
    ours = polar.drag_coefficient(cl, ETA_NACA2412, np.full(cl.size, 1.6e5))
    assert np.allclose(ours, cd, rtol=0.05), ours / cd - 1.0


def test_lookup_reproduces_grid_points_and_clamps_outside():
    polar = naca2412_polar()
    i, j, k = 2, 3, 20
    value = polar.drag_coefficient(
        np.array([polar.cl[k]]), polar.eta[j], np.exp(polar.log_reynolds[i])
    )
    assert value[0] == pytest.approx(polar.cd[i, j, k], rel=1e-12)
    beyond = polar.drag_coefficient(np.array([5.0]), 0.5, 1e7)
    assert beyond[0] == pytest.approx(polar.cd[-1, -1, -1], rel=1e-12)
    assert not polar.in_range(np.array([5.0]), 0.18, np.array([1.6e5]))[0]
    assert polar.in_range(np.array([0.8]), 0.18, np.array([1.6e5]))[0]


def test_low_reynolds_physics_drag_falls_with_reynolds_number():
    """Laminar-bubble regime: at cruise cl the section drag drops steadily from Re 0.8e5 to 3e5."""
    polar = naca2412_polar()
    reynolds = np.exp(polar.log_reynolds)
    for eta in (0.12, 0.18, 0.24):
        cd = polar.drag_coefficient(np.full(reynolds.size, 0.8), eta, reynolds)
        assert np.all(np.diff(cd) < 0.0), (eta, cd)


def test_section_coordinates_follow_the_camber_mapping():
    """The analysed section is sim/camber.py's: mean line height m = 0.12 eta at 40 % chord, 12 % thick."""
    for eta in (0.12, 0.24):
        xz = xfoil_polar.section_coordinates(eta)
        leading = np.argmin(xz[:, 0])
        upper, lower = xz[: leading + 1][::-1], xz[leading:]
        x = np.linspace(0.05, 0.95, 19)
        z_upper = np.interp(x, upper[:, 0], upper[:, 1])
        z_lower = np.interp(x, lower[:, 0], lower[:, 1])
        mean_line = 0.5 * (z_upper + z_lower)
        assert np.allclose(mean_line, camber.camber_line(eta, x), atol=2e-3)
        assert np.max(z_upper - z_lower) == pytest.approx(camber.THICKNESS_RATIO, rel=0.02)


def _uniform_loads(cl: float, chord: float, V: float, rho: float = 1.225, n: int = 8) -> AeroLoads:
    width = np.full(n, 0.05)
    y = (np.arange(n) + 0.5) * 0.05
    zeros = np.zeros(n)
    q = 0.5 * rho * V * V
    return AeroLoads(
        CL=cl,
        CDi=0.0,
        lift=0.0,
        induced_drag=0.0,
        area=2 * n * 0.05 * chord,
        alpha=0.0,
        V=V,
        rho=rho,
        y=y,
        strip_width=width,
        chord=np.full(n, chord),
        lift_per_span=np.full(n, q * chord * cl),
        moment_per_span=zeros,
        cl_local=np.full(n, cl),
        alpha_induced=zeros,
        circulation=zeros,
        elastic_axis=0.3,
        drag_method="trefftz",
        CDi_near_field=0.0,
    )


def test_wing_profile_drag_is_q_s_cd_for_a_uniform_wing():
    loads = _uniform_loads(cl=0.7, chord=0.2, V=12.0)
    mu = 1.789e-5
    reynolds = loads.rho * 12.0 * 0.2 / mu
    cd = naca2412_polar().drag_coefficient(np.array([0.7]), 0.18, reynolds)[0]
    expected = 0.5 * loads.rho * 144.0 * loads.area * cd
    assert wing_profile_drag(loads, 0.18, mu) == pytest.approx(expected, rel=1e-12)


@pytest.mark.skipif(
    shutil.which("xfoil") is None or shutil.which("gcc") is None,
    reason="XFOIL (Debian package xfoil) is needed to regenerate the table",
)
def test_table_row_is_reproducible_with_xfoil():
    polar = naca2412_polar()
    with tempfile.TemporaryDirectory() as tmp:
        workdir = Path(tmp)
        row = xfoil_polar.polar_on_grid(workdir, xfoil_polar._fpe_shim(workdir), 0.18, 1.6e5)
    i = int(np.argmin(np.abs(np.exp(polar.log_reynolds) - 1.6e5)))
    j = int(np.argmin(np.abs(polar.eta - 0.18)))
    valid = np.isfinite(row)
    assert np.allclose(row[valid], polar.cd[i, j][valid], rtol=1e-4)
