"""Generated Python driven as a user would: construct, write INPUTs, step, read OUTPUTs
(default mode: F32 computed in binary64)."""

import math
from pathlib import Path

import pytest
from aerolang.backends.python.runtime import PoolIndexError

I32_MIN, I32_MAX = -(2**31), 2**31 - 1


# --- PI loops -----------------------------------------------------------------------------------


def test_pitch_pi_loop_against_hand_computed_values(build):
    pitch = build("pitch")
    loop = pitch.pitch_loop
    assert (loop.KP, loop.KI, loop.RATE_MAX) == (2.5, 0.5, 1.0)  # INSTANCE override and defaults
    loop.pitch_ref, loop.pitch = 0.1, 0.0
    expected = [  # integral += 0.1 rad * 0.01 s; rate = 2.5 * 0.1 + 0.5 * integral
        (0.001, 0.2505),
        (0.002, 0.251),
        (0.003, 0.2515),
    ]
    for integral, rate in expected:
        loop.step()
        assert loop.integral == pytest.approx(integral, rel=1e-12)
        assert loop.rate_cmd == pytest.approx(rate, rel=1e-12)
    loop.pitch_ref = 1.0  # 2.5 * 1.0 saturates at RATE_MAX
    loop.step_control()
    assert loop.rate_cmd == 1.0
    loop.pitch_ref = -3.0
    loop.step()
    assert loop.rate_cmd == -1.0
    assert pitch.G0 == 9.80665


def test_pitch_constructor_takes_params_by_keyword_only(build):
    pitch = build("pitch")
    controller = pitch.PitchPI(KI=0.0, RATE_MAX=10.0)
    assert controller.KP == 2.0
    controller.pitch_ref = 0.5
    controller.step()
    assert controller.rate_cmd == 1.0 and controller.integral == pytest.approx(0.005, rel=1e-12)
    with pytest.raises(TypeError):
        pitch.PitchPI(2.5)
    with pytest.raises(TypeError, match="KD"):
        pitch.PitchPI(KD=1.0)
    with pytest.raises(
        AttributeError
    ):  # __slots__: a misspelt INPUT is an error, not a new attribute
        controller.pich = 0.1


def test_multirate_attitude_loop(build):
    attitude = build("multirate").Attitude(K_ANGLE=5.0)
    attitude.angle_ref, attitude.angle, attitude.rate = 10.0, 4.0, 0.0  # deg, deg, rad/s
    attitude.step()  # tick 0: inner (rate_ref still 0), then outer
    rate_ref = 5.0 * (6.0 * math.pi / 180)
    assert attitude.torque == 0.0 and attitude.rate_ref == pytest.approx(rate_ref, rel=1e-12)
    attitude.step()  # tick 1: inner only
    assert attitude.torque == pytest.approx(0.02 * rate_ref, rel=1e-12)
    attitude.rate = 100.0
    attitude.step()
    assert attitude.torque == -0.5  # clamped at -TORQUE_MAX
    assert attitude.ticks == 3


# --- rate groups --------------------------------------------------------------------------------


def test_rate_groups_10_20_50_ms_over_many_ticks(build):
    sched = build("rates").Scheduler()
    for tick in range(1000):
        sched.step()
        expected = int("1" + "2" * (tick % 2 == 0) + "3" * (tick % 5 == 0))
        assert sched.order == expected, tick  # increasing period: fast, medium, slow
        assert 0 <= sched._tick < 10  # the counter wraps at lcm(1, 2, 5)
    assert (sched.fast_runs, sched.medium_runs, sched.slow_runs) == (1000, 500, 200)
    assert sched.clock == pytest.approx(10.0, rel=1e-12)


def test_loops_can_be_stepped_one_by_one_and_a_component_without_loops_steps_idle(build):
    rates = build("rates")
    sched = rates.Scheduler()
    sched.step_slow()
    sched.step_slow()
    assert (sched.slow_runs, sched.fast_runs, sched._tick) == (2, 0, 0)
    idle = rates.Idle()
    idle.step()
    assert idle.untouched is True
    assert rates.scheduler.fast_runs == 0  # module-level INSTANCE


# --- conversions --------------------------------------------------------------------------------


