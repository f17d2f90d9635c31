"""`aerolangc verify`: proved and violated cases of every clause kind, bit-precise rounding, the
schedule's tick phase, PROC REQUIREs at call sites, POOL indices, and counterexamples that replay
through the interpreter, Python --exact and C."""

import math

from verify_support import by_line, verdicts

RATE_LIMITER = """MODULE rl
COMPONENT Limiter
  INPUT u: F32@m
  OUTPUT y: F32@m = 0
  REQUIRE abs(u) <= 100[m]
  ENSURE abs(y - OLD(y)) <= 0.011[m]
  ENSURE abs(y - OLD(y)) <= 0.01[m]
  INVARIANT abs(y) <= 100[m]
  LOOP l PERIOD 10[ms]
    y = y + clamp(u - y, -0.01[m], 0.01[m])
  END
END
"""


def test_binary32_rounding_breaks_a_rate_limit_that_holds_over_the_reals():
    # Over the reals |y - OLD(y)| <= 0.01 holds; in binary32 y + 0.01 rounds past it, and only a
    # bit-precise encoding sees that. 0.011 leaves room for the rounding: proved.
    v = by_line(RATE_LIMITER)
    assert v[6].status == "proved" and "k-induction" in v[6].method
    assert v[8].status == "proved"
    bad = v[7]
    assert bad.status == "violated", bad.reason
    assert "replayed: the interpreter, Python --exact and C" in bad.replay_note
    # the counterexample really breaks the clause in binary32 arithmetic
    import numpy as np

    y = np.float32(0)
    for step in bad.inputs:
        old = y
        u = np.float32(step["u"])
        d = np.float32(u - y)
        y = np.float32(y + min(max(d, np.float32(-0.01)), np.float32(0.01)))
    assert abs(float(y) - float(old)) > float(np.float32(0.01))


NAN_FILTER = """MODULE f
COMPONENT Filter
  INPUT u: F32
  OUTPUT y: F32 = 0
  ENSURE is_finite(y)
  LOOP l PERIOD 10[ms]
    IF is_finite(u) AND abs(u) <= 10.0
      y = y + 0.1 * (u - y)
    END
  END
END
"""


def test_a_filter_fed_by_a_checked_sensor_is_bounded_without_a_user_invariant():
    # No INVARIANT is written: the inferred bounds of y (from the constants 10 and -10) carry
    # the proof; NaN and both infinities of the unconstrained input are covered.
    v = by_line(NAN_FILTER)
    assert v[5].status == "proved", v[5].reason
    assert "inferred invariant" in v[5].method


def test_an_unchecked_sensor_lets_nan_through():
    source = NAN_FILTER.replace(
        "IF is_finite(u) AND abs(u) <= 10.0", "IF abs(u) <= 10.0 OR u > 10.0"
    )
    v = by_line(source)
    assert v[5].status == "violated"
    (step,) = v[5].inputs
    assert math.isinf(step["u"])  # +inf passes `u > 10`; y becomes inf


MULTIRATE = """MODULE mr
COMPONENT Counter
  OUTPUT a: I32 = 0
  INVARIANT a >= 0 AND a <= 1
  INVARIANT a == 0
  LOOP fast PERIOD 10[ms]
    a = a + 1
  END
  LOOP slow PERIOD 20[ms]
    a = 0
  END
END
"""


def test_a_multi_rate_invariant_needs_the_tick_phase():
    # fast runs every tick, slow every second tick after it: a is 1 after odd ticks only. From an
    # arbitrary state a = 1 at an odd tick would give 2, so the proof needs the tick counter.
    v = by_line(MULTIRATE)
    assert v[4].status == "proved", v[4].reason
    assert v[5].status == "violated"
    assert len(v[5].inputs) == 2  # a == 1 after the second step (tick 1)


PROC_CALLS = """MODULE pc
COMPONENT C
  INPUT u: F32
  OUTPUT y: F32 = 0
  REQUIRE u >= 1.0 AND u <= 5.0
  PROC inv(x: F32) -> F32
    REQUIRE x > 0.0
    ENSURE RESULT > 0.0
    RETURN 1.0 / x
  END
  LOOP l PERIOD 1[s]
    y = inv(u) + inv(u - 3.0)
  END
END
"""


