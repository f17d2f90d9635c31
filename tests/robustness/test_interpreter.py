"""The reference interpreter on hand-written programs whose results are worked out by hand (or
step by step with numpy.float32, an implementation independent of the interpreter's rounding)."""

import math
from pathlib import Path

import numpy as np
import pytest
from aerolang.ir import portable_math
from aerolang.ir.interpreter import Interpreter, InterpreterError

from aerolang.compiler import compile_source

ROOT = Path(__file__).resolve().parents[2]
f32 = np.float32


def load(text: str) -> Interpreter:
    result = compile_source(text.encode(), "test.aero")
    assert result.ok, [d.message for d in result.diagnostics.items]
    return Interpreter(result.module)


def component(body: str, name: str = "C", embedded: bool = False):
    it = load(f"{'@EMBEDDED' if embedded else ''}\nMODULE t\nCOMPONENT {name}\n{body}\nEND\n")
    return it, it.instantiate(name)


def test_pitch_example_matches_binary32_by_hand():
    it = Interpreter(
        compile_source((ROOT / "examples/pitch.aero").read_bytes(), "pitch.aero").module
    )
    p = it.module_instances()["pitch_loop"]
    assert p.fields["KP"] == 2.5  # the INSTANCE override
    it.write(p, "pitch_ref", 0.1)
    it.write(p, "pitch", 0.02)
    kp, ki, dt = f32(2.5), f32(0.5), f32(0.01)
    integral = f32(0)
    for _ in range(5):
        it.step(p)
        err = f32(0.1) - f32(0.02)
        integral = f32(integral + f32(err * dt))
        rate = f32(kp * err) + f32(ki * integral)
        assert p.fields["integral"] == float(integral)
        assert p.fields["rate_cmd"] == float(min(max(rate, -1.0), 1.0))
    assert p.fields["integral"] == float(np.float32(integral))


def test_pitch_example_saturates():
    it = Interpreter(
        compile_source((ROOT / "examples/pitch.aero").read_bytes(), "pitch.aero").module
    )
    p = it.instantiate("PitchPI")
    it.write(p, "pitch_ref", 1.0)
    it.step(p)
    assert p.fields["rate_cmd"] == 1.0  # 2.0 * 1 rad clamped to RATE_MAX
    it.write(p, "pitch_ref", -3.0)
    it.step(p)
    assert p.fields["rate_cmd"] == -1.0


def test_f32_rounds_after_every_operation_and_f64_does_not():
    it, c = component("""
  OUTPUT a: F32 = 0
  OUTPUT b: F64 = 0
  OUTPUT tenth: F32 = 0
  LOOP l PERIOD 1[s]
    a = 16777216.0 + 1.0
    b = 16777216.0 + 1.0
    LET x: F32 = 0.1
    tenth = x + 0.2
  END""")
    it.step(c)
    assert c.fields["a"] == 16777216.0
    assert c.fields["b"] == 16777217.0
    assert c.fields["tenth"] == float(f32(f32(0.1) + f32(0.2)))
    assert c.fields["tenth"] != 0.1 + 0.2


def test_i32_wraps_and_divides_by_floor():
    it, c = component("""
  INPUT x: I32
  INPUT y: I32
  OUTPUT s: I32 = 0
  OUTPUT p: I32 = 0
  OUTPUT q: I32 = 0
  OUTPUT r: I32 = 0
  OUTPUT n: I32 = 0
  OUTPUT a: I32 = 0
  LOOP l PERIOD 1[s]
    s = x + y
    p = x * y
    q = x / y
    r = x % y
    n = -x
    a = abs(x)
  END""")
    cases = [
        # x, y: s, p, q, r, n, a
        (2147483647, 1, (-2147483648, 2147483647, 2147483647, 0, -2147483647, 2147483647)),
        (-7, 2, (-5, -14, -4, 1, 7, 7)),
        (7, -2, (5, -14, -4, -1, -7, 7)),
        (-7, -2, (-9, 14, 3, -1, 7, 7)),
        (5, 0, (5, 0, 0, 0, -5, 5)),
        (-2147483648, -1, (2147483647, -2147483648, -2147483648, 0, -2147483648, -2147483648)),
        (65536, 65536, (131072, 0, 1, 0, -65536, 65536)),
    ]
    for x, y, expected in cases:
        it.write(c, "x", x)
        it.write(c, "y", y)
        it.step(c)
        assert tuple(c.fields[k] for k in "spqrna") == expected, (x, y)


