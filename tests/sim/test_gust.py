"""Gust fields and the lattice's gust response against Kussner's function."""

import numpy as np
import pytest
from aerolang.sim.gust import (
    DrydenTurbulence,
    GustSample,
    OneMinusCosineGust,
    SharpEdgedGust,
    kussner,
)
from aerolang.sim.mesh import LatticeSettings
from aerolang.sim.planform import Planform
from aerolang.sim.uvlm import FreeWakeUVLM, WakeSettings
from aerolang.sim.vlm import SteadyVLM


def test_one_minus_cosine_shape():
    gust = OneMinusCosineGust(amplitude=2.0, gradient_distance=5.0, start=10.0)
    x = np.array([0.0, 10.0, 12.5, 15.0, 17.5, 20.0, 25.0])
    assert np.allclose(gust.vertical(x), [0.0, 0.0, 1.0, 2.0, 1.0, 0.0, 0.0])


def test_dryden_realisation_has_the_spectrum_it_was_drawn_from():
    """Variance sigma^2 and the Dryden autocorrelation R(xi) = sigma^2 (1 - xi / 2L) e^(-xi / L)."""
    sigma, length = 1.5, 20.0
    field = DrydenTurbulence(sigma, length, seed=3, extent=4000.0 * length, spacing=0.5)
    x = np.arange(0.0, field.extent, field.grid_step)
    w = field.vertical(x)
    assert np.mean(w) == pytest.approx(0.0, abs=0.02 * sigma)
    assert np.std(w) == pytest.approx(sigma, rel=0.03)
    for lag in (0.5 * length, length, 2.0 * length):
        shift = round(lag / field.grid_step)
        correlation = np.mean(w * np.roll(w, -shift)) / sigma**2
        expected = (1.0 - lag / (2.0 * length)) * np.exp(-lag / length)
        assert correlation == pytest.approx(expected, abs=0.03), lag
    again = DrydenTurbulence(sigma, length, seed=3, extent=4000.0 * length, spacing=0.5)
    assert np.array_equal(again.vertical(x[:100]), w[:100])  # seeded: reproducible
    other = DrydenTurbulence(sigma, length, seed=4, extent=4000.0 * length, spacing=0.5)
    assert not np.allclose(other.vertical(x[:100]), w[:100])


def test_gust_sample_reaches_aft_points_later():
    sample = GustSample(SharpEdgedGust(1.0, start=0.0), distance=0.1)
    points = np.array([[0.05, 0.0, 0.0], [0.15, 0.0, 0.0]])
    velocity = sample.velocity(points, 0.0)
    assert np.allclose(velocity, [[0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])


def sharp_edged_gust_root_cl(n_chord: int) -> tuple[np.ndarray, np.ndarray]:
    """An AR 40 rectangular flat wing at zero incidence, prescribed flat wake, V dt = panel chord,
    flies into a sharp-edged gust U = 0.02 V; the root strip's lift over its steady value at
    alpha = U / V, against the travel s (semichords) since the front met the leading edge."""
    chord, speed, amplitude = 0.2, 10.0, 0.2
    wing = Planform(40 * chord, root_chord=chord, taper=1.0)
    settings = LatticeSettings(40, n_chord, span_spacing="uniform")
    dt = chord / (n_chord * speed)
    steps = 4 * n_chord  # eight semichords
    model = FreeWakeUVLM(wing, 0.0, settings, WakeSettings(max_rows=steps + 1, free=False))
    steady = SteadyVLM(wing, 0.0, settings).solve(speed, np.arctan(amplitude / speed), 1.225)
    gust = SharpEdgedGust(amplitude, start=0.0)
    ratio = [
        model.step(dt, speed, 0.0, 1.225, gust=GustSample(gust, speed * k * dt)).lift_per_span[0]
        for k in range(steps)
    ]
    s = 2.0 * speed * dt * np.arange(steps) / chord
    return s, np.array(ratio) / steady.lift_per_span[0]


def test_sharp_edged_gust_response_converges_to_kussner_in_the_2d_limit():
    """The quasi-steady lattice would jump to the full lift when the front arrives; the unsteady
    lattice builds it up as Kussner's function does: at one semichord 0.44-0.45 of the steady lift
    (Kussner 0.38), at four 0.73-0.75 (0.69). The front's passage over the chord (s < 2) is resolved
    by n_chord steps, so the error there falls with refinement (+0.21 at s = 2 with 4 panels, +0.13
    with 8); after it the residual, +0.04, is mostly the finite aspect ratio."""
    errors = {}
    for n_chord in (4, 8):
        s, ratio = sharp_edged_gust_root_cl(n_chord)
        assert ratio[0] == pytest.approx(0.0, abs=1e-12)  # nothing before the front arrives
        errors[n_chord] = {
            at: ratio[int(np.argmin(np.abs(s - at)))] - kussner(at) for at in (1.0, 2.0, 4.0, 6.0)
        }
        assert 0.3 < ratio[int(np.argmin(np.abs(s - 1.0)))] < 0.5
    for at in (1.0, 2.0, 4.0, 6.0):
        assert 0.0 < errors[8][at] < errors[4][at], at
    assert errors[8][4.0] < 0.04 and errors[8][6.0] < 0.035


def test_kussner_peak_ratio_of_a_1_cosine_gust_tends_to_quasi_steady_for_long_gusts():
    """The 2-D reference of the free-wake study: the peak of the Kussner convolution over the
    gust's own peak, rising with the gradient distance towards 1 (quasi-steady)."""
    from aerolang.sim.free_wake_study import kussner_peak_ratio

    ratios = [kussner_peak_ratio(h, 0.2) for h in (0.25, 0.5, 1.0, 2.5, 20.0)]
    assert np.all(np.diff(ratios) > 0.0)
    assert 0.4 < ratios[0] < 0.6 and ratios[-1] > 0.98