def test_proc_requires_checked_at_every_call_reachable_from_the_step():
    v = by_line(PROC_CALLS)
    assert v[7].status == "violated"  # the second call passes u - 3 <= 0
    assert v[7].inputs[0]["u"] <= 3.0
    fixed = by_line(PROC_CALLS.replace("inv(u - 3.0)", "inv(u + 3.0)"))
    assert fixed[7].status == "proved" and fixed[8].status == "proved"


POOLS = """MODULE p
COMPONENT Ring
  INPUT k: I32
  INPUT x: F32@m
  STATE buf: POOL<F32@m, 4>
  OUTPUT last: F32@m = 0
  REQUIRE k >= 0 AND k < 4
  REQUIRE abs(x) < 2.0[m]
  INVARIANT FOR i IN 0..4: abs(buf[i]) < 3.0[m]
  INVARIANT FOR i IN 0..4: abs(buf[i]) < 1.0[m]
  LOOP l PERIOD 1[s]
    buf[k] = x
    last = buf[(k + 1) % 4]
  END
END
"""


def test_quantified_invariants_and_pool_indices():
    v = by_line(POOLS)
    assert v[9].status == "proved", v[9].reason
    assert v[10].status == "violated"
    assert v[12].status == "proved"  # the implicit index obligation of buf[k]


def test_a_pool_index_out_of_range_is_a_violation_that_replays_as_an_index_error():
    v = by_line(POOLS.replace("  REQUIRE k >= 0 AND k < 4\n", "  REQUIRE k >= 0 AND k < 5\n"))
    index = v[12]
    assert index.target.kind == "INDEX" and index.status == "violated"
    assert index.inputs[-1]["k"] == 4
    assert "replayed" in index.replay_note


ASSERTS = """MODULE a
COMPONENT C
  INPUT u: I32
  OUTPUT n: I32 = 0
  LOOP l PERIOD 1[s]
    IF u > 0
      n = n + u
      ASSERT n > 0
    END
    ASSERT n >= 0 OR u <= 0
  END
END
"""


def test_assert_violated_by_i32_wrap_around():
    v = by_line(ASSERTS)
    # n + u wraps past 2^31 - 1: the ASSERT after it fails, from the first steps on
    assert v[8].status == "violated"
    total = sum(s["u"] for s in v[8].inputs)
    assert total >= 2**31


def test_unsatisfiable_requires_are_reported():
    source = RATE_LIMITER.replace("REQUIRE abs(u) <= 100[m]", "REQUIRE u > 1.0[m] AND u < 0.0[m]")
    v = by_line(source)
    assert v[5].status == "unknown" and "vacuously" in v[5].reason


def test_an_unsupported_construct_is_undecided_with_the_reason():
    source = """MODULE w
COMPONENT C
  OUTPUT y: I32 = 0
  INVARIANT y >= 0
  LOOP l PERIOD 1[s]
    WHILE y < 3
      y = y + 1
    END
  END
END
"""
    v = by_line(source)
    assert v[4].status == "unknown" and "WHILE" in v[4].reason


def test_two_solvers_give_the_same_verdicts():
    for program in (RATE_LIMITER, MULTIRATE, PROC_CALLS, POOLS, NAN_FILTER):
        assert verdicts(program, solver="z3", replay=False) == verdicts(
            program, solver="bitwuzla", replay=False
        )


BREAKS = """MODULE br
COMPONENT C
  INPUT u: I32
  OUTPUT n: I32 = 0
  REQUIRE u >= 0 AND u < 100
  ENSURE n <= 5
  ENSURE n <= 4
  LOOP l PERIOD 1[s]
    n = 0
    FOR i IN 0..10
      IF i >= u OR i >= 5
        BREAK
      END
      n = n + 1
    END
  END
END
"""


def test_break_leaves_the_unrolled_for():
    v = by_line(BREAKS)
    assert v[6].status == "proved"
    assert v[7].status == "violated" and v[7].inputs[0]["u"] >= 5