def test_float_division_by_zero_is_ieee():
    it, c = component("""
  INPUT x: F64
  INPUT y: F64
  OUTPUT q: F64 = 0
  OUTPUT q32: F32 = 0
  LOOP l PERIOD 1[s]
    q = x / y
    q32 = F32(x) / F32(y)
  END""")
    for x, y, expected in [
        (1.0, 0.0, math.inf),
        (-1.0, 0.0, -math.inf),
        (1.0, -0.0, -math.inf),
        (1e300, 1e-300, math.inf),
    ]:
        it.write(c, "x", x)
        it.write(c, "y", y)
        it.step(c)
        assert c.fields["q"] == expected and c.fields["q32"] == expected
    it.write(c, "x", 0.0)
    it.write(c, "y", 0.0)
    it.step(c)
    assert math.isnan(c.fields["q"]) and math.isnan(c.fields["q32"])
    it.write(c, "x", 1e30)  # finite in binary64, overflows binary32 after the division
    it.write(c, "y", 1e-30)
    it.step(c)
    assert c.fields["q"] == 1e60 and c.fields["q32"] == math.inf


def test_i32_of_float_truncates_saturates_and_maps_nan_to_zero():
    it, c = component("""
  INPUT x: F64
  OUTPUT i: I32 = 7
  LOOP l PERIOD 1[s]
    i = I32(x)
  END""")
    for x, expected in [
        (-2.7, -2),
        (2.7, 2),
        (1e10, 2147483647),
        (-1e10, -2147483648),
        (math.nan, 0),
        (math.inf, 2147483647),
        (-math.inf, -2147483648),
        (-0.5, 0),
        (2147483647.9, 2147483647),
    ]:
        it.write(c, "x", x)
        it.step(c)
        assert c.fields["i"] == expected, x


def test_rate_groups_run_in_period_order_from_tick_zero():
    it, c = component("""
  STATE log: I32 = 0
  STATE ticks: I32 = 0
  LOOP slow PERIOD 30[ms]
    log = log * 10 + 3
  END
  LOOP fast PERIOD 0.01[s]
    log = log * 10 + 1
    ticks = ticks + 1
  END
  LOOP mid PERIOD 20[ms]
    log = log * 10 + 2
  END""")
    assert [lp.every for lp in c.component.loops] == [1, 2, 3]
    it.step(c)
    assert c.fields["log"] == 123  # tick 0: every loop, fastest first
    c.fields["log"] = 0
    for _ in range(5):  # ticks 1..5
        it.step(c)
    # tick 1: 1; 2: 12; 3: 13; 4: 12; 5: 1
    assert c.fields["log"] == int("11213121")
    assert c.fields["ticks"] == 6
    assert c.tick == 0  # the counter wraps at lcm(1, 2, 3) = 6


def test_conversions_multiply_by_the_rounded_factor():
    it, c = component("""
  INPUT d: F32@ft
  INPUT a: F64@deg
  OUTPUT m: F32@m = 0
  OUTPUT km_: F32@km = 0
  OUTPUT r: F64@rad = 0
  LOOP l PERIOD 1[s]
    m = d TO m
    km_ = (d TO m) TO km
    r = a TO rad
  END""")
    it.write(c, "d", 1000.0)
    it.write(c, "a", 90.0)
    it.step(c)
    meters = f32(f32(1000.0) * f32(0.3048))
    assert c.fields["m"] == float(meters)
    assert c.fields["km_"] == float(f32(meters * f32(0.001)))
    assert c.fields["r"] == 90.0 * (math.pi / 180)