def test_conversions_between_scaled_units(build):
    conv = build("unit_conversions").Converter()
    conv.altitude, conv.airspeed, conv.heading = 1000.0, 100.0, 180.0
    conv.shaft, conv.kick, conv.pressure, conv.altitude32 = 60.0, 1.0, 1.0, 1000.0
    conv.step()
    exact = {
        "altitude_m": 304.8,
        "airspeed_ms": 100 * 1852 / 3600,
        "heading_rad": math.pi,
        "shaft_rad_s": 2 * math.pi,
        "kick_ns": 4.4482216152605,
        "pressure_pa": 6894.757293168361,
        "pressure_kpa": 6.894757293168361,
        "altitude32_m": 304.8,
        "same_unit": 1000.0,
    }
    for name, value in exact.items():
        assert getattr(conv, name) == pytest.approx(value, rel=1e-12, abs=0), name


def test_to_is_one_multiplication_or_none(build):
    text = Path(build("unit_conversions").__file__).read_text(encoding="utf-8")
    assert "self.altitude_m = self.altitude * 0.3048" in text
    assert "self.same_unit = self.altitude  # unit_conversions.aero:" in text


# --- integers and division ----------------------------------------------------------------------


@pytest.mark.parametrize(
    "a, b, quotient, remainder",
    [
        (7, 2, 3, 1),
        (-7, 2, -4, 1),
        (7, -2, -4, -1),
        (-7, -2, 3, -1),
        (-1, 3, -1, 2),
        (6, 3, 2, 0),
        (5, 0, 0, 0),
        (I32_MIN, -1, I32_MIN, 0),
        (I32_MIN, 1, I32_MIN, 0),
    ],
)
def test_floor_division_and_modulo(build, a, b, quotient, remainder):
    arith = build("integers").Arith()
    assert arith.floor_div(a, b) == quotient
    assert arith.floor_mod(a, b) == remainder
    assert arith.floor_div(a, b) * b + arith.floor_mod(a, b) == a or b == 0 or a == I32_MIN


def test_modulo_and_division_by_constants(build):
    arith = build("integers").Arith()
    assert [arith.mod_by_3(x) for x in (-7, -3, -1, 0, 1, 7)] == [2, 0, 2, 0, 1, 1]
    assert arith.div_by_minus_1(I32_MIN) == I32_MIN and arith.div_by_minus_1(-5) == 5


def test_i32_arithmetic_wraps_modulo_2_to_the_32(build):
    arith = build("integers").Arith()
    assert arith.add(I32_MAX, 1) == I32_MIN
    assert arith.sub(I32_MIN, 1) == I32_MAX
    assert arith.mul(65536, 65536) == 0
    assert arith.mul(I32_MAX, 2) == -2
    assert arith.negate(I32_MIN) == I32_MIN
    assert arith.magnitude(I32_MIN) == I32_MIN and arith.magnitude(-5) == 5
    assert arith.counter_wraps(I32_MAX - 2, 5) == I32_MIN + 2


@pytest.mark.parametrize(
    "x, expected",
    [
        (2.7, 2),
        (-2.7, -2),
        (-0.5, 0),
        (1e10, I32_MAX),
        (-1e10, I32_MIN),
        (2147483647.5, I32_MAX),
        (-2147483648.9, I32_MIN),
        (math.inf, I32_MAX),
        (-math.inf, I32_MIN),
        (math.nan, 0),
    ],
)
def test_i32_conversion_truncates_saturates_and_maps_nan_to_zero(build, x, expected):
    arith = build("integers").Arith()
    assert arith.to_i32(x) == expected
    assert arith.to_i32_f32(x) == expected


def test_float_division_by_zero_is_ieee(build):
    arith = build("integers").Arith()
    assert arith.divide(1.0, 0.0) == math.inf
    assert arith.divide(-1.0, 0.0) == -math.inf
    assert arith.divide(1.0, -0.0) == -math.inf
    assert math.isnan(arith.divide(0.0, 0.0))
    assert math.isnan(arith.divide(math.nan, 0.0))
    assert arith.divide32(3.0, 0.0) == math.inf
    assert arith.divide(1.0, 4.0) == 0.25 and arith.half(3.0) == 1.5
    assert arith.to_float(-3) == -3.0


# --- functions ----------------------------------------------------------------------------------


def test_functions_outside_their_domain_give_ieee_values_not_exceptions(build):
    m = build("functions").Math()
    assert math.isnan(m.sqrt64(-1.0)) and m.sqrt64(4.0) == 2.0
    assert math.copysign(1.0, m.sqrt64(-0.0)) == -1.0
    assert m.log64(0.0) == -math.inf and math.isnan(m.log64(-1.0))
    assert m.exp64(1000.0) == math.inf and m.exp64(-1000.0) == 0.0
    assert math.isnan(m.asin64(2.0)) and math.isnan(m.acos64(-1.5))
    assert math.isnan(m.sin64(math.inf)) and math.isnan(m.tan64(-math.inf))
    assert m.atan64(math.inf) == pytest.approx(math.pi / 2, rel=1e-15)
    assert math.isnan(m.sqrt32(-4.0)) and math.isnan(m.sin32(math.inf))


