"""Free-wake unsteady lattice: steady limit, impulsive start, time-step convergence, gusts of
airspeed (see docs/physics.md, "Validation")."""

import numpy as np
import pytest
from aerolang.sim.loads import ElasticShape
from aerolang.sim.mesh import LatticeSettings
from aerolang.sim.planform import Planform
from aerolang.sim.uvlm import FreeWakeUVLM, WakeSettings
from aerolang.sim.vlm import SteadyVLM

RHO, V, ALPHA = 1.225, 12.0, np.radians(5.0)
WING = Planform(0.8)


def run(model: FreeWakeUVLM, dt: float, duration: float, V_=V, alpha=ALPHA):
    return [model.step(dt, V_, alpha, RHO) for _ in range(round(duration / dt))]


@pytest.fixture(scope="module")
def impulsive_start():
    model = FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=30))
    return model, run(model, 0.02, 1.2)


def test_long_time_limit_matches_the_steady_lattice(impulsive_start):
    _, history = impulsive_start
    steady = SteadyVLM(WING, 0.18).solve(V, ALPHA, RHO)
    final = history[-1]
    assert final.CL == pytest.approx(steady.CL, rel=0.02)
    assert final.CDi == pytest.approx(steady.CDi, rel=0.02)
    assert np.allclose(
        final.lift_per_span, steady.lift_per_span, rtol=0.03, atol=0.01 * steady.lift_per_span[0]
    )


def test_impulsive_start_rises_monotonically_toward_the_steady_lift(impulsive_start):
    _, history = impulsive_start
    steady = SteadyVLM(WING, 0.18).solve(V, ALPHA, RHO).CL
    cl = np.array([loads.CL for loads in history])
    t = 0.02 * np.arange(1, cl.size + 1)
    # The first step carries the impulsive added-mass term (rho dGamma/dt A n from Gamma = 0), an
    # impulse of one step; from one chord of travel on, the circulatory lift grows without overshoot.
    after = t > WING.mean_chord / V
    assert np.all(np.diff(cl[after]) >= -1e-9)
    assert np.all(cl[after] <= steady * 1.002)
    # Wagner-like start: the first circulatory lift is well below the steady value (2-D Wagner
    # starts at half; a finite wing, with less to lose to its own wake, higher).
    assert 0.5 * steady < cl[after][0] < 0.95 * steady


def test_results_converge_as_the_time_step_shrinks():
    lift_at = {}
    for dt in (0.04, 0.02, 0.01):
        model = FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=round(0.6 / dt)))
        lift_at[dt] = run(model, dt, 0.24)[-1].CL
    coarse, medium = abs(lift_at[0.04] - lift_at[0.01]), abs(lift_at[0.02] - lift_at[0.01])
    assert medium < 0.6 * coarse
    assert medium < 0.01 * lift_at[0.01]


def test_airspeed_step_gives_a_lagged_lift_response():
    model = FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=30))
    before = run(model, 0.02, 1.0)[-1]
    after = run(model, 0.02, 0.8, V_=14.0)
    steady = SteadyVLM(WING, 0.18).solve(14.0, ALPHA, RHO)
    cl = np.array([loads.CL for loads in after])
    # The shed wake still carries the old circulation: CL drops below its steady value at the
    # step and recovers monotonically (Wagner), the lift itself rising toward (14/12)^2 of before.
    assert cl[0] < 0.97 * steady.CL
    assert np.all(np.diff(cl) >= -1e-9)
    assert cl[-1] == pytest.approx(steady.CL, rel=0.01)
    assert after[-1].lift == pytest.approx(before.lift * (14.0 / 12.0) ** 2, rel=0.01)


def test_half_wing_with_image_equals_the_full_wing():
    half = run(FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=10)), 0.02, 0.2)[-1]
    full = run(
        FreeWakeUVLM(WING, 0.18, LatticeSettings(symmetric=False), WakeSettings(max_rows=10)),
        0.02,
        0.2,
    )[-1]
    assert half.CL == pytest.approx(full.CL, rel=1e-8)
    assert np.allclose(half.lift_per_span, full.lift_per_span, rtol=1e-7)


def test_free_and_prescribed_wakes_agree_in_steady_flight():
    free = run(FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=30)), 0.02, 1.0)[-1]
    rigid = run(FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=30, free=False)), 0.02, 1.0)[-1]
    assert free.CL == pytest.approx(rigid.CL, rel=0.005)


def test_trim_step_holds_the_required_lift():
    model = FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=20))
    for _ in range(20):
        loads = model.trim_step(0.02, V, RHO, 12.3)
        assert loads.lift == pytest.approx(12.3, rel=1e-8)
    steady_alpha = SteadyVLM(WING, 0.18).trim(V, RHO, 12.3).alpha
    assert np.degrees(loads.alpha) == pytest.approx(np.degrees(steady_alpha), abs=0.2)


def test_trials_hold_the_wake_and_one_is_committed():
    """Trial steps on two shapes see the same shed wake; committing one advances the model once."""
    model = FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=20))
    for _ in range(5):
        model.trim_step(0.02, V, RHO, 12.3)
    rows, time = model.wake_rows, model.time
    y = np.linspace(0.0, 0.4, 9)
    flat, twisted = (
        ElasticShape(y, np.zeros(9), np.zeros(9)),
        ElasticShape(y, np.zeros(9), np.radians(2.0) * y / 0.4),
    )
    first = model.trim_trial(0.02, V, RHO, 12.3, flat)
    other = model.trim_trial(0.02, V, RHO, 12.3, twisted)
    assert (model.wake_rows, model.time) == (rows, time)
    assert other.alpha < first.alpha  # the washed-in tips carry lift at a lower angle of attack
    again = model.trim_trial(0.02, V, RHO, 12.3, flat)
    assert again.alpha == first.alpha and np.array_equal(again.gamma, first.gamma)
    model.commit(first)
    assert model.wake_rows == rows + 1 and model.time == pytest.approx(time + 0.02)
    with pytest.raises(ValueError, match="committed once"):
        model.commit(other)