def test_short_circuit_skips_the_right_operand():
    it, c = component("""
  INPUT go: BOOL
  STATE calls: I32 = 0
  OUTPUT both: BOOL = FALSE
  OUTPUT either: BOOL = FALSE
  PROC touch() -> BOOL
    calls = calls + 1
    RETURN TRUE
  END
  LOOP l PERIOD 1[s]
    both = go AND touch()
    either = go OR touch()
  END""")
    it.step(c)  # go FALSE: AND skips touch(), OR calls it
    assert (c.fields["calls"], c.fields["both"], c.fields["either"]) == (1, False, True)
    it.write(c, "go", True)
    it.step(c)  # go TRUE: AND calls touch(), OR skips it
    assert (c.fields["calls"], c.fields["both"], c.fields["either"]) == (2, True, True)


def test_if_elif_conditions_run_only_when_reached():
    it, c = component("""
  INPUT x: I32
  STATE probes: I32 = 0
  OUTPUT which: I32 = 0
  PROC probe(v: I32) -> I32
    probes = probes + 1
    RETURN v
  END
  LOOP l PERIOD 1[s]
    IF x > 10
      which = 1
    ELIF probe(x) > 5
      which = 2
    ELSE
      which = 3
    END
  END""")
    for x, which, probes in [(11, 1, 0), (6, 2, 1), (0, 3, 2)]:
        it.write(c, "x", x)
        it.step(c)
        assert (c.fields["which"], c.fields["probes"]) == (which, probes)


def test_pools_for_and_embedded_safe_indices():
    it, c = component(
        """
  STATE buf: POOL<F32@m, 4> = 0.5[m]
  STATE head: I32 = 0
  OUTPUT total: F32@m = 0
  INPUT sample: F32@m
  LOOP l PERIOD 1[ms]
    buf[head % 4] = sample
    head = (head + 1) % 4
    LET acc: F32@m = 0
    total = 0
    FOR i IN 0..len(buf)
      total = total + buf[i]
    END
  END""",
        embedded=True,
    )
    assert c.fields["buf"] == [0.5] * 4
    it.write(c, "sample", 2.0)
    it.step(c)
    assert (
        c.fields["buf"] == [2.0, 0.5, 0.5, 0.5]
        and c.fields["total"] == 3.5
        and c.fields["head"] == 1
    )
    for _ in range(4):
        it.step(c)
    assert c.fields["buf"] == [2.0] * 4 and c.fields["total"] == 8.0 and c.fields["head"] == 1


def test_out_of_range_index_outside_embedded_is_a_run_time_error_naming_pool_and_line():
    it, c = component("""
  STATE buf: POOL<I32, 3>
  INPUT k: I32
  LOOP l PERIOD 1[s]
    buf[k] = 1
  END""")
    it.write(c, "k", 2)
    it.step(c)
    assert c.fields["buf"] == [0, 0, 1]
    it.write(c, "k", 3)
    with pytest.raises(
        InterpreterError, match=r"line 8: index 3 is out of range for POOL 'buf' \(3 elements\)"
    ):
        it.step(c)
    it.write(c, "k", -1)  # never a Python negative index
    with pytest.raises(InterpreterError):
        it.step(c)


def test_sub_instances_generic_procs_and_while():
    it = load("""
MODULE t
COMPONENT Filter
  PARAM GAIN: F64 = 0.5
  INPUT u: F64@m
  OUTPUT y: F64@m = 0
  PROC update() -> F64@m
    y = y + GAIN * (u - y)
    RETURN y
  END
END
COMPONENT Top
  INSTANCE f: Filter(GAIN = 0.25)
  INPUT x: F64@m
  OUTPUT out: F64@m = 0
  OUTPUT sq: F64@m^2 = 0
  OUTPUT halvings: I32 = 0
  PROC twice<u>(v: F64@u) -> F64@u
    RETURN v + v
  END
  LOOP l PERIOD 1[s]
    f.u = x
    LET filtered = f.update()
    out = twice(filtered) - f.y
    sq = twice(x * x)
    LET n: F64@m = x
    halvings = 0
    WHILE n > 1[m]
      n = n / 2
      halvings = halvings + 1
    END
  END
END
""")
    top = it.instantiate("Top")
    assert top.subs["f"].fields["GAIN"] == 0.25
    it.write(top, "x", 8.0)
    it.step(top)
    assert top.subs["f"].fields["y"] == 2.0
    assert top.fields["out"] == 2.0  # 2 * 2 - 2
    assert top.fields["sq"] == 128.0
    assert top.fields["halvings"] == 3
    it.step(top)
    assert top.subs["f"].fields["y"] == 3.5