def test_floor_abs_min_max_clamp(build):
    m = build("functions").Math()
    assert m.floor64(-0.5) == -1.0 and m.floor64(2.5) == 2.0
    assert math.copysign(1.0, m.floor64(-0.0)) == -1.0
    assert m.floor64(math.inf) == math.inf and math.isnan(m.floor64(math.nan))
    assert m.abs64(-0.0) == 0.0 and math.copysign(1.0, m.abs64(-0.0)) == 1.0
    # min(a, b) = b < a ? b : a, max(a, b) = b > a ? b : a
    assert math.isnan(m.smaller(math.nan, 1.0)) and m.smaller(1.0, math.nan) == 1.0
    assert math.isnan(m.larger(math.nan, 1.0)) and m.larger(1.0, math.nan) == 1.0
    assert m.limit(5.0, 0.0, 1.0) == 1.0 and m.limit(-5.0, 0.0, 1.0) == 0.0
    assert math.isnan(m.limit(math.nan, 0.0, 1.0))
    assert m.nan_check(math.nan) and not m.nan_check(math.inf)
    assert m.finite_check(1.0) and not m.finite_check(math.inf) and not m.finite_check(math.nan)
    assert m.cube_root(27.0) == pytest.approx(3.0, rel=1e-14)
    assert m.norm_squared(1.0, 2.0) == 9.0


# --- pools --------------------------------------------------------------------------------------


def test_pool_index_errors_name_the_pool_and_the_source_line(build):
    history = build("pools").History()
    history.put(3, 1.5)
    assert history.at(3) == 1.5 and list(history.buffer) == [0.0, 0.0, 0.0, 1.5]
    with pytest.raises(
        PoolIndexError,
        match=r"pools.aero:16: index 4 is outside POOL "
        r"'History.buffer' \(valid indices 0..3, length 4\)",
    ):
        history.at(4)
    with pytest.raises(
        PoolIndexError, match=r"pools.aero:16: index -1 is outside POOL 'History.buffer'"
    ):
        history.at(-1)  # never counts from the end
    with pytest.raises(PoolIndexError, match=r"pools.aero:20: index -2 "):
        history.put(-2, 0.0)
    assert list(history.buffer) == [0.0, 0.0, 0.0, 1.5]  # nothing was written
    history.probe = 7
    with pytest.raises(
        PoolIndexError, match=r"pools.aero:31: index 7 is outside POOL 'History.buffer'"
    ):
        history.step()


def test_pool_from_the_environment_and_pool_params(build):
    pools = build("pools")
    history = pools.History(weights=[1.0, 0.0, 0.0, 0.0])
    for x in (1.0, 2.0, 3.0, 4.0, 5.0):  # a ring of 4: 5.0 overwrites 1.0 at index 0
        history.sample = x
        history.step()
    assert history.mean == 5.0 and history.head == 1 and len(history.buffer) == 4
    assert list(pools.History().weights) == [0.25] * 4
    with pytest.raises(PoolIndexError, match="History.buffer"):
        history.buffer[4] = 1.0
    with pytest.raises(PoolIndexError, match="index -1"):
        history.buffer[-1]
    with pytest.raises(ValueError, match="History.weights' holds 4 elements, but 2 values"):
        pools.History(weights=[1.0, 2.0])
    history.log.extend([1.0, 2.0])
    history.step()
    assert history.logged == 2


def test_embedded_pool_ring_buffer(build):
    ring = build("pools").Ring()
    for k in range(20):
        ring.sample = float(k)
        ring.step()
    assert ring.next_ == 4 and ring.oldest == 12.0  # `next` is a Python built-in: next_


# --- names --------------------------------------------------------------------------------------