def test_reset_restarts_from_an_impulsive_start_and_elastic_twist_raises_lift():
    model = FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=10))
    first = model.step(0.02, V, ALPHA, RHO)
    run(model, 0.02, 0.2)
    model.reset()
    assert model.wake_rows == 0
    assert model.step(0.02, V, ALPHA, RHO).CL == pytest.approx(first.CL, rel=1e-12)
    model.reset()
    twisted = model.step(
        0.02, V, ALPHA, RHO, ElasticShape([0.0, 0.4], [0.0, 0.0], [0.0, np.radians(2.0)])
    )
    assert twisted.CL > first.CL


@pytest.mark.parametrize(
    "kwargs, name", [({"max_rows": 0}, "wake.max_rows"), ({"core_radius": 0.0}, "wake.core_radius")]
)
def test_bad_wake_settings_are_rejected(kwargs, name):
    with pytest.raises(ValueError, match=name):
        WakeSettings(**kwargs)


def test_bad_time_step_is_rejected():
    with pytest.raises(ValueError, match="time step dt"):
        FreeWakeUVLM(WING, 0.18).step(0.0, V, ALPHA, RHO)


def test_linearised_elastic_geometry_matches_the_exact_one_in_the_free_wake():
    y = np.linspace(0.0, 0.4, 11)
    shape = ElasticShape(y, 0.02 * (y / 0.4) ** 2, np.radians(1.5) * y / 0.4)
    results = []
    for geometry in ("exact", "linearised"):
        model = FreeWakeUVLM(
            WING, 0.18, LatticeSettings(elastic_geometry=geometry), WakeSettings(max_rows=20)
        )
        for _ in range(30):
            loads = model.step(0.02, V, ALPHA, RHO, shape)
        results.append(loads)
    # first order in the deflection (5 % of the semi-span here): half a percent of lift
    assert results[1].CL == pytest.approx(results[0].CL, rel=0.01)


def test_span_morphing_keeps_the_wake_and_settles_on_the_new_steady_lift():
    model = FreeWakeUVLM(WING, 0.18, wake=WakeSettings(max_rows=30))
    run(model, 0.02, 0.8)
    wider = Planform(0.9)
    model.set_shape(wider, 0.2)
    assert model.wake_rows == 30
    final = run(model, 0.02, 1.0)[-1]
    assert final.CL == pytest.approx(SteadyVLM(wider, 0.2).solve(V, ALPHA, RHO).CL, rel=0.02)


def wagner(s):
    """Jones's approximation of Wagner's function; s is the travel in semichords."""
    return 1.0 - 0.165 * np.exp(-0.0455 * s) - 0.335 * np.exp(-0.3 * s)


def impulsive_start_root_cl(n_chord: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Impulsive start of an AR 40 rectangular wing with a prescribed flat wake, V dt = panel
    chord: the root strip's cl over its steady value, split into the bound-edge (Kutta-Joukowski)
    part and the unsteady rho dGamma/dt part, against the travel in semichords."""
    chord, speed, alpha = 0.2, 10.0, np.radians(2.0)
    wing = Planform(40 * chord, root_chord=chord, taper=1.0)
    settings = LatticeSettings(40, n_chord, span_spacing="uniform")
    dt, steps = chord / (n_chord * speed), 2 * n_chord
    model = FreeWakeUVLM(wing, 0.0, settings, WakeSettings(max_rows=steps + 1, free=False))
    steady = SteadyVLM(wing, 0.0, settings).solve(speed, alpha, 1.225).lift_per_span[0]
    total, bound = [], []
    for _ in range(steps):
        loads = model.step(dt, speed, alpha, 1.225)
        total.append(loads.lift_per_span[0] / steady)
        unsteady = loads.unsteady_lift_per_span[0] / steady
        bound.append(total[-1] - unsteady)
    s = 2.0 * speed * dt * np.arange(1, steps + 1) / chord
    return s, np.array(total), np.array(bound)


def test_impulsive_start_converges_to_wagner_in_the_2d_limit():
    """Issue 18: the peer's curve equals our unsteady term at step k plus our bound-edge term at
    step k-1. Both pairings are first-order approximations of the same limit: refining the
    chordwise mesh (and dt with it) brings ours down onto Wagner's function, the peer's up, and
    the gap between them (the bound-edge term's change over one step) halves with each
    refinement. At equal resolution the peer's pairing is the closer (see docs/physics.md)."""
    errors, gaps = [], []
    for n_chord in (4, 8):
        s, total, bound = impulsive_start_root_cl(n_chord)
        unsteady = total - bound
        lagged = np.concatenate([[0.0], bound[:-1]]) + unsteady
        at = int(np.argmin(np.abs(s - 2.0)))  # two semichords (one chord) travelled
        errors.append((total[at] - wagner(s[at]), lagged[at] - wagner(s[at])))
        gaps.append(total[at] - lagged[at])
        assert total[0] > 1.0  # the first step carries the added-mass impulse of the start
        assert np.all(np.diff(total[1:]) > -1e-3)  # then a Wagner-like rise, no dip
    ours, peers = np.array(errors).T
    assert 0.0 < ours[1] < ours[0] < 0.06  # ours above Wagner and converging onto it
    assert abs(peers[1]) < 0.01 and abs(peers[0]) < 0.02
    assert 0.4 < gaps[1] / gaps[0] < 0.8  # first order in dt