def test_min_max_clamp_follow_the_conditional_definitions_with_nan():
    it, c = component("""
  INPUT a: F32
  INPUT b: F32
  OUTPUT lo: F32 = 0
  OUTPUT hi: F32 = 0
  OUTPUT cl: F32 = 0
  LOOP l PERIOD 1[s]
    lo = min(a, b)
    hi = max(a, b)
    cl = clamp(a, -1.0, b)
  END""")
    it.write(c, "a", math.nan)
    it.write(c, "b", 1.0)
    it.step(c)  # b < NaN is false: min(NaN, 1) = NaN; clamp(NaN, -1, 1) = NaN
    assert math.isnan(c.fields["lo"]) and math.isnan(c.fields["hi"]) and math.isnan(c.fields["cl"])
    it.write(c, "a", 1.0)
    it.write(c, "b", math.nan)
    it.step(c)  # min(1, NaN) = 1; clamp(1, -1, NaN) = min(1, NaN) = 1
    assert (c.fields["lo"], c.fields["hi"], c.fields["cl"]) == (1.0, 1.0, 1.0)
    it.write(c, "a", -0.0)
    it.write(c, "b", 0.0)
    it.step(c)  # equal operands: the first one wins
    assert math.copysign(1, c.fields["lo"]) == -1 and math.copysign(1, c.fields["hi"]) == -1


def test_functions_use_the_portable_library_in_each_precision():
    it, c = component("""
  INPUT x: F32
  INPUT y: F64
  OUTPUT s32: F32 = 0
  OUTPUT s64: F64 = 0
  OUTPUT root: F32 = 0
  OUTPUT neg_root: F64 = 0
  OUTPUT fl: F64 = 0
  OUTPUT h: F32 = 0
  OUTPUT cube_root: F64 = 0
  LOOP l PERIOD 1[s]
    s32 = sin(x) + atan2(x, 1.0)
    s64 = exp(y) * log(y)
    root = sqrt(x)
    neg_root = sqrt(-y)
    fl = floor(-y)
    h = hypot(x, x)
    cube_root = y ^ (1/3)
  END""")
    it.write(c, "x", 0.7)
    it.write(c, "y", 2.5)
    it.step(c)
    x = float(f32(0.7))
    assert c.fields["s32"] == float(
        f32(f32(portable_math.sinf(x)) + f32(portable_math.atan2f(x, 1.0)))
    )
    assert c.fields["s64"] == portable_math.exp(2.5) * portable_math.log(2.5)
    assert c.fields["root"] == float(np.sqrt(f32(0.7)))
    assert math.isnan(c.fields["neg_root"])
    assert c.fields["fl"] == -3.0
    assert c.fields["h"] == portable_math.hypotf(x, x)
    assert c.fields["cube_root"] == portable_math.exp(portable_math.log(2.5) * (1 / 3))


def test_period_is_the_loop_period_in_the_unit_it_was_written_in():
    it, c = component("""
  OUTPUT in_ms: F32@ms = 0
  OUTPUT in_s: F64@s = 0
  OUTPUT count: I32 = 0
  LOOP l PERIOD 2500[us]
    in_ms = PERIOD TO ms
    in_s = PERIOD TO s
    count = count + 1
  END""")
    it.step(c)
    assert c.fields["in_ms"] == float(f32(2.5)) and c.fields["in_s"] == 0.0025
    assert c.tick == 0  # one loop: every tick, nothing to count
    assert c.component.base_tick_seconds == pytest.approx(0.0025)


def test_sub_instance_loops_are_not_scheduled_by_the_parent():
    it = load("""
MODULE t
COMPONENT Inner
  OUTPUT runs: I32 = 0
  LOOP l PERIOD 10[ms]
    runs = runs + 1
  END
END
COMPONENT Outer
  INSTANCE inner: Inner()
  OUTPUT seen: I32 = 0
  LOOP l PERIOD 10[ms]
    seen = inner.runs
  END
END
""")
    outer = it.instantiate("Outer")
    for _ in range(3):
        it.step(outer)
    assert outer.subs["inner"].fields["runs"] == 0 and outer.fields["seen"] == 0