def test_python_keywords_builtins_and_generator_names(build):
    kw = build("keywords")
    obj = kw.lambda_(print_=2)  # COMPONENT lambda, PARAM print
    assert (obj.class_, obj.self_, obj.Pool_) == (1.5, 0.25, 3)
    obj.step_ = 4.0  # INPUT step: step() stays the scheduler
    for _ in range(4):
        obj.step()
    assert obj.return_ == 4.0 * 1.5 + 2.0  # def(step, f32) = None * class + _t3
    assert obj.step_fast_ == 4 * 7  # OUTPUT step_fast beside the method step_fast()
    assert obj._tick_ == 8 and obj._tick == 0  # STATE _tick beside the scheduler's counter
    assert obj.u__slots__ == 2 and obj.l_ == 6
    assert kw.f32_ == 2.0 and kw.wrap_i32_ == 7  # CONSTs named like runtime helpers
    assert kw.True_.class_ == 3.0 and kw.True_.print_ == 1  # INSTANCE True
    holder = kw.Holder()
    holder.step()
    assert holder.lambda_.step_ == 2.0 and holder.seen == 0.25


def test_required_param_is_a_clear_type_error(build):
    kw = build("keywords")
    with pytest.raises(TypeError, match="print_"):
        kw.lambda_()


# --- evaluation order ---------------------------------------------------------------------------


def test_short_circuit_and_call_order(build):
    flow = build("logic").Flow()
    assert flow.classify(-5.0) == -1 and flow.calls == 0  # the ELIF condition never ran
    assert flow.classify(5.0) == 1 and flow.calls == 1
    assert flow.classify(0.5) == 0 and flow.calls == 2  # positive but not > 1; (1.5)^2 >= 0.5
    assert flow.classify(-0.6) == 2 and flow.calls == 3
    assert flow.either(True, 1.0) and flow.calls == 3
    assert flow.either(False, 1.0) and flow.calls == 4
    assert flow.count_down(5) == 3 and flow.calls == 7
    assert [flow.flag_test(True), flow.flag_test(False)] == [1, 2]


def test_fields_are_read_when_the_ir_reads_them(build):
    """`total + bump()`: the IR reads `total` at the addition, after the call (as the C backend)."""
    flow = build("logic").Flow()
    assert flow.read_then_bump() == 11.0 and flow.total == 1.0
    assert flow.bump_then_read() == 12.0 and flow.total == 2.0
    flow.x = 3.0
    flow.step()
    assert (flow.result, flow.picked, flow.total) == (1, 13.0, 3.0)


def test_conditions_that_need_statements_first(build):
    flow = build("logic").Flow()
    assert flow.square_branch(200.0) == 0 and flow.calls == 0
    assert flow.square_branch(1.5) == 1 and flow.calls == 0  # (0.5)^2 < 1: bump() not called
    assert flow.square_branch(5.0) == 3 and flow.calls == 1 and flow.total == 1.0  # 1 + 10 <= 12.5
    assert (
        flow.square_branch(5.0) == 3 and flow.total == 2.0
    )  # 2 + 10: total is read after the call
    assert flow.square_branch(5.0) == 2 and flow.total == 3.0  # 3 + 10 > 12.5
    assert flow.square_while(4) == 3 and flow.square_while(1) == 0
    flow.total = 0.0
    assert flow.bump_until(14.0) == 3 and flow.total == 4.0  # 11, 12, 13 < 14; 14 stops
    assert flow.guarded(True, 2.0) and not flow.guarded(True, 0.5) and not flow.guarded(False, 9.0)


def test_a_parent_reads_and_calls_into_a_sub_instance_pool(build):
    reader = build("pools").Reader()
    reader.which = 2
    reader.step()
    assert reader.seen == 2.25 and list(reader.history.buffer) == [0.0, 0.0, 2.0, 0.0]
    reader.which = 4
    with pytest.raises(
        PoolIndexError, match=r"pools.aero:20: index 4 is outside POOL 'History.buffer'"
    ):
        reader.step()


def test_a_comparison_of_comparisons_is_not_a_python_chain(build):
    flow = build("logic").Flow()
    assert flow.same_side(1.0, 2.0) and flow.same_side(-1.0, -2.0) and not flow.same_side(-1.0, 2.0)
    assert (
        flow.flag_differs(0.5, False)
        and not flow.flag_differs(0.5, True)
        and flow.flag_differs(2.0, True)
    )


def test_a_proc_call_whose_result_is_discarded_still_runs(build):
    flow = build("logic").Flow()
    assert (
        flow.discard_then_branch(1.0) == 5 and flow.total == 3.0
    )  # bump, bump, 2 x positive, bump
    assert flow.discard_then_branch(-1.0) == 9 and flow.total == 5.0


def test_a_parameter_named_like_a_let_elsewhere_still_wraps(build):
    arith = build("integers").Arith()
    assert arith.next_of(I32_MAX) == I32_MIN and arith.small() == 4
